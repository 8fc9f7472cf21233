# Footstep plan (tubempc format, datasets/README.md)
name: side_step_8
com_height: 0.78
sole: {half_length: 0.112, half_width: 0.065}
timing: {init_dsp_duration: 0.6, single_support_duration: 0.7, double_support_duration: 0.1, final_dsp_duration: 0.6}
num_steps: 8
total_duration: 7.499999999999998
footsteps:
- {index: 0, foot: left, x: 0, y: 0.09, z: 0, yaw: 0}
- {index: 1, foot: right, x: 0, y: -0.09, z: 0, yaw: 0}
- {index: 2, foot: left, x: 0, y: 0.19, z: 0, yaw: 0}
- {index: 3, foot: right, x: 0, y: 0.010000000000000009, z: 0, yaw: 0}
- {index: 4, foot: left, x: 0, y: 0.29000000000000004, z: 0, yaw: 0}
- {index: 5, foot: right, x: 0, y: 0.11000000000000001, z: 0, yaw: 0}
- {index: 6, foot: left, x: 0, y: 0.39, z: 0, yaw: 0}
- {index: 7, foot: right, x: 0, y: 0.21000000000000002, z: 0, yaw: 0}
- {index: 8, foot: left, x: 0, y: 0.49, z: 0, yaw: 0}
- {index: 9, foot: right, x: 0, y: 0.31000000000000005, z: 0, yaw: 0}
