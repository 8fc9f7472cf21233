# An example sweep (tubempc sweep reports/sweep/example_grid.yaml -o DIR): 2 plans x 2
# formulations x 3 amplitudes x 2 omega errors = 24 closed loops on the Section 3 scenario.
kind: sweep
scenario: ../../datasets/scenarios/section3_lqr_tube.yaml
grid:
  plan: [straight_10, turning_12]
  formulation: [nominal-mpc, lqr-tube]
  direction: [eq19]
  generator: [constant+]
  wbar: [0.1, 0.3, 0.5]
  omega_error: [0.0, -0.1]
