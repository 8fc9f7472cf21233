# tubempc fit datasets/logs/h072_noise1mm_no_velocity.csv: multiple shooting over windows of 25 samples (position only)
# omega = 3.694634257727984 1/s (95 % interval [3.5397010889986342, 3.8495674264573339]), h_CoM = 0.71866434986419625 m, ZMP offsets -0.0001849839117316895, 0.00065810314566860136 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 24 intervals, including the push the ZMP offsets absorbed (-0.0025250900151521228, 0.0089833200439522962 m/s^2)
model: {com_height: 0.71866434986419625}
tube: {omega_error: 0.041934643031385145}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.32626415142582194, upper: 0.32626415142582194}
  y: {lower: -0.24716335310774865, upper: 0.24716335310774865}
