# tubempc fit robot walk lqr-tube on g1_straight_10: one-step prediction of the logged state (velocity logged); omega given
# omega = 3.8553386833890952 1/s (given, not fitted), h_CoM = 0.66000000000000014 m, ZMP offsets -0.0013038409383209922, -0.00011341015673380765 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.019379817583225656, -0.0016856873296343226 m/s^2)
model: {com_height: 0.66000000000000014}
tube: {omega_error: 0,
  # W~ of the compensated formulations: w - d^ held over 100 samples; w itself spans [-0.44908504794178949, 0.66394585753952073] on x and [-1.1088537037036261, 1.153614885130503] on y
  deviation: {x: {lower: -0.91000166261668025, upper: 1.0443038018174198}, y: {lower: -1.6702704121060079, upper: 1.7070421275930445}}}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -1.7382653245737958, upper: 1.7382653245737958}
  y: {lower: -1.1536136331640963, upper: 1.1536136331640963}
