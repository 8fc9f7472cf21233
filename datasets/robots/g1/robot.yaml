# The Unitree G1 (29 DoF) as a gait plant (lib/include/tubempc/robot/robot_description.hpp has
# every key). Paths are relative to this file; README.md beside it has the model's provenance.
name: Unitree G1
model: scene_29dof.xml
floor_geom: floor
base_body: pelvis
feet:
  left: left_ankle_roll_link
  right: right_ankle_roll_link
  sole: contact_spheres         # four 5 mm spheres per foot: the sole is their quadrilateral
legs:
  left: [left_hip_pitch_joint, left_hip_roll_joint, left_hip_yaw_joint, left_knee_joint, left_ankle_pitch_joint, left_ankle_roll_joint]
  right: [right_hip_pitch_joint, right_hip_roll_joint, right_hip_yaw_joint, right_knee_joint, right_ankle_pitch_joint, right_ankle_roll_joint]
half_sitting:                   # [rad]: knees bent, the stance the model's README measured standing
  left_hip_pitch_joint: -0.2
  left_knee_joint: 0.4
  left_ankle_pitch_joint: -0.2
  right_hip_pitch_joint: -0.2
  right_knee_joint: 0.4
  right_ankle_pitch_joint: -0.2
  left_elbow_joint: 0.3
  right_elbow_joint: 0.3
servo:
  kp: 300                       # N m / rad, every actuator but the legs'
  kd: 8                         # N m s / rad
  leg_stiffness: 2000           # N m / rad (the motors clamp at their ctrlrange: 88 N m hips, 139 knees, 50 ankles)
  leg_damping: 20               # N m s / rad, as MuJoCo joint damping
com_feedback:                   # the CoM target corrected by the measured CoM (robot_description.hpp): on the soft legs a
  position: 5                   # target over one sole settles 1.33 times as far out and tips; P = 5 leaves 1.04 (docs/ROBOT.md, G1)
  velocity: 0.3                 # s: damps the lateral sway (P = 5, V = 0.3 s: the G1 walks with the MPC on its measurement)
com_height: 0.66                # m
fall_pelvis_height: 0.48        # m: fallen below (two thirds of the 0.72 m it stands at), or a body but the feet on the floor
steps_per_sample: 5             # the model's 2 ms step: delta = 0.01 s
