# JVRC-1 with the loop of jvrc1_stabilised.yaml (the MPC on a 0.028 s estimate of the measured robot, the
# stabiliser, the landing correction; every plant line unchanged) and the tube of the paper's Section 4.2 instead of
# Section 3's: the disturbance of eq. 18, D = [0, 1, 1] (on the CoM velocity and on the ZMP, the
# dynamic extension), |w| <= 0.133, continuous time (docs/ROBOT.md "The paper's Section 4 tube on
# the robot"). With eq. 19's D = [0, 0.01, 0] of jvrc1_stabilised.yaml the IS-MPC restrictions are zero: without
# a stabiliser the tightening after n samples is the ZMP row of sum A^i D W, and the ZMP row of A is
# [0 0 1], so it is n |D_z| w (DESIGN §4); eq. 19 has D_z = 0, and the restricted IS-MPCs are their
# nominal counterparts sample for sample. With eq. 18 they tighten by 1.33 mm per sample, held from
# h = 31 on JVRC-1 (lateral half-width 0.042 m). The robot does not draw the disturbance (its own
# is its own); the compensated formulations' observer takes D as its model, so it changes too.
name: jvrc1-section4
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
formulation: lqr-tube
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
disturbance:
  D: [0, 1, 1]
  time: continuous
  x: {lower: -0.133, upper: 0.133}
  y: {lower: -0.133, upper: 0.133}
plant: {kind: mujoco, robot: ../robots/jvrc1/robot.yaml, com_height: 0.8, command_correction: 0.3, stabiliser: {zmp_gain: 50, bandwidth: 2}, start_stand: 2.5, landing_from_stance: true}
# The compensated formulations (DESIGN §9): the default observer on the measured state, and a
# tube W~ that assumes the disturbance changes by at most 0.001 per sample, as in the paper
# scenarios; the robot's own W~, identified from its log, is in reports/robot/fit.md.
observer: {rate_bound: 0.001}
