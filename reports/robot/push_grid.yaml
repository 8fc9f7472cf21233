# The push-margin table of reports/robot (tubempc robot-report) as a sweep grid, so that it shards
# to machines (tubempc sweep reports/robot/push_grid.yaml -o DIR --shard i/n; tubempc merge;
# reports/sweep/slurm_array.sh): 7 formulations x 4 plans x 2 pushes x 2 phases = 112 cells,
# each the push-margin search of report/robot_pushes.hpp (about 6.5 minutes on 2 cores in all).
kind: sweep
scenario: ../../datasets/scenarios/jvrc1_straight_10.yaml
measure: robot-push-margin
push: {step: 4, duration: 0.1, precision: 0.05}
grid:
  plan: [straight_10, ../../datasets/plans/lwc-hrp4/forward_25cm_steps.yaml, ../../datasets/plans/lwc-hrp4/backward_20cm_steps.yaml,
         ../../datasets/plans/lwc-hrp4/curved_20cm_steps.yaml]
  formulation: [nominal-mpc, lqr-tube, nominal-is-mpc, restricted-is-mpc, shrinking-box-is-mpc, tracking-is-mpc,
                restricted-tracking-is-mpc]
  push_direction: [forward, left]
  push_phase: [mid-single-support, start-double-support]
