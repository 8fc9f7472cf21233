#!/bin/bash
# A Slurm job array splitting a sweep across machines: task i of n runs the cells with
# index % n == i into its own folder; a killed or preempted task resumes (finished cells are
# kept in DIR/cells and skipped). When every task is done: tubempc merge sweep_* -o merged.
#   sbatch --array=0-7 reports/sweep/slurm_array.sh GRID.yaml
# GNU parallel on one or more hosts does the same (-q: no shell reads the arguments):
#   parallel -q -j 8 tubempc sweep GRID.yaml -o sweep_{} --shard {}/8 ::: $(seq 0 7)
# verification/sweep_scheduler_test.sh submits this script to a single-node Slurm it starts
# (CTest sweep_scheduler_slurm.nightly) and runs the GNU parallel line (sweep_scheduler_parallel).
#SBATCH --job-name=tubempc-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=01:00:00
set -euo pipefail
grid=${1:?usage: slurm_array.sh GRID.yaml}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array}
i=${SLURM_ARRAY_TASK_ID:?run as a job array}
tubempc sweep "$grid" -o "sweep_$i" --shard "$i/$n" --threads "${SLURM_CPUS_PER_TASK:-2}"
