# JVRC-1 in MuJoCo as the plant (robot/humanoid_gait.hpp) in the loop it had before issue 32, kept
# as the baseline the robot's feedback is measured against (docs/ROBOT.md; reports/robot_open_loop):
# the MPC steps on its own commanded LIP, corrected towards the measured CoM by kappa = 0.005 per
# sample (a 2 s time constant), and the whole-body controller has no stabiliser. The default robot
# loop is jvrc1_stabilised.yaml. The Section 3 LQR tube on the standard 10-step straight walk (the
# robot's own disturbance: the swing leg, the upper body, the servo's tracking error). The robot
# walks with its CoM at 0.80 m, the model's h; the plan's sole is replaced by JVRC-1's (the flat
# bottom face of its ankle's collision mesh: 0.199 m x 0.084 m).
name: jvrc1-open-loop
kind: gait
model: {com_height: 0.8, gravity: 9.81}
sampling: {delta: 0.01, horizon: 100}
plan: {standard: straight_10}
formulation: lqr-tube
lqr: {state_weight: 1, input_weight: 0.01, psi: 10}
# The tube of the restricted formulations: the paper's Section 3 bound (eq. 19). The robot does
# not draw it (its disturbance is its own: tubempc run writes the LIP's residuals).
disturbance:
  D: [0, 0.01, 0]
  time: discrete
  x: {lower: -0.12, upper: 0.12}
  y: {lower: -0.12, upper: 0.12}
plant: {kind: mujoco, robot: ../robots/jvrc1/robot.yaml, com_height: 0.8, command_correction: 0.005}
# The compensated formulations (DESIGN §9): the default observer on the measured state, and a
# tube W~ that assumes the disturbance changes by at most 0.001 per sample, as in the paper
# scenarios; the robot's own W~, identified from its log, is in reports/robot_open_loop/fit.md.
observer: {rate_bound: 0.001}
