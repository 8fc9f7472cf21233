kind: sweep
scenario: section3_lqr_tube.yaml
grid:
  plan: [straight_10]
  formulation: [nominal-mpc, lqr-tube]
  wbar: [0.1, 0.5]
  delta: [0.01]
