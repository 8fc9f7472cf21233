# tubempc fit datasets/logs/h072_noise1mm_no_velocity.csv: multiple shooting over windows of 25 samples (position only)
# omega = 3.694634257727984 1/s (95 % interval [3.5397010889986351, 3.849567426457333]), h_CoM = 0.71866434986419625 m, ZMP offsets -0.0001849839117316895, 0.00065810314566860136 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis
model: {com_height: 0.71866434986419625}
tube: {omega_error: 0.041934643031385013}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.097485024944516496, upper: 0.097485024944516496}
  y: {lower: -0.13820698850517135, upper: 0.13820698850517135}
