# tubempc fit robot walk lqr-tube on straight_10: one-step prediction of the logged state (velocity logged)
# omega = 2.9154248960575901 1/s (95 % interval [2.8980510986826715, 2.9327986934325088]), h_CoM = 1.154158066414001 m, ZMP offsets -0.0029934792909558647, -0.0011078377598468928 m
# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over
# windows of 1 intervals, including the push the ZMP offsets absorbed (-0.025443682887837066, -0.009416291182597571 m/s^2)
model: {com_height: 1.154158066414001}
tube: {omega_error: 0.0059592676863027012,
  # W~ of the compensated formulations: w - d^ held over 100 samples; w itself spans [-0.73307714389317669, 0.66619460783165596] on x and [-0.58421348114874061, 0.67417984584711044] on y
  deviation: {x: {lower: -1.1266614748467441, upper: 1.0016350817056348}, y: {lower: -0.76875810251022769, upper: 0.91493350423816322}}}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.73685343735363051, upper: 0.73685343735363051}
  y: {lower: -0.67873782153744644, upper: 0.67873782153744644}
