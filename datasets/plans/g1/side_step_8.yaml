# Footstep plan (tubempc format, datasets/README.md) for the Unitree G1 (datasets/robots/g1):
# eight steps of 0.05 m to the left, the left foot leading each pair.
# Step width 0.15 m (the sole centres 0.075 m either side; at the hips' 0.23 m the G1 falls in its first
# weight shift, docs/ROBOT.md), the sole its four contact spheres' rectangle, CoM height 0.66 m (the
# description's), the timing of datasets/plans/straight_10.yaml. Written by hand from the generators of
# gait/plane_plan.hpp (straight_plan, turning_plan, side_step_plan, stop_and_go_plan) at the G1's size.
name: g1_side_step_8
com_height: 0.66
sole: {half_length: 0.085, half_width: 0.025}
timing: {init_dsp_duration: 0.6, single_support_duration: 0.7, double_support_duration: 0.1, final_dsp_duration: 0.6}
num_steps: 8
total_duration: 7.5
footsteps:
- {index: 0, foot: left, x: 0, y: 0.075, z: 0, yaw: 0}
- {index: 1, foot: right, x: 0, y: -0.075, z: 0, yaw: 0}
- {index: 2, foot: left, x: 0, y: 0.125, z: 0, yaw: 0}
- {index: 3, foot: right, x: 0, y: -0.025, z: 0, yaw: 0}
- {index: 4, foot: left, x: 0, y: 0.175, z: 0, yaw: 0}
- {index: 5, foot: right, x: 0, y: 0.025, z: 0, yaw: 0}
- {index: 6, foot: left, x: 0, y: 0.225, z: 0, yaw: 0}
- {index: 7, foot: right, x: 0, y: 0.075, z: 0, yaw: 0}
- {index: 8, foot: left, x: 0, y: 0.275, z: 0, yaw: 0}
- {index: 9, foot: right, x: 0, y: 0.125, z: 0, yaw: 0}
