# The push-margin table of reports/robot (tubempc robot-report) as a sweep grid, so that it shards
# to machines (tubempc sweep reports/robot/push_grid.yaml -o DIR --shard i/n; tubempc merge;
# reports/sweep/slurm_array.sh): 11 formulations x 4 plans x 2 pushes x 2 phases = 176 cells,
# each the push-margin search of report/robot_pushes.hpp (about 22 minutes on 2 cores in all).
# The loop is the default robot scenario's: the stabiliser and the MPC on the 0.1 s estimate.
kind: sweep
scenario: ../../datasets/scenarios/jvrc1_stabilised.yaml
measure: robot-push-margin
push: {step: 4, duration: 0.1, precision: 0.05}
grid:
  plan: [straight_10, ../../datasets/plans/lwc-hrp4/forward_25cm_steps.yaml, ../../datasets/plans/lwc-hrp4/backward_20cm_steps.yaml,
         ../../datasets/plans/lwc-hrp4/curved_20cm_steps.yaml]
  formulation: [nominal-mpc, lqr-tube, nominal-is-mpc, restricted-is-mpc, shrinking-box-is-mpc, tracking-is-mpc,
                restricted-tracking-is-mpc, compensated-mpc, compensated-lqr-tube, compensated-is-mpc,
                compensated-restricted-is-mpc]
  push_direction: [forward, left]
  push_phase: [mid-single-support, start-double-support]
