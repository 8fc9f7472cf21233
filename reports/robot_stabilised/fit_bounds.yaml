# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 2.9002440453922032 1/s (95 % interval [2.8815803723380973, 2.918907718446309]), h_CoM = 1.166272189665412 m, ZMP offsets -0.0031422378635535802, -0.001734966139414917 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.026430668341927973, -0.014593521116664159 m/s^2)
model: {com_height: 1.166272189665412}
tube: {omega_error: 0.0064352077832063341,
  # W~ of the compensated formulations: w - d^ held over 100 samples; w itself spans [-0.79182306374233757, 0.66053460857345314] on x and [-0.590889759564728, 0.62304574648177302] on y
  deviation: {x: {lower: -1.1917294114729493, upper: 0.99797893635128609}, y: {lower: -0.7106342640362715, upper: 0.85447699627021034}}}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.7982632218975857, upper: 0.7982632218975857}
  y: {lower: -0.62752268530904909, upper: 0.62752268530904909}
