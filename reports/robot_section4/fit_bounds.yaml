# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 3.0043710059859166 1/s (95 % interval [2.9889098707796218, 3.0198321411922113]), h_CoM = 1.0868306639244982 m, ZMP offsets -0.001891984082064205, -0.0008314637417947972 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.01707751212873327, -0.0075049955597991857 m/s^2)
model: {com_height: 1.0868306639244982}
tube: {omega_error: 0.0051462136918143542,
  # W~ of the compensated formulations: w - d^ held over 100 samples; w itself spans [-0.71217916575157703, 0.65502839059872842] on x and [-0.42823830637110089, 0.78805252711725082] on y
  deviation: {x: {lower: -1.1242378765700511, upper: 1.0450761131213369}, y: {lower: -0.55179065911499614, upper: 0.99403405917006393}}}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.71828568740348198, upper: 0.71828568740348198}
  y: {lower: -0.9233245846945537, upper: 0.9233245846945537}
