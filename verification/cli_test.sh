#!/usr/bin/env bash
# The tubempc program: exit codes, one-line errors, the documented outputs.
set -u
bin=$1; src=$2; work=$3
rm -rf "$work"; mkdir -p "$work"
fail=0
check() { if ! eval "$2"; then echo "FAILED: $1"; fail=1; else echo "ok: $1"; fi; }

"$bin" sets "$src/datasets/scenarios/section2_3.yaml" > "$work/sets.csv"; rc=$?
check "sets exits 0" "[ $rc -eq 0 ]"
check "sets prints N+1 rows of bounds" "[ \$(grep -c '^[0-9]' $work/sets.csv) -eq 21 ]"
check "sets prints the R_inf summary" "grep -q '^# rinf: s = ' $work/sets.csv"

"$bin" run "$src/datasets/scenarios/section2_3.yaml" -o "$work/run" --dump-qp "$work/qps" > /dev/null; rc=$?
check "run exits 0" "[ $rc -eq 0 ]"
check "run writes trajectory.csv and summary.json" "[ -s $work/run/trajectory.csv ] && [ -s $work/run/summary.json ]"
check "restricted run has no output violation" "grep -q '\"output_violations\": 0' $work/run/summary.json"
"$bin" run "$src/datasets/scenarios/section2_3.yaml" -o "$work/nominal" --nominal > /dev/null
check "nominal run violates" "! grep -q '\"output_violations\": 0' $work/nominal/summary.json"

"$bin" qp-solve "$work/qps/qp_0.json" > "$work/dense.txt"; rc=$?
"$bin" qp-solve "$work/qps/qp_0.json" --solver exact > "$work/exact.txt"
check "qp-solve exits 0" "[ $rc -eq 0 ] && grep -q 'status: OPTIMAL' $work/dense.txt && grep -q 'status: OPTIMAL' $work/exact.txt"

printf 'system: {A: [[1]], B: [[1]], C: [[1]]}\nconstraints: {}\ndisturbance: {lower: [0], upper: [1]}\nlqr: {}\nmpc: {horizon: -1}\n' > "$work/bad.yaml"
"$bin" run "$work/bad.yaml" -o "$work/bad" 2> "$work/err.txt"; rc=$?
check "bad scenario exits 2" "[ $rc -eq 2 ]"
check "bad scenario: one line naming the key" "[ \$(wc -l < $work/err.txt) -eq 1 ] && grep -q 'mpc.horizon' $work/err.txt"
check "bad scenario writes nothing" "[ ! -e $work/bad ]"
"$bin" run "$work/missing.yaml" -o "$work/x" 2> /dev/null; rc=$?
check "missing file exits non-zero" "[ $rc -ne 0 ]"
"$bin" --bogus > /dev/null 2>&1; rc=$?
check "unknown option exits non-zero" "[ $rc -ne 0 ]"

"$bin" walk-qps -o "$work/walk" --horizon 20 --delta 0.05 > /dev/null; rc=$?
check "walk-qps exits 0 and writes the walk's QPs" "[ $rc -eq 0 ] && [ -s $work/walk/qp_0.json ] && [ -s $work/walk/walk.csv ]"
"$bin" qp-solve "$work/walk/qp_100.json" --solver exact > "$work/walk_exact.txt"
check "an IS-MPC QP re-solves exactly" "grep -q 'status: OPTIMAL' $work/walk_exact.txt"
"$bin" walk-qps -o "$work/walk2" --delta -1 > /dev/null 2>&1; rc=$?
check "walk-qps rejects a negative delta" "[ $rc -ne 0 ] && [ ! -e $work/walk2 ]"

"$bin" reproduce -o "$work/paper" > /dev/null; rc=$?
check "reproduce exits 0" "[ $rc -eq 0 ]"
for f in report.md fig1_nominal.svg fig1_nominal.pdf fig2_restricted.svg fig3_restricted_output_bounds.pdf fig3_restricted_output_bounds.csv; do
  check "reproduce writes $f" "[ -s $work/paper/$f ]"
done
check "no temporary files left" "[ -z \"\$(ls -A $work/paper | grep '^\.')\" ]"
[ $fail -eq 0 ] && echo "cli: all checks passed"
exit $fail
