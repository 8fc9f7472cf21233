# The Unitree G1 with the loop of g1_stabilised.yaml (the MPC on a 0.1 s estimate of the measured robot, the
# stabiliser; every plant line unchanged) and the tube of the paper's Section 4.2 instead of
# Section 3's: the disturbance of eq. 18, D = [0, 1, 1] (on the CoM velocity and on the ZMP, the
# dynamic extension), |w| <= 0.133, continuous time (docs/ROBOT.md "The paper's Section 4 tube on
# the robot"). With eq. 19's D = [0, 0.01, 0] of g1_stabilised.yaml the IS-MPC restrictions are zero: without
# a stabiliser the tightening after n samples is the ZMP row of sum A^i D W, and the ZMP row of A is
# [0 0 1], so it is n |D_z| w (DESIGN §4); eq. 19 has D_z = 0, and the restricted IS-MPCs are their
# nominal counterparts sample for sample. With eq. 18 they tighten by 1.33 mm per sample, held from
# h = 18 on the G1 (lateral half-width 0.025 m). The robot does not draw the disturbance (its own
# is its own); the compensated formulations' observer takes D as its model, so it changes too.
name: g1-section4
kind: gait
model: {com_height: 0.66, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {file: ../plans/g1/straight_10.yaml}
formulation: lqr-tube
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
disturbance:
  D: [0, 1, 1]
  time: continuous
  x: {lower: -0.133, upper: 0.133}
  y: {lower: -0.133, upper: 0.133}
plant: {kind: mujoco, robot: ../robots/g1/robot.yaml, command_correction: 0.1, correction_ramp: true, stabiliser: {zmp_gain: 50, bandwidth: 2}, start_stand: 1.5}
observer: {rate_bound: 0.001}
