# JVRC-1 as a gait plant (lib/include/tubempc/robot/robot_description.hpp has every key).
# Paths are relative to this file. Facts behind the numbers: README.md beside it, docs/ROBOT.md.
name: JVRC-1
model: xml/scene.xml            # the MJCF scene: the robot plus a plane geom named by floor_geom
floor_geom: floor
base_body: PELVIS_S             # the CoM is this body's subtree centre of mass
feet:
  left: L_ANKLE_P_S             # the body that carries the sole
  right: R_ANKLE_P_S
  sole: mesh_bottom_face        # the flat bottom face of the foot's collision mesh
legs:                           # hip to ankle; these joints get the leg servo below
  left: [L_HIP_P, L_HIP_R, L_HIP_Y, L_KNEE, L_ANKLE_R, L_ANKLE_P]
  right: [R_HIP_P, R_HIP_R, R_HIP_Y, R_KNEE, R_ANKLE_R, R_ANKLE_P]
half_sitting:                   # [rad]; every other joint at the model's qpos0
  R_HIP_P: -0.38
  R_KNEE: 0.72
  R_ANKLE_P: -0.33
  R_ELBOW_P: -0.52
  L_HIP_P: -0.38
  L_KNEE: 0.72
  L_ANKLE_P: -0.33
  L_ELBOW_P: -0.52
  R_SHOULDER_R: -0.17
  L_SHOULDER_R: 0.17
servo:
  gains_file: pdgains/PDgains_sim.dat   # "Kp Kd" per actuator, in actuator order (the model's)
  # The legs: a stiff position servo (a position-controlled robot like HRP-4), the damping as
  # MuJoCo joint damping (implicit, stable at the 1 ms step); the model's own leg gains
  # (5000 N m/rad, 30 N m s/rad) leave a 1.8 Hz sway mode with damping ratio 0.03.
  leg_stiffness: 100000         # N m / rad
  leg_damping: 600              # N m s / rad
  swing_leg_damping: 600        # N m s / rad, the leg of a foot in the air
com_height: 0.80                # m, the CoM height the robot walks at (plant.com_height overrides)
fall_pelvis_height: 0.5         # m: fallen below (two thirds of the 0.75 m it stands at), or a body but the feet on the floor
steps_per_sample: 10            # physics steps (the model's 1 ms) per control sample: delta = 0.01 s
