# The Unitree G1 (datasets/robots/g1) in MuJoCo with the whole-body controller's stabiliser and the
# MPC on the robot's measurement (docs/ROBOT.md "G1"); jvrc1_stabilised.yaml's plant at the G1's
# size:
#  - plant.command_correction: 0.1, the MPCs' CoM position and velocity an estimate corrected
#    towards the measured ones by 0.1 per 10 ms sample (a time constant of 0.095 s; their ZMP the
#    commanded one), and plant.correction_ramp: the CoM target takes that correction over the
#    sample's five physics steps instead of at once (a step of a few millimetres every sample
#    makes the light G1's feet bounce on their contact spheres; without the ramp it falls at 1.4 s);
#  - plant.stabiliser: the ZMP admittance of the CoM target, K = 50 1/s^2, bandwidth 2 rad/s
#    (JVRC-1's; it walks for K from 40 to 60);
#  - the description's com_feedback (position 5, velocity 0.3 s) holds the CoM over one sole;
#  - plant.start_stand: 1.5 s of initial double support.
# The plan: the G1's straight_10 (datasets/plans/g1: 0.15 m steps, step width 0.15 m).
name: g1-stabilised
kind: gait
model: {com_height: 0.66, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {file: ../plans/g1/straight_10.yaml}
formulation: lqr-tube
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
# The tube of the restricted formulations: the Section 3 bound (eq. 19), as on JVRC-1. The robot
# does not draw it (its disturbance is its own: tubempc run writes the LIP's residuals).
disturbance:
  D: [0, 0.01, 0]
  time: discrete
  x: {lower: -0.12, upper: 0.12}
  y: {lower: -0.12, upper: 0.12}
plant: {kind: mujoco, robot: ../robots/g1/robot.yaml, command_correction: 0.1, correction_ramp: true, stabiliser: {zmp_gain: 50, bandwidth: 2}, start_stand: 1.5}
observer: {rate_bound: 0.001}
