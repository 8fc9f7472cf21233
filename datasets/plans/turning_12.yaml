# Footstep plan (tubempc format, datasets/README.md)
name: turning_12
com_height: 0.78
sole: {half_length: 0.112, half_width: 0.065}
timing: {init_dsp_duration: 0.6, single_support_duration: 0.7, double_support_duration: 0.1, final_dsp_duration: 0.6}
num_steps: 12
total_duration: 10.699999999999996
footsteps:
- {index: 0, foot: right, x: 0, y: -0.09, z: 0, yaw: 0}
- {index: 1, foot: left, x: 0, y: 0.09, z: 0, yaw: 0}
- {index: 2, foot: right, x: 0.21654957056661672, y: -0.06827256984695337, z: 0, yaw: 0.2}
- {index: 3, foot: left, x: 0.35437069150087197, y: 0.16183449545737455, z: 0, yaw: 0.4}
- {index: 4, foot: right, x: 0.6154602960005887, y: 0.10038417974845075, z: 0, yaw: 0.6000000000000001}
- {index: 5, foot: left, x: 0.6527940427185658, y: 0.36599689449407946, z: 0, yaw: 0.8}
- {index: 6, foot: right, x: 0.9172033734406072, y: 0.41107048660372764, z: 0, yaw: 1}
- {index: 7, foot: left, x: 0.848155568230176, y: 0.6702544434262272, z: 0, yaw: 1.2000000000000002}
- {index: 8, foot: right, x: 1.0741402056874216, y: 0.8147358142387375, z: 0, yaw: 1.4000000000000001}
- {index: 9, foot: left, x: 0.9096119787677697, y: 1.026571565294173, z: 0, yaw: 1.6}
- {index: 10, foot: right, x: 1.0614939176572327, y: 1.2476502832154648, z: 0, yaw: 1.8}
- {index: 11, foot: left, x: 0.8274606584113704, y: 1.3786936212578995, z: 0, yaw: 2}
- {index: 12, foot: right, x: 0.8812610801633531, y: 1.641466217808327, z: 0, yaw: 2.2}
- {index: 13, foot: left, x: 0.735731727475827, y: 1.5355360167023646, z: 0, yaw: 2.2}
