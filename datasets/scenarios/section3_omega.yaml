# Paper Section 3.2, parametric uncertainty: the plant's omega* = 0.9 omega (its CoM 23 % higher
# than the model's h = 0.8 m) and a tube built from the equivalent disturbance of a 10 % omega
# error (DESIGN §5: w = (omega*^2 - omega^2)(x_c - x_z) on xdot_c, D = [0; 1; 0] continuous,
# bounded over the nominal gait). No other disturbance.
name: paper-section-3.2-omega
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
restriction: true
plant: {omega_scale: 0.9}
tube: {omega_error: 0.1}
