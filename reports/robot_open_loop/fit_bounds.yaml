# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 3.0700329723587023 1/s (95 % interval [3.05774533379115, 3.0823206109262546]), h_CoM = 1.0408374922836472 m, ZMP offsets -0.0014261372158337728, -0.0017530711915183146 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.01344148936894432, -0.016522875584604708 m/s^2)
model: {com_height: 1.0408374922836472}
tube: {omega_error: 0.0040024451457639776,
  # W~ of the compensated formulations: w - d^ held over 100 samples; w itself spans [-0.4681925785451595, 0.47004166280323312] on x and [-0.37821167392537947, 0.45756523465404997] on y
  deviation: {x: {lower: -0.7839664172482681, upper: 0.75176596913792337}, y: {lower: -0.51559965459873214, upper: 0.61461504372085562}}}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.4764465147723827, upper: 0.4764465147723827}
  y: {lower: -0.4612003752853957, upper: 0.4612003752853957}
