# Paper Section 3.2: the LQR-pre-stabilised tube gait on the LIP with dynamic extension.
# h = 0.8 m and g = 9.81 (the paper's), delta = 0.01 s and N = 100 (ours: the paper states
# neither), Psi = 10 (the paper's), LQR Q = I, R = 0.01 (ours). Plan: the standard 10-step
# straight walk (0.2 m steps, HRP-4 sole). Disturbance: the paper's eq. 19, D = [0; 0.01; 0]
# in discrete time, |w| <= 0.12, here a constant push on both axes (the upper vertex).
name: paper-section-3.2
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
formulation: lqr-tube
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
restriction: true
disturbance:
  D: [0, 0.01, 0]
  time: discrete
  x: {lower: -0.12, upper: 0.12, generator: constant, vertex: 1}
  y: {lower: -0.12, upper: 0.12, generator: constant, vertex: 1}
# The compensated formulations (DESIGN §9): the default observer, and a tube W~ that assumes the
# disturbance changes by at most 0.001 per sample (0.1 per second, in the units of w); the
# generators that break the assumption (flip, random, adversarial) show what it costs.
observer: {rate_bound: 0.001}
