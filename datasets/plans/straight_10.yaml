# Footstep plan (tubempc format, datasets/README.md)
name: straight_10
com_height: 0.78
sole: {half_length: 0.112, half_width: 0.065}
timing: {init_dsp_duration: 0.6, single_support_duration: 0.7, double_support_duration: 0.1, final_dsp_duration: 0.6}
num_steps: 10
total_duration: 9.099999999999998
footsteps:
- {index: 0, foot: right, x: 0, y: -0.09, z: 0, yaw: 0}
- {index: 1, foot: left, x: 0, y: 0.09, z: 0, yaw: 0}
- {index: 2, foot: right, x: 0.2, y: -0.09, z: 0, yaw: 0}
- {index: 3, foot: left, x: 0.4, y: 0.09, z: 0, yaw: 0}
- {index: 4, foot: right, x: 0.6000000000000001, y: -0.09, z: 0, yaw: 0}
- {index: 5, foot: left, x: 0.8, y: 0.09, z: 0, yaw: 0}
- {index: 6, foot: right, x: 1, y: -0.09, z: 0, yaw: 0}
- {index: 7, foot: left, x: 1.2000000000000002, y: 0.09, z: 0, yaw: 0}
- {index: 8, foot: right, x: 1.4000000000000001, y: -0.09, z: 0, yaw: 0}
- {index: 9, foot: left, x: 1.6, y: 0.09, z: 0, yaw: 0}
- {index: 10, foot: right, x: 1.8, y: -0.09, z: 0, yaw: 0}
- {index: 11, foot: left, x: 1.8, y: 0.09, z: 0, yaw: 0}
