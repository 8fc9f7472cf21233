# tubempc fit robot walk lqr-tube on g1_straight_10: one-step prediction of the logged state (velocity logged)
# omega = 3.2197482046710788 1/s (95 % interval [3.1869257333769849, 3.2525706759651727]), h_CoM = 0.94629204227687458 m, ZMP offsets -0.0013852162825772258, -0.00089328183314486798 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.014360230378125279, -0.0092604549036112149 m/s^2)
model: {com_height: 0.94629204227687458}
tube: {omega_error: 0.0101941112185345}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -1.6933951713997746, upper: 1.6933951713997746}
  y: {lower: -0.92100787244610516, upper: 0.92100787244610516}
