# Footstep plan (tubempc format, datasets/README.md) for the Unitree G1 (datasets/robots/g1):
# twelve steps along an arc of radius 0.8 m turning left by 0.15 rad per step.
# Step width 0.15 m (the sole centres 0.075 m either side; at the hips' 0.23 m the G1 falls in its first
# weight shift, docs/ROBOT.md), the sole its four contact spheres' rectangle, CoM height 0.66 m (the
# description's), the timing of datasets/plans/straight_10.yaml. Written by hand from the generators of
# gait/plane_plan.hpp (straight_plan, turning_plan, side_step_plan, stop_and_go_plan) at the G1's size.
name: g1_turning_12
com_height: 0.66
sole: {half_length: 0.085, half_width: 0.025}
timing: {init_dsp_duration: 0.6, single_support_duration: 0.7, double_support_duration: 0.1, final_dsp_duration: 0.6}
num_steps: 12
total_duration: 10.7
footsteps:
- {index: 0, foot: right, x: 0.0, y: -0.075, z: 0, yaw: 0}
- {index: 1, foot: left, x: 0.0, y: 0.075, z: 0, yaw: 0}
- {index: 2, foot: right, x: 0.130758366, y: -0.065174693, z: 0, yaw: 0.15}
- {index: 3, foot: left, x: 0.21425215, y: 0.107381045, z: 0, yaw: 0.3}
- {index: 4, foot: right, x: 0.380594842, y: 0.012108785, z: 0, yaw: 0.45}
- {index: 5, foot: left, x: 0.409365793, y: 0.201631679, z: 0, yaw: 0.6}
- {index: 6, foot: right, x: 0.596433915, y: 0.15977224, z: 0, yaw: 0.75}
- {index: 7, foot: left, x: 0.567912009, y: 0.349332773, z: 0, yaw: 0.9}
- {index: 8, foot: right, x: 0.758995322, y: 0.364625333, z: 0, yaw: 1.05}
- {index: 9, foot: left, x: 0.675728337, y: 0.537290628, z: 0, yaw: 1.2}
- {index: 10, foot: right, x: 0.853757938, y: 0.608369149, z: 0, yaw: 1.35}
- {index: 11, foot: left, x: 0.723183865, y: 0.748715529, z: 0, yaw: 1.5}
- {index: 12, foot: right, x: 0.8722569, y: 0.869230778, z: 0, yaw: 1.65}
- {index: 13, foot: left, x: 0.722727146, y: 0.857362644, z: 0, yaw: 1.65}
