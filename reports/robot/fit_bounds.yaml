# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 3.0700329723587023 1/s (95 % interval [3.05774533379115, 3.0823206109262546]), h_CoM = 1.0408374922836472 m, ZMP offsets -0.0014261372158337728, -0.0017530711915183146 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.01344148936894432, -0.016522875584604708 m/s^2)
model: {com_height: 1.0408374922836472}
tube: {omega_error: 0.0040024451457639776}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.4764465147723827, upper: 0.4764465147723827}
  y: {lower: -0.4612003752853957, upper: 0.4612003752853957}
