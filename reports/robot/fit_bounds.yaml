# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 3.0542617110252892 1/s (95 % interval [3.0390126370536326, 3.0695107849969459]), h_CoM = 1.0516143696225795 m, ZMP offsets -0.00096006676221638287, -0.0016191117256389505 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.0089559968077679401, -0.015103907370739553 m/s^2)
model: {com_height: 1.0516143696225795}
tube: {omega_error: 0.0049927201446458569}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.48616573948360803, upper: 0.48616573948360803}
  y: {lower: -0.46672284171036593, upper: 0.46672284171036593}
