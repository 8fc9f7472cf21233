# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 3.0729342170703893 1/s (95 % interval [3.0580977603514494, 3.0877706737893291]), h_CoM = 1.038873051424742 m, ZMP offsets -0.014270107195612339, -0.0046162458505181617 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.13475154774394318, -0.043590861974403358 m/s^2)
model: {com_height: 1.038873051424742}
tube: {omega_error: 0.0048281074930020661}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.56651330591149429, upper: 0.56651330591149429}
  y: {lower: -0.6848493841603831, upper: 0.6848493841603831}
