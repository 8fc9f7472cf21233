#!/usr/bin/env bash
# Right or refused (issue 23): the sweep's cell files, identity and merge; the fit on pushes and
# on nonsense; output targets; readers' limits. Every check runs the program as a user would.
set -u
bin=$(realpath "$1"); src=$(realpath "$2"); work=$3
rm -rf "$work"; mkdir -p "$work"
fail=0
check() { if ! eval "$2"; then echo "FAILED: $1"; fail=1; else echo "ok: $1"; fi; }
one_line_error() {  # args: description, expected exit code, expected text, command...
  local what=$1 code=$2 key=$3; shift 3
  "$@" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?
  check "$what: exit $code" "[ $rc -eq $code ]"
  # Not through check's eval: the expected text may hold quotes.
  if [ "$(wc -l < "$work/err.txt")" -eq 1 ] && grep -q '^tubempc: error: ' "$work/err.txt" && grep -qF -- "$key" "$work/err.txt"; then
    echo "ok: $what: one line 'tubempc: error:' naming $key"
  else
    echo "FAILED: $what: one line 'tubempc: error:' naming $key"; fail=1
  fi
}
cores=$(nproc)

# --- Sweep: a small grid (4 cells) on its own scenario copy, so that the scenario can be edited.
mkdir -p "$work/exp"
cp "$src/datasets/scenarios/section3_lqr_tube.yaml" "$work/exp/base.yaml"
cat > "$work/exp/grid.yaml" <<GRID
kind: sweep
scenario: base.yaml
grid:
  plan: [straight_10]
  formulation: [nominal-mpc, lqr-tube]
  direction: [eq19]
  generator: [constant+]
  wbar: [0.1, 0.5]
GRID
g="$work/exp/grid.yaml"
"$bin" sweep "$g" -o "$work/all" > "$work/all.txt"; rc=$?
check "sweep of the small grid exits 0" "[ $rc -eq 0 ] && [ \$(wc -l < $work/all/sweep.csv) -eq 5 ]"
check "a plan's own CoM height that the scenario overrides is reported" "grep -qF 'note: plan straight_10 states com_height 0.78 m; the scenario'\''s model.com_height 0.8 m is used' $work/all.txt"
# One cell equals a direct run of the same scenario (the scenario's model.com_height = 0.8 in both).
sed -e 's/upper: 0.12, generator: constant, vertex: 1/upper: 0.5, generator: constant, vertex: 1/' -e 's/lower: -0.12/lower: -0.5/' \
  -e 's/^restriction: true/restriction: false/' "$work/exp/base.yaml" > "$work/exp/cell1.yaml"
"$bin" run "$work/exp/cell1.yaml" -o "$work/cell1" > /dev/null
fallen=$(sed -n 's/.*"fallen_at": \(-\?[0-9]*\).*/\1/p' "$work/cell1/summary.json")
check "sweep cell 1 (nominal MPC, wbar 0.5) falls where 'run' falls (sample $fallen)" "[ -n '$fallen' ] && grep -q '^1,straight_10,nominal-mpc,.*,$fallen\$' $work/all/sweep.csv"

# Corrupt cell files: each is redone on resume (named), and refused by merge (named).
cp -r "$work/all" "$work/bad"
printf 'garbage\n' > "$work/bad/cells/cell_0.csv"
: > "$work/bad/cells/cell_1.csv"
cp "$work/all/cells/cell_3.csv" "$work/bad/cells/cell_2.csv"          # another index's row
cat "$work/all/cells/cell_3.csv" "$work/all/cells/cell_3.csv" > "$work/bad/cells/cell_3.csv"  # two rows
one_line_error "merge refuses a garbage cell file" 2 "cell_" "$bin" merge "$work/bad" -o "$work/bad_m"
check "merge of corrupt cells writes nothing" "[ ! -e $work/bad_m/sweep.csv ]"
"$bin" sweep "$g" -o "$work/bad" > "$work/bad.txt"; rc=$?
check "resume redoes the four corrupt cells, naming each" "[ $rc -eq 0 ] && [ \$(grep -c 'redone' $work/bad.txt) -eq 4 ] && grep -q '4 run, 0 already done' $work/bad.txt"
check "the resumed table equals the clean one" "cmp -s $work/all/sweep.csv $work/bad/sweep.csv"
# A cell file of a shard that another shard also holds: merge refuses (exactly once).
"$bin" sweep "$g" -o "$work/s0" --shard 0/2 > /dev/null; "$bin" sweep "$g" -o "$work/s1" --shard 1/2 > /dev/null
"$bin" merge "$work/s0" "$work/s1" -o "$work/m" > /dev/null
check "two shards merge into the unsharded table" "cmp -s $work/all/sweep.csv $work/m/sweep.csv"
one_line_error "merge refuses the same shard twice" 2 "named twice" "$bin" merge "$work/s0" "$work/s0" "$work/s1" -o "$work/m2"
one_line_error "merge refuses overlapping shards" 2 "exactly once" "$bin" merge "$work/s0" "$work/s1" "$work/all" -o "$work/m3"
# Editing the base scenario between runs makes it another experiment.
sed -i 's/psi: 10}/psi: 20}/' "$work/exp/base.yaml"
one_line_error "resume after editing the scenario is refused" 2 "another grid or scenario" "$bin" sweep "$g" -o "$work/s0" --shard 0/2
"$bin" sweep "$g" -o "$work/s1e" --shard 1/2 > /dev/null
one_line_error "merge of shards of two scenario versions is refused" 2 "another grid" "$bin" merge "$work/s0" "$work/s1e" -o "$work/m4"
sed -i 's/psi: 20}/psi: 10}/' "$work/exp/base.yaml"
# Every base-scenario field is in the identity, the ones the field-by-field part lists and the
# ones it missed (observer:, before issue 34 item 7: an edited observer.rate_bound resumed with
# stale cells), and so are an included fragment and a plan file the grid names.
id_refused() {  # id_refused WHAT GRID OUT: the resume after the edit is refused, nothing rewritten
  cp "$3/sweep.csv" "$work/id_before.csv"
  one_line_error "resume after editing $1 is refused" 2 "another grid or scenario" "$bin" sweep "$2" -o "$3"
  check "the refused resume after editing $1 kept the table" "cmp -s $3/sweep.csv $work/id_before.csv"
}
id_redone_none() {  # id_redone_none WHAT GRID OUT: after the restore, the resume runs nothing
  "$bin" sweep "$2" -o "$3" > "$work/id.txt" 2>&1
  check "the resume after restoring $1 runs no cell" "grep -q ' 0 run, ' $work/id.txt"
}
for edit in 's/rate_bound: 0.001/rate_bound: 0.002/' 's/gravity: 9.81/gravity: 9.8/' 's/vertex: 1}$/vertex: 0}/' \
            's/^name: .*/name: renamed/'; do
  cp "$work/exp/base.yaml" "$work/exp/base.orig"
  sed -i "$edit" "$work/exp/base.yaml"
  if cmp -s "$work/exp/base.yaml" "$work/exp/base.orig"; then echo "FAILED: the edit $edit changed nothing"; fail=1; fi
  id_refused "the base scenario ($edit)" "$g" "$work/all"
  mv "$work/exp/base.orig" "$work/exp/base.yaml"
  id_redone_none "the base scenario ($edit)" "$g" "$work/all"
done
mkdir -p "$work/inc"
grep -v '^observer:' "$work/exp/base.yaml" > "$work/inc/base.yaml"
printf 'include: frag.yaml\n' >> "$work/inc/base.yaml"
printf '# a fragment, as tubempc fit writes one\nsimulation: {start: reference}\n' > "$work/inc/frag.yaml"
"$bin" standard-plans -o "$work/inc/plans" > /dev/null
sed "s|^scenario: .*|scenario: base.yaml|; s|^  plan: .*|  plan: [plans/straight_10.yaml]|" "$g" > "$work/inc/grid.yaml"
"$bin" sweep "$work/inc/grid.yaml" -o "$work/inc/out" > /dev/null 2>&1
check "a sweep on a scenario with an include and a plan file runs" "[ -f $work/inc/out/sweep.csv ]"
cp "$work/inc/frag.yaml" "$work/inc/frag.orig"; sed -i 's/start: reference/start: rest/' "$work/inc/frag.yaml"
id_refused "the included fragment" "$work/inc/grid.yaml" "$work/inc/out"
mv "$work/inc/frag.orig" "$work/inc/frag.yaml"; id_redone_none "the included fragment" "$work/inc/grid.yaml" "$work/inc/out"
cp "$work/inc/plans/straight_10.yaml" "$work/inc/plan.orig"
sed -i 's/index: 2, foot: right, x: 0.2,/index: 2, foot: right, x: 0.201,/' "$work/inc/plans/straight_10.yaml"  # one step 1 mm on
if cmp -s "$work/inc/plans/straight_10.yaml" "$work/inc/plan.orig"; then echo "FAILED: the plan edit changed nothing"; fail=1; fi
id_refused "the grid's plan file" "$work/inc/grid.yaml" "$work/inc/out"
mv "$work/inc/plan.orig" "$work/inc/plans/straight_10.yaml"; id_redone_none "the grid's plan file" "$work/inc/grid.yaml" "$work/inc/out"
one_line_error "--threads above the cores" 2 "--threads" "$bin" sweep "$g" -o "$work/t" --threads $((cores + 1))
check "the refused --threads wrote nothing" "[ ! -e $work/t ]"
# A huge grid is refused before any work by its estimate.
cat > "$work/exp/huge.yaml" <<GRID
kind: sweep
scenario: base.yaml
grid:
  formulation: [nominal-mpc, lqr-tube, nominal-is-mpc, restricted-is-mpc]
  direction: [eq17, eq18, eq19]
  generator: [constant+, constant-, flip, random, adversarial]
  wbar: [$(seq -s, 0.001 0.001 1.0 | sed 's/,$//')]
  horizon: [100, 200, 300, 400, 500]
GRID
start=$(date +%s)
one_line_error "a 300 000-cell grid is refused by its work estimate" 2 "--max-work" "$bin" sweep "$work/exp/huge.yaml" -o "$work/huge"
check "the huge grid is refused within 10 s and writes nothing" "[ \$(( \$(date +%s) - start )) -le 10 ] && [ ! -e $work/huge ]"
sed 's/^  horizon: .*/  delta: [1e-9]/' "$work/exp/huge.yaml" > "$work/exp/tiny_delta.yaml"
one_line_error "a sweep with delta 1e-9 names grid.delta" 2 "grid.delta" "$bin" sweep "$work/exp/tiny_delta.yaml" -o "$work/td"
# A full disk during a sweep is an output error: exit 1.
cat > "$work/exp/grid12.yaml" <<GRID
kind: sweep
scenario: base.yaml
grid:
  formulation: [nominal-mpc, lqr-tube, nominal-is-mpc, restricted-is-mpc]
  wbar: [0.1, 0.2, 0.3]
GRID
( ulimit -f 1; "$bin" sweep "$work/exp/grid12.yaml" -o "$work/full" > /dev/null 2> "$work/err.txt" ); rc=$?  # sweep.csv > 1 KiB
check "a failing write during a sweep exits 1 with one line" "[ $rc -eq 1 ] && [ \$(wc -l < $work/err.txt) -eq 1 ]"

# A cell that cannot be written inside the worker pool (its file name taken by a folder): the
# output error keeps its type across the pool, exit 1 (it was exit 2).
mkdir -p "$work/unwritable/cells/cell_2.csv"
"$bin" sweep "$g" -o "$work/unwritable" > /dev/null 2> "$work/err.txt"; rc=$?
check "a cell write failing in a worker exits 1 with one line" "[ $rc -eq 1 ] && [ \$(wc -l < $work/err.txt) -eq 1 ]"

# A worker killed mid-run: the resumed sweep equals an unsharded one byte for byte.
"$bin" sweep "$work/exp/grid12.yaml" -o "$work/g12" --threads 1 > /dev/null
"$bin" sweep "$work/exp/grid12.yaml" -o "$work/g12k" --threads 1 > /dev/null 2>&1 &
pid=$!
for _ in $(seq 1 200); do [ "$(ls "$work/g12k/cells" 2> /dev/null | wc -l)" -ge 3 ] && break; sleep 0.02; done
kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
done_before=$(ls "$work/g12k/cells" 2> /dev/null | grep -c '^cell_')
"$bin" sweep "$work/exp/grid12.yaml" -o "$work/g12k" > "$work/g12k.txt"
check "a sweep killed after $done_before of 12 cells resumes to the unsharded table" "cmp -s $work/g12/sweep.csv $work/g12k/sweep.csv"

# --- Gait scenarios: delta too small, --steps ignored.
for d in 1e-9 1e-7; do
  sed "s/delta: 0.01/delta: $d/" "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/d.yaml"
  one_line_error "gait delta $d names sampling.delta" 2 "sampling.delta" "$bin" run "$work/d.yaml" -o "$work/d"
done
one_line_error "run --steps on a gait scenario is refused" 2 "--steps" "$bin" run "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/st" --steps 10

# --- Output targets: never the working directory, its parent or a root; -o and --dump-qp apart.
mkdir -p "$work/cwd/inner"; echo keep > "$work/cwd/inner/mine.txt"
for t in . .. / "$work/cwd"; do
  ( cd "$work/cwd/inner" && "$bin" standard-plans -o "$t" > /dev/null 2> "$work/err.txt" ); rc=$?
  check "-o '$t' (holds the working directory) is refused with exit 2" "[ $rc -eq 2 ] && grep -q 'working directory\|filesystem root' $work/err.txt"
done
# sweep -o and merge -o take the same check (they used to skip it: `sweep -o /` wrote /cells).
printf 'kind: sweep\nscenario: %s\ngrid:\n  wbar: [0.1]\n' "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/og.yaml"
"$bin" sweep "$work/og.yaml" -o "$work/og_out" > /dev/null 2>&1
for t in . .. / "$work/cwd"; do
  ( cd "$work/cwd/inner" && "$bin" sweep "$work/og.yaml" -o "$t" > /dev/null 2> "$work/err.txt" ); rc=$?
  check "sweep -o '$t' (holds the working directory) is refused with exit 2" "[ $rc -eq 2 ] && grep -q 'sweep -o.*\(working directory\|filesystem root\)' $work/err.txt && [ ! -e /cells ] && [ ! -e /grid.id ]"
  ( cd "$work/cwd/inner" && "$bin" merge "$work/og_out" -o "$t" > /dev/null 2> "$work/err.txt" ); rc=$?
  check "merge -o '$t' (holds the working directory) is refused with exit 2" "[ $rc -eq 2 ] && grep -q 'merge -o.*\(working directory\|filesystem root\)' $work/err.txt && [ ! -e /sweep.csv ]"
done
check "the working directory is untouched" "[ -f $work/cwd/inner/mine.txt ] && [ \$(ls -A $work/cwd/inner | wc -l) -eq 1 ]"
mkdir -p "$work/loop"; ln -s loop_a "$work/loop/loop_b"; ln -s loop_b "$work/loop/loop_a"
"$bin" standard-plans -o "$work/loop" > /dev/null 2> "$work/err.txt"; rc=$?
check "a symlink loop inside the target is kept as it is" "[ $rc -eq 0 ] && [ -L $work/loop/loop_a ] && [ -L $work/loop/loop_b ] && [ -s $work/loop/straight_10.yaml ]"
one_line_error "run -o D --dump-qp D" 2 "--dump-qp" "$bin" run "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/dd" --dump-qp "$work/dd"
check "run -o D --dump-qp D wrote nothing" "[ ! -e $work/dd ]"

# --- Fit: a steady push is not lost in the ZMP offset; nonsense is refused; -o checked first.
cat > "$work/push.yaml" <<SC
kind: gait
model: {com_height: 0.8}
plan: {standard: straight_10}
disturbance:
  D: [0, 1, 0]
  time: continuous
  x: {lower: -0.3, upper: 0.3, generator: constant, vertex: 1}
  y: {lower: -0.3, upper: 0.3, generator: constant, vertex: 1}
SC
"$bin" simulate-log "$work/push.yaml" -o "$work/push.csv" --noise 0 --velocity-noise 0 > /dev/null
"$bin" fit "$work/push.csv" -o "$work/push_bounds.yaml" > "$work/fit.txt"; rc=$?
wx=$(sed -n 's/^  x: {lower: [^,]*, upper: \([^}]*\)}/\1/p' "$work/push_bounds.yaml")
check "fit of a constant 0.3 m/s^2 push: the fragment's bound covers it (upper $wx)" "[ $rc -eq 0 ] && awk -v w='$wx' 'BEGIN { exit !(w >= 0.3 - 1e-6 && w <= 0.31) }'"
awk -F, '/^#/ || /^t,/ { print; next } { $1 = $1 * 1000; print }' OFS=, "$work/push.csv" > "$work/ms.csv"
one_line_error "fit of a log in milliseconds is refused" 2 "refused" "$bin" fit "$work/ms.csv" -o "$work/ms_bounds.yaml"
check "the refused fit wrote no fragment" "[ ! -e $work/ms_bounds.yaml ]"
sed '0,/^t,/s/com_vx,com_vy/com_vy,com_vx/' "$work/push.csv" > "$work/swapped.csv"
# fit --deviation: W~ of the compensated formulations, written into the fragment, read back by an
# included scenario; a constant push is the observer's to take: W~ far narrower than W.
"$bin" fit "$work/push.csv" -o "$work/dev_bounds.yaml" --deviation 100 > "$work/dev.txt"; rc=$?
check "fit --deviation prints W~ per axis" "[ $rc -eq 0 ] && grep -q '^W~ (x)' $work/dev.txt && grep -q '^W~ (y)' $work/dev.txt"
cat > "$work/dev_scenario.yaml" <<SC
kind: gait
plan: {standard: straight_10}
formulation: compensated-lqr-tube
include: dev_bounds.yaml
SC
"$bin" run "$work/dev_scenario.yaml" -o "$work/dev_run" > "$work/dev_run.txt"; rc=$?
check "a scenario including the fragment with tube.deviation runs the compensated tube" "[ $rc -eq 0 ] && grep -q balanced $work/dev_run.txt"
dev_hi=$(sed -n 's/.*deviation: {x: {lower: [^,]*, upper: \([^}]*\)}.*/\1/p' "$work/dev_bounds.yaml")
check "W~ of a constant 0.3 push (upper $dev_hi) is below a tenth of it" "awk -v w='$dev_hi' 'BEGIN { exit !(w >= 0 && w < 0.03) }'"
"$bin" simulate-log "$work/push.yaml" -o "$work/nov_dev.csv" --no-velocity > /dev/null
one_line_error "fit --deviation on a log without the CoM velocity" 2 "com_vx" "$bin" fit "$work/nov_dev.csv" -o "$work/nv.yaml" --deviation 100
check "the refused fit --deviation wrote no fragment" "[ ! -e $work/nv.yaml ]"
"$bin" simulate-log "$work/push.yaml" -o "$work/noisy.csv" > /dev/null
sed '0,/^t,/s/com_vx,com_vy/com_vy,com_vx/' "$work/noisy.csv" > "$work/swapped.csv"
one_line_error "fit with the velocity columns swapped is refused" 2 "refused" "$bin" fit "$work/swapped.csv" -o "$work/sw_bounds.yaml"
# fit --omega: the velocity columns swapped are still refused (a units check, not an omega one);
# an omega whose CoM height is not physical is refused naming --omega; neither writes a fragment.
one_line_error "fit --omega with the velocity columns swapped is refused" 2 "velocity disagrees" "$bin" fit "$work/swapped.csv" -o "$work/sw_given.yaml" --omega 3.5
one_line_error "fit --omega 100 (h = 1 mm) is refused" 2 "--omega = 100" "$bin" fit "$work/push.csv" -o "$work/o100.yaml" --omega 100
check "the refused fits --omega wrote no fragment" "[ ! -e $work/sw_given.yaml ] && [ ! -e $work/o100.yaml ]"
"$bin" fit "$work/push.csv" -o "$work/given.yaml" --omega 3.5 > "$work/given.txt"; rc=$?
check "fit --omega holds omega and writes omega_error 0" "[ $rc -eq 0 ] && grep -q 'given (not fitted)' $work/given.txt && grep -q 'omega_error: 0' $work/given.yaml"
"$bin" simulate-log "$work/push.yaml" -o "$work/nov.csv" --no-velocity > /dev/null
one_line_error "fit with --window 3 on a position-only log is refused" 2 "refused" "$bin" fit "$work/nov.csv" -o "$work/w3.yaml" --window 3
one_line_error "fit -o the input log" 2 "input file" "$bin" fit "$work/push.csv" -o "$work/push.csv"
check "the log was not overwritten" "head -1 $work/push.csv | grep -q '^# tubempc simulate-log'"
mkdir -p "$work/adir"
start=$(date +%s)
one_line_error "fit -o a folder, checked before the fit" 2 "-o" "$bin" fit "$work/push.csv" -o "$work/adir"
one_line_error "simulate-log -o a folder, checked before the run" 2 "-o" "$bin" simulate-log "$work/push.yaml" -o "$work/adir"
check "both refusals before any work (within 2 s)" "[ \$(( \$(date +%s) - start )) -le 2 ]"
"$bin" fit "$work/swapped.csv" -o "$work/x.yaml" > "$work/fit_out.txt" 2> "$work/fit_err.txt"
check "a refused fit prints no glog lines" "! grep -q '^[IWEF][0-9]\{4\}' $work/fit_err.txt $work/fit_out.txt"

# --- bench-compare: a file without repetitions is refused naming it; a planted 30 % slowdown exits 1.
mkdir -p "$work/one_rep"
printf '{"context": {"host_name": "vm"}, "benchmarks": [{"name": "BM_A", "run_name": "BM_A", "run_type": "iteration", "real_time": 1, "cpu_time": 1, "time_unit": "ns"}]}\n' > "$work/one_rep/bench_qp.json"
one_line_error "bench-compare of a file with one repetition per benchmark" 2 "bench_qp.json" "$bin" bench-compare "$work/one_rep/bench_qp.json" "$work/one_rep/bench_qp.json"
bench_file() {  # $1 the time of BM_Solve's first repetition
  printf '{"context": {"host_name": "vm", "num_cpus": 2, "mhz_per_cpu": 2600}, "benchmarks": ['
  for i in 0 1 2 3 4; do
    t=$(awk -v b="$1" -v i="$i" 'BEGIN { print b * (1 + 0.01 * i) }')
    [ "$i" -gt 0 ] && printf ','
    printf '{"name": "BM_Solve", "run_name": "BM_Solve", "run_type": "iteration", "real_time": %s, "cpu_time": %s, "time_unit": "ns"}' "$t" "$t"
  done
  printf ']}\n'
}
bench_file 1000 > "$work/bench_old.json"
bench_file 1300 > "$work/bench_new.json"
"$bin" bench-compare "$work/bench_old.json" "$work/bench_new.json" > "$work/bench_cmp.md"; rc=$?
check "bench-compare flags a 30 % slowdown and exits 1" "[ $rc -eq 1 ] && grep -q 'BM_Solve.*slower' $work/bench_cmp.md"
"$bin" bench-compare "$work/bench_new.json" "$work/bench_old.json" > /dev/null; rc=$?
check "bench-compare of the speed-up exits 0" "[ $rc -eq 0 ]"

# --- The history (issue 36): records appended, never rewritten; bad records refused naming the
# file, with nothing written.
hist=$work/history
printf 'compiler: c++ 12\nModel name: test CPU\ncores: 2\n' > "$work/machine.txt"
cat > "$work/verdict.json" <<'VERDICT'
{"seed": 20261102, "samples_per_property": 1500, "passed": false, "failed": 1, "tests": [
 {"kind": "program", "suite": "junit", "name": "test_sets.nightly", "status": "failed", "seconds": 3.5},
 {"kind": "case", "suite": "test_sets", "name": "Sets.Nested", "status": "failed", "seconds": 1.0}]}
VERDICT
"$bin" history-record --kind verify --input "$work/verdict.json" --machine "$work/machine.txt" --commit 0123456789abcdef \
  --date 2026-11-02T03:00:00Z -d "$hist" > /dev/null; rc=$?
rec=$hist/20261102T030000Z_0123456789ab_verify.json
check "history-record writes the verify record" "[ $rc -eq 0 ] && [ -f $rec ]"
cp "$rec" "$work/rec_before.json"
one_line_error "a second record of the same run" 2 "already records" "$bin" history-record --kind verify --input "$work/verdict.json" \
  --machine "$work/machine.txt" --commit 0123456789abcdef --date 2026-11-02T03:00:00Z -d "$hist"
check "the older record is untouched" "cmp -s $rec $work/rec_before.json"
one_line_error "history-record of a benchmark file without repetitions" 2 "one_rep/bench_qp.json" "$bin" history-record --kind bench \
  --input "$work/one_rep/bench_qp.json" --machine "$work/machine.txt" --commit 0123456789abcdef --date 2026-11-02T04:00:00Z -d "$hist"
one_line_error "history-record with a bad --date" 2 "--date" "$bin" history-record --kind verify --input "$work/verdict.json" \
  --machine "$work/machine.txt" --commit 0123456789abcdef --date 2026-11-02 -d "$hist"
one_line_error "history-record with a bad --commit" 2 "--commit" "$bin" history-record --kind verify --input "$work/verdict.json" \
  --machine "$work/machine.txt" --commit HEAD -d "$hist"
check "refused records wrote nothing" "[ \$(ls $hist | wc -l) -eq 1 ]"
"$bin" history "$hist" -o "$work/page" > "$work/page_out.txt"; rc=$?
check "history writes the page and names the failing night's replay" "[ $rc -eq 0 ] && [ -f $work/page/index.html ] && grep -qF 'TUBEMPC_NIGHTLY_SEED=20261102 ctest --preset nightly' $work/page_out.txt"
cp -r "$hist" "$work/hist_dup"; cp "$rec" "$work/hist_dup/copy.json"
one_line_error "two records claiming one run" 2 "same run" "$bin" history "$work/hist_dup" -o "$work/page_dup"
check "no page for two records of one run" "[ ! -e $work/page_dup ]"
mkdir -p "$work/hist_cut"; head -c 200 "$rec" > "$work/hist_cut/$(basename "$rec")"
one_line_error "a truncated record" 2 "$(basename "$rec")" "$bin" history "$work/hist_cut" -o "$work/page_cut"
check "no page for a truncated record" "[ ! -e $work/page_cut ]"
mkdir -p "$work/hist_future"; sed 's/"version": 1/"version": 9/' "$rec" > "$work/hist_future/$(basename "$rec")"
one_line_error "a record of a later format version" 2 "version 9 is newer" "$bin" history "$work/hist_future" -o "$work/page_future"
check "no page for a later version" "[ ! -e $work/page_future ]"
"$bin" history "$work/hist_cut" -o "$work/page" > /dev/null 2>&1
check "a refused page keeps the previous page" "[ -f $work/page/index.html ]"
one_line_error "history -o the history folder itself" 2 "holds the history folder" "$bin" history "$hist" -o "$hist"
one_line_error "history -o a folder that holds the history folder" 2 "holds the history folder" "$bin" history "$hist" -o "$work"
"$bin" history "$hist" -o "$hist/page" > /dev/null; rc=$?
check "history -o a subfolder of the history folder (the example's layout)" "[ $rc -eq 0 ] && [ -f $hist/page/index.html ] && [ \$(ls $hist/*.json | wc -l) -eq 1 ]"

# --- Readers: strict numbers, one mapping per column, no duplicate JSON keys, bounded depth.
sed '0,/^0,/s/^0,/0x0,/' "$work/push.csv" > "$work/hex.csv"
one_line_error "a hexadecimal number in a log" 2 "0x0" "$bin" fit "$work/hex.csv" -o "$work/h.yaml"
sed '0,/^0,/s/^0,/ 0,/' "$work/push.csv" > "$work/space.csv"
one_line_error "a leading space in a log field" 2 "' 0'" "$bin" fit "$work/space.csv" -o "$work/h.yaml"
one_line_error "a column mapped to two quantities" 2 "mapped to both" "$bin" fit "$work/push.csv" -o "$work/h.yaml" --columns com_x=com_y
printf '{"context": {}, "benchmarks": [], "benchmarks": []}' > "$work/dup_bench.json"
one_line_error "--bench JSON with a duplicate key" 2 "duplicate key" "$bin" compare "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/c" --bench "$work/dup_bench.json"
python3 -c "print('[' * 70000 + ']' * 70000)" > "$work/deep.json"
one_line_error "a QP nested 70 000 levels deep" 2 "nested deeper" "$bin" qp-solve "$work/deep.json"
sed 's|^plant: .*|plant: {kind: robot}|' "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pk.yaml"
one_line_error "an unknown plant.kind" 2 "plant.kind" "$bin" run "$work/pk.yaml" -o "$work/pk"
sed 's|^plant: .*|plant: {kind: mujoco}|' "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pm.yaml"
one_line_error "plant.kind: mujoco without a robot description" 2 "plant.robot" "$bin" run "$work/pm.yaml" -o "$work/pm"
sed 's|^plant: .*|plant: {kind: mujoco, model: ../robots/jvrc1/xml/scene.xml}|' "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pold.yaml"
one_line_error "the old plant.model key (replaced by plant.robot)" 2 "plant.model: replaced by plant.robot" "$bin" run "$work/pold.yaml" -o "$work/pold"
sed 's|^plant: .*|plant: {kind: mujoco, robot: no/such/robot.yaml}|' "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pn.yaml"
one_line_error "a robot description that does not exist (bad input: exit 2, naming plant.robot)" 2 "plant.robot: robot description $work/no/such/robot.yaml" "$bin" run "$work/pn.yaml" -o "$work/pn"
# A robot description of a copy of JVRC-1 (rd_robot); each case edits one thing of it.
rm -rf "$work/rd_robot"; cp -r "$src/datasets/robots/jvrc1" "$work/rd_robot"
cp "$work/rd_robot/robot.yaml" "$work/rd_robot/robot.orig"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $work/rd_robot/robot.yaml}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pf.yaml"
rd_case() {  # rd_case WHAT SED_EXPRESSION EXPECTED_TEXT: one edit of the description, refused naming it
  sed "$2" "$work/rd_robot/robot.orig" > "$work/rd_robot/robot.yaml"
  one_line_error "$1 (exit 2, naming plant.robot and the description's key)" 2 "$3" "$bin" run "$work/pf.yaml" -o "$work/pf"
  check "... writes nothing" "[ ! -e $work/pf ]"
}
if "$bin" run "$work/pf.yaml" -o "$work/pf_probe" 2>&1 | grep -q "has no MuJoCo"; then
  echo "skipped: the robot description cases (this build has no MuJoCo)"
else
  rm -rf "$work/pf_probe"
  rd_case "a foot body the model does not have" 's/left: L_ANKLE_P_S/left: L_FOOT_X/' \
    "plant.robot: robot description $work/rd_robot/robot.yaml: feet.left: the model $work/rd_robot/xml/scene.xml has no body named 'L_FOOT_X'"
  rd_case "a leg joint the model does not have" 's/L_HIP_Y, L_KNEE/L_HIP_Y, L_KNEE_X/' "legs.left[3]: the model $work/rd_robot/xml/scene.xml has no joint named 'L_KNEE_X'"
  rd_case "a half-sitting joint the model does not have" 's/  R_ELBOW_P: -0.52/  R_ELBOW_X: -0.52/' "half_sitting.R_ELBOW_X: the model"
  rd_case "a base body the model does not have" 's/^base_body: PELVIS_S/base_body: PELVIS/' "base_body: the model $work/rd_robot/xml/scene.xml has no body named 'PELVIS'"
  rd_case "an unknown sole kind" 's/sole: mesh_bottom_face/sole: spheres/' "feet.sole: expected mesh_bottom_face or contact_spheres, got 'spheres'"
  rd_case "contact_spheres on a foot without four spheres" 's/sole: mesh_bottom_face/sole: contact_spheres/' "feet.sole: contact_spheres needs four colliding spheres on body 'L_ANKLE_P_S', it has 0"
  rd_case "an unknown key" 's/^floor_geom: floor/floor_gem: floor/' "floor_gem: unknown key"
  rd_case "a missing key" '/^steps_per_sample/d' "steps_per_sample: missing"
  rd_case "a CoM feedback gain below 0" 's/^com_height: /com_feedback: {position: -0.5}\ncom_height: /' "com_feedback.position: expected a gain in [0, 10], got -0.5"
  rd_case "a CoM feedback gain above 10" 's/^com_height: /com_feedback: {position: 10.5}\ncom_height: /' "com_feedback.position: expected a gain in [0, 10], got 10.5"
  rd_case "a CoM velocity feedback above 10 s" 's/^com_height: /com_feedback: {velocity: 12}\ncom_height: /' "com_feedback.velocity: expected s in [0, 10], got 12"
  rd_case "a CoM velocity feedback below 0" 's/^com_height: /com_feedback: {velocity: -1}\ncom_height: /' "com_feedback.velocity: expected s in [0, 10], got -1"
  # Values quoted as written (common/number_text.hpp), not in std::to_string's six fixed decimals.
  rd_case "a tiny negative leg stiffness" 's/^  leg_stiffness: 100000 /  leg_stiffness: -1e-6 /' "servo.leg_stiffness: expected a positive number, got -1e-06"
  rd_case "a fall height above the CoM height" 's/^fall_pelvis_height: 0.5 /fall_pelvis_height: 0.9 /' "fall_pelvis_height: expected a height below com_height (0.8 m), got 0.9"
  rd_case "an unknown key of com_feedback" 's/^com_height: /com_feedback: {damping: 0.1}\ncom_height: /' "com_feedback.damping: unknown key"
  rd_case "a gain file that does not exist" 's|gains_file: pdgains/PDgains_sim.dat|gains_file: no_such_gains.dat|' "servo.gains_file: $work/rd_robot/no_such_gains.dat cannot be read"
  rd_case "a control sample that is not the scenario's delta" 's/^steps_per_sample: 10 /steps_per_sample: 20 /' "sampling.delta: 0.01 s is not the control sample of JVRC-1, 20 steps"
  printf '<mujoco model="broken">\n  <worldbody>\n    <body name="x">\n' > "$work/rd_robot/xml/malformed.xml"
  rd_case "a malformed MJCF (MuJoCo's own text)" 's|^model: xml/scene.xml |model: xml/malformed.xml |' "model: $work/rd_robot/xml/malformed.xml does not load: "
  cp "$work/rd_robot/robot.orig" "$work/rd_robot/robot.yaml"
  sed "s|^plant: .*|plant: {kind: mujoco, robot: $src/datasets/robots/jvrc1/robot.yaml, com_height: 0.45}|" \
    "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/plow.yaml"
  one_line_error "plant.com_height below the fall height" 2 "plant.com_height: 0.45" "$bin" run "$work/plow.yaml" -o "$work/plow"
  check "... writes nothing" "[ ! -e $work/plow ]"
fi
# Pushes on the robot and the robot report (issue 20).
robot_model="$src/datasets/robots/jvrc1/robot.yaml"
# The stabiliser's keys (plant.stabiliser, robot/humanoid_gait.hpp): each bad value named, the LIP refuses it.
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, stabiliser: {zmp_gain: -1}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pz.yaml"
one_line_error "a negative stabiliser gain" 2 "plant.stabiliser.zmp_gain: expected 1/s^2 in [0, 1000], got -1" "$bin" run "$work/pz.yaml" -o "$work/pz"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, stabiliser: {zmp_gain: 50, bandwidth: 0}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pzb.yaml"
one_line_error "a stabiliser bandwidth of 0" 2 "plant.stabiliser.bandwidth: expected rad/s in (0, 50], got 0" "$bin" run "$work/pzb.yaml" -o "$work/pzb"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, stabiliser: {bandwidth: 2}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pzg.yaml"
one_line_error "a stabiliser without its gain" 2 "plant.stabiliser.zmp_gain: missing" "$bin" run "$work/pzg.yaml" -o "$work/pzg"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, start_stand: -1}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pss.yaml"
one_line_error "a negative start stand" 2 "plant.start_stand: expected s in [0, 10], got -1" "$bin" run "$work/pss.yaml" -o "$work/pss"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, correction_ramp: 1}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pcr.yaml"
one_line_error "a correction ramp that is not a boolean" 2 "plant.correction_ramp: expected true or false, got '1'" "$bin" run "$work/pcr.yaml" -o "$work/pcr"
sed "s|^plant: .*|plant: {kind: lip, correction_ramp: true}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pcrl.yaml"
one_line_error "a correction ramp on the LIP" 2 "plant.correction_ramp: only for plant.kind: mujoco" "$bin" run "$work/pcrl.yaml" -o "$work/pcrl"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, landing_from_stance: yes please}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/plf.yaml"
one_line_error "a landing correction that is not a boolean" 2 "plant.landing_from_stance: expected true or false, got 'yes please'" "$bin" run "$work/plf.yaml" -o "$work/plf"
sed "s|^plant: .*|plant: {kind: lip, landing_from_stance: true}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/plfl.yaml"
one_line_error "a landing correction on the LIP" 2 "plant.landing_from_stance: only for plant.kind: mujoco" "$bin" run "$work/plfl.yaml" -o "$work/plfl"
sed "s|^plant: .*|plant: {kind: lip, stabiliser: {zmp_gain: 50}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pzl.yaml"
one_line_error "a stabiliser on the LIP" 2 "plant.stabiliser: only for plant.kind: mujoco" "$bin" run "$work/pzl.yaml" -o "$work/pzl"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, push: {direction: up, impulse: 5}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pu.yaml"
one_line_error "a push direction that is not one" 2 "plant.push.direction" "$bin" run "$work/pu.yaml" -o "$work/pu"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, push: {direction: left, step: 3}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pi.yaml"
one_line_error "a push without an impulse" 2 "plant.push.impulse: a push needs its impulse" "$bin" run "$work/pi.yaml" -o "$work/pi"
check "... writes nothing" "[ ! -e $work/pi ]"
sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, push: {step: 99, impulse: 5}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/ps.yaml"
if "$bin" run "$work/ps.yaml" -o "$work/ps_probe" 2>&1 | grep -q "has no MuJoCo"; then
  echo "skipped: the robot push step case (this build has no MuJoCo)"
else
  one_line_error "a push step the plan lacks" 2 "plant.push.step" "$bin" run "$work/ps.yaml" -o "$work/ps"
  # A pushed run says so: summary.json's "push", the filmstrip's title and arrow (issue 35 item 8).
  sed "s|^plant: .*|plant: {kind: mujoco, robot: $robot_model, push: {direction: left, step: 3, impulse: 5}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pp.yaml"
  "$bin" run "$work/pp.yaml" -o "$work/pp" > /dev/null 2>&1
  check "a pushed robot run's summary.json states the push" \
    "python3 -c 'import json, sys; p = json.load(open(sys.argv[1]))[\"push\"]; sys.exit(0 if p[\"impulse\"] == 5 and p[\"direction\"] == [0, 1] else 1)' $work/pp/summary.json"
  check "... and its filmstrip's titles" "grep -q 'pushed 5 N s' $work/pp/filmstrip_top.svg && grep -q 'pushed 5 N s' $work/pp/filmstrip_side.svg"
  check "a refused pushed run writes nothing" "[ ! -e $work/ps ]"
  one_line_error "robot-report with a push plan not in --plans-dir" 2 "plan file $src/datasets/plans/g1/nope.yaml: cannot read" "$bin" robot-report "$src/datasets/scenarios/g1_stabilised.yaml" --plans-dir "$src/datasets/plans/g1" --push-plans straight_10,nope -o "$work/rrp"
  check "... writes nothing" "[ ! -e $work/rrp ]"
fi
sed "s|^plant: .*|plant: {kind: lip, push: {impulse: 5}}|" "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pl.yaml"
one_line_error "a push on the LIP plant" 2 "plant.push" "$bin" run "$work/pl.yaml" -o "$work/pl"
one_line_error "robot-report on a LIP scenario" 2 "plant.kind" "$bin" robot-report "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/rr"
check "a refused robot report writes nothing" "[ ! -e $work/rr ]"
printf 'kind: sweep\nscenario: %s\nmeasure: robot-push-margin\n' "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/pg1.yaml"
one_line_error "a push-margin sweep on a LIP scenario" 2 "measure" "$bin" sweep "$work/pg1.yaml" -o "$work/pg1"
printf 'kind: sweep\nscenario: %s\ngrid:\n  push_direction: [left]\n' "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/pg2.yaml"
one_line_error "grid.push_direction without the push measure" 2 "grid.push_direction" "$bin" sweep "$work/pg2.yaml" -o "$work/pg2"
printf 'kind: sweep\nscenario: %s\nmeasure: robot-push-margin\ngrid:\n  wbar: [0.1]\n' "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/pg3.yaml"
one_line_error "grid.wbar in a push-margin sweep" 2 "grid.wbar" "$bin" sweep "$work/pg3.yaml" -o "$work/pg3"
# Robot grids: keys that would label rows with values never applied are refused (issue 35 item 3).
for k in omega_error generator; do
  [ $k = omega_error ] && v='[-0.1, 0.1]' || v='[constant+, random]'
  printf 'kind: sweep\nscenario: %s\ngrid:\n  %s: %s\n' "$src/datasets/scenarios/jvrc1_open_loop.yaml" $k "$v" > "$work/rg_$k.yaml"
  one_line_error "grid.$k on a robot base scenario" 2 "grid.$k" "$bin" sweep "$work/rg_$k.yaml" -o "$work/rg_$k"
  check "... writes nothing" "[ ! -e $work/rg_$k ]"
done
one_line_error "run --disturbance on a robot scenario" 2 "--disturbance" "$bin" run "$src/datasets/scenarios/jvrc1_open_loop.yaml" -o "$work/rd" --disturbance random
check "... writes nothing" "[ ! -e $work/rd ]"
# A resumed robot sweep redoes its cells when any plant input changed: plant.push, the model's
# files (an included MJCF, the PD gains), and keeps them when the compiled model is the same
# (a comment). Before, the identity hashed neither the push nor any file's bytes (issue 35 item 1).
if "$bin" run "$work/pf.yaml" -o "$work/pf_probe2" 2>&1 | grep -q "has no MuJoCo"; then
  echo "skipped: the robot sweep identity cases (this build has no MuJoCo)"
else
  rm -rf "$work/rs_robot" "$work/rs"; cp -r "$src/datasets/robots/jvrc1" "$work/rs_robot"
  rs_scenario() {  # rs_scenario IMPULSE
    sed "s|^plant: .*|plant: {kind: mujoco, robot: $work/rs_robot/robot.yaml, push: {step: 2, duration: 0.1, impulse: $1}}|" \
      "$src/datasets/scenarios/jvrc1_open_loop.yaml" > "$work/rs_base.yaml"
  }
  rs_scenario 1
  printf 'kind: sweep\nscenario: %s\ngrid:\n  formulation: [nominal-mpc]\n' "$work/rs_base.yaml" > "$work/rs_grid.yaml"
  rs_resume() {  # rs_resume WHAT EXPECTED_RUN
    "$bin" sweep "$work/rs_grid.yaml" -o "$work/rs" > "$work/out.txt" 2>&1; local rc=$?
    check "robot sweep, $1: exit 0 and $2 cell(s) run ($(grep -o '[0-9]* run, [0-9]* already done' $work/out.txt))" \
      "[ $rc -eq 0 ] && grep -q ': $2 run, ' $work/out.txt"
  }
  rs_refused() {  # rs_refused WHAT: the folder holds another plant's cells: refused, the cells kept
    "$bin" sweep "$work/rs_grid.yaml" -o "$work/rs" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?
    check "robot sweep, $1: the resume is refused (exit 2, another grid's cells) and the cell is kept" \
      "[ $rc -eq 2 ] && grep -q 'holds cells of another grid or scenario' $work/err.txt && [ -f $work/rs/cells/cell_0.csv ]"
  }
  rs_resume "first run" 1
  rs_resume "resumed unchanged" 0
  rs_scenario 30; rs_refused "plant.push.impulse edited"
  rs_scenario 1; rs_resume "plant.push.impulse restored" 0
  sed -i 's|push: {step: 2, duration: 0.1, impulse: 1}}|push: {step: 2, duration: 0.1, impulse: 1}, stabiliser: {zmp_gain: 50}}|' "$work/rs_base.yaml"
  rs_refused "plant.stabiliser added"
  rs_scenario 1; rs_resume "the stabiliser removed" 0
  cp "$work/rs_robot/xml/jvrc1.xml" "$work/rs_jvrc1.xml"
  sed -i 's|<mujoco model="jvrc1">|<mujoco model="jvrc1"><!-- a comment changes no compiled byte -->|' "$work/rs_robot/xml/jvrc1.xml"
  rs_resume "a comment in the included MJCF" 0
  sed -i '0,/mass="/s/mass="\([0-9.]*\)"/mass="\11"/' "$work/rs_robot/xml/jvrc1.xml"
  rs_refused "a body mass in the included MJCF edited"
  cp "$work/rs_jvrc1.xml" "$work/rs_robot/xml/jvrc1.xml"; rs_resume "the MJCF restored" 0
  sed -i '1s/^\([0-9.]*\)/\11/' "$work/rs_robot/pdgains/PDgains_sim.dat"
  rs_refused "the PD gain file edited"
  cp "$src/datasets/robots/jvrc1/pdgains/PDgains_sim.dat" "$work/rs_robot/pdgains/PDgains_sim.dat"; rs_resume "the PD gains restored" 0
  sed -i 's/^  swing_leg_damping: 600 /  swing_leg_damping: 500 /' "$work/rs_robot/robot.yaml"
  rs_refused "the robot description's servo edited"
  printf 'kind: sweep\nscenario: %s\ngrid:\n  formulation: [nominal-mpc, lqr-tube]\n' "$work/rs_base.yaml" > "$work/rs_grid2.yaml"
  rs_scenario 30; "$bin" sweep "$work/rs_grid2.yaml" -o "$work/rs_b" --shard 0/2 > /dev/null 2>&1
  rs_scenario 1; "$bin" sweep "$work/rs_grid2.yaml" -o "$work/rs_c" --shard 1/2 > /dev/null 2>&1
  one_line_error "merge of robot shards run with different pushes" 2 "holds another grid's cells" "$bin" merge "$work/rs_b" "$work/rs_c" -o "$work/rs_m"
  check "... writes nothing" "[ ! -e $work/rs_m ]"
fi
sed 's|^  x: {lower: -0.12, upper: 0.12, generator: constant, vertex: 1}|  x: {lower: 0.1, upper: 0.12, generator: pulse, pulse_start: 5, pulse_samples: 10}|' \
  "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/pulse.yaml"
one_line_error "a pulse whose W does not contain 0" 2 "disturbance.x" "$bin" run "$work/pulse.yaml" -o "$work/pulse"
"$bin" walk-qps -o "$work/wq" --horizon 200 > /dev/null
one_line_error "the exact oracle refuses a QP beyond its work limit" 2 "--exact-max-work" "$bin" qp-solve "$work/wq/qp_0.json" --solver exact
python3 -c "print('{\"format\": ' + '[' * 30000 + ']' * 30000 + '}')" > "$work/deep2.json"
"$bin" qp-solve "$work/deep2.json" > /dev/null 2> "$work/err.txt"
check "error lines stay short (30 000 levels: $(wc -c < $work/err.txt) bytes)" "[ \$(wc -c < $work/err.txt) -le 1100 ]"
python3 -c "print('kind: gait\nplan: ' + '[' * 70000 + ']' * 70000)" > "$work/deep.yaml"
one_line_error "a scenario nested 70 000 levels deep" 2 "nested deeper" "$bin" run "$work/deep.yaml" -o "$work/dy"
mkdir -p "$work/empty_plans" "$work/bad_plans"; echo "name: [" > "$work/bad_plans/bad.yaml"
one_line_error "compare --plans on an empty folder" 2 "no readable plan" "$bin" compare "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/ce" --plans "$work/empty_plans"
one_line_error "compare --plans on a folder of bad plans" 2 "no readable plan" "$bin" compare "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/cb" --plans "$work/bad_plans"
one_line_error "compare with --plans given twice for three scenarios" 2 "--plans: given 2 times for 3 scenarios" "$bin" compare "$src/datasets/scenarios/section3_lqr_tube.yaml" "$src/datasets/scenarios/section4_is_mpc.yaml" "$src/datasets/scenarios/section2_3.yaml" -o "$work/cp" --plans "$src/datasets/plans" --plans "$src/datasets/plans"
one_line_error "compare with a scenario given twice" 2 "given twice" "$bin" compare "$src/datasets/scenarios/section3_lqr_tube.yaml" "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/cd"
check "the refused compares wrote nothing" "[ ! -e $work/ce ] && [ ! -e $work/cb ] && [ ! -e $work/cp ] && [ ! -e $work/cd ]"

# --- The formulation registry (issue 17): --help lists every key; a key the registry lacks is
# refused naming the field, from the command line and from a scenario or grid file.
"$bin" --help > "$work/help.txt" 2>&1
for key in nominal-mpc lqr-tube nominal-is-mpc restricted-is-mpc shrinking-box-is-mpc tracking-is-mpc restricted-tracking-is-mpc; do
  check "--help lists $key" "grep -q '^  $key: ' $work/help.txt"
done
one_line_error "run --formulation with an unknown key" 2 "--formulation: 'no-such' is not one of nominal-mpc" "$bin" run "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/rf" --formulation no-such
sed 's/^formulation: lqr-tube/formulation: no-such/' "$src/datasets/scenarios/section3_lqr_tube.yaml" | grep -v '^restriction:' > "$work/exp/badkey.yaml"
check "... and lists the registered keys" "grep -q 'is not one of nominal-mpc, lqr-tube, nominal-is-mpc' $work/err.txt"
one_line_error "a scenario with an unknown formulation" 2 "error: formulation: 'no-such' is not one of" "$bin" run "$work/exp/badkey.yaml" -o "$work/rk"
sed 's/^formulation: lqr-tube/formulation: tracking-is-mpc/' "$src/datasets/scenarios/section3_lqr_tube.yaml" | grep -v '^lqr:' > "$work/exp/withres.yaml"
one_line_error "restriction: with a key that states its own" 2 "restriction: only with formulation lqr-tube or is-mpc" "$bin" run "$work/exp/withres.yaml" -o "$work/rr"
check "the refused runs wrote nothing" "[ ! -e $work/rf ] && [ ! -e $work/rk ] && [ ! -e $work/rr ]"
"$bin" run "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/rt" --formulation restricted-tracking-is-mpc > "$work/out.txt" 2>&1
check "run --formulation restricted-tracking-is-mpc runs the registry's entry" "grep -q 'balanced' $work/out.txt && [ -f $work/rt/summary.json ]"

[ $fail -eq 0 ] && echo "cli_refusal: all checks passed"
exit $fail
