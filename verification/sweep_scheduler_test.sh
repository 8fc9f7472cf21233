#!/usr/bin/env bash
# A sweep grid run as a user with a cluster runs it, merged and compared byte for byte with the
# unsharded run of the same grid (the table holds no timings, report/sweep.hpp):
#   parallel   GNU parallel (Debian `parallel`) runs the shards as separate processes;
#   slurm      a single-node Slurm (Debian `slurm-wlm`, `munge`) started here on localhost with a
#              generated slurm.conf: munged, slurmctld and slurmd in a scratch folder, the array job
#              of reports/sweep/slurm_array.sh submitted with sbatch --array and waited for, then
#              the daemons stopped. Where they cannot start (not root, no packages, a daemon that
#              does not answer), the test says why and exits 77 (CTest: skipped), never green.
# usage: sweep_scheduler_test.sh parallel|slurm TUBEMPC_BINARY SOURCE_DIR WORK_DIR
set -uo pipefail
mode=$1 bin=$(realpath "$2") src=$(realpath "$3") work=$4
rm -rf "$work" && mkdir -p "$work"
skip() { echo "SKIPPED: $*"; exit 77; }
# The grid: reports/sweep/example_grid.yaml (24 closed loops on the Section 3 scenario).
grid="$src/reports/sweep/example_grid.yaml"
"$bin" sweep "$grid" -o "$work/whole" --threads 1 > /dev/null || { echo "FAIL: the unsharded sweep"; exit 1; }
n=4
case "$mode" in
  parallel)
    command -v parallel > /dev/null || skip "GNU parallel is not installed (Debian: parallel)"
    # -q: the command and its arguments are quoted, never read by a shell.
    parallel --will-cite -q -j 2 "$bin" sweep "$grid" -o "$work/sweep_{}" --shard "{}/$n" --threads 1 ::: $(seq 0 $((n - 1))) \
      > "$work/parallel.log" 2>&1 || { echo "FAIL: parallel"; cat "$work/parallel.log"; exit 1; }
    ;;
  slurm)
    for c in munged mungekey slurmctld slurmd sbatch scontrol; do
      command -v "$c" > /dev/null || skip "$c is not installed (Debian: slurm-wlm, munge)"
    done
    [ "$(id -u)" -eq 0 ] || skip "the single-node Slurm is started as root (slurmd runs the jobs as their user)"
    host=$(hostname -s)
    d="$work/slurm"
    mkdir -p "$d/state" "$d/spool" "$d/log" "$d/munge" && chmod 700 "$d/munge"
    pids=()
    cleanup() {
      for p in "${pids[@]}"; do kill "$p" 2> /dev/null; done
      wait 2> /dev/null
    }
    trap cleanup EXIT
    mungekey --create --keyfile="$d/munge/munge.key" > /dev/null 2>&1 || skip "mungekey could not create a key"
    munged --foreground --force --socket="$d/munge/munge.socket" --key-file="$d/munge/munge.key" --log-file="$d/log/munged.log" \
      --pid-file="$d/munge/munged.pid" --seed-file="$d/munge/munged.seed" > "$d/log/munged.out" 2>&1 &
    pids+=($!)
    port=$((20000 + RANDOM % 20000))
    cat > "$d/slurm.conf" <<CONF
ClusterName=tubempc
SlurmctldHost=$host
SlurmUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.socket
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SlurmctldTimeout=30
SlurmdTimeout=30
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=tubempc Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
    export SLURM_CONF="$d/slurm.conf"
    for i in $(seq 50); do [ -S "$d/munge/munge.socket" ] && break; sleep 0.1; done
    [ -S "$d/munge/munge.socket" ] || skip "munged did not start: $(tail -n 2 "$d/log/munged.log" 2> /dev/null)"
    slurmctld -D -f "$d/slurm.conf" > "$d/log/slurmctld.out" 2>&1 &
    pids+=($!)
    slurmd -D -f "$d/slurm.conf" > "$d/log/slurmd.out" 2>&1 &
    pids+=($!)
    up=0
    for i in $(seq 60); do
      if scontrol show node "$host" 2> /dev/null | grep -qE "State=(IDLE|MIXED|ALLOCATED)"; then up=1; break; fi
      sleep 0.5
    done
    [ $up -eq 1 ] || skip "slurmctld/slurmd did not bring the node up in 30 s: $(tail -n 3 "$d/log/slurmctld.log" "$d/log/slurmd.log" 2> /dev/null | tr '\n' ' ')"
    # The script the README and reports/sweep name, as a user submits it (tubempc on the PATH).
    (cd "$work" && PATH="$(dirname "$bin"):$PATH" sbatch --wait --array=0-$((n - 1)) --cpus-per-task=1 \
        --output="$work/slurm_%A_%a.out" "$src/reports/sweep/slurm_array.sh" "$grid") > "$work/sbatch.log" 2>&1 ||
      { echo "FAIL: sbatch"; cat "$work/sbatch.log" "$work"/slurm_*.out 2> /dev/null; exit 1; }
    ;;
  *) echo "usage: sweep_scheduler_test.sh parallel|slurm BIN SRC WORK"; exit 2 ;;
esac
dirs=()
for i in $(seq 0 $((n - 1))); do dirs+=("$work/sweep_$i"); done
"$bin" merge "${dirs[@]}" -o "$work/merged" > /dev/null || { echo "FAIL: merge"; exit 1; }
if cmp -s "$work/whole/sweep.csv" "$work/merged/sweep.csv"; then
  echo "ok: $mode: $n shards merged equal the unsharded sweep byte for byte ($(($(wc -l < "$work/whole/sweep.csv") - 1)) cells)"
else
  echo "FAIL: $mode: the merged table differs from the unsharded one"; diff "$work/whole/sweep.csv" "$work/merged/sweep.csv" | head; exit 1
fi
