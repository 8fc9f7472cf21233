#!/usr/bin/env bash
# The tubempc program: exit codes, one-line errors, the documented outputs.
set -u
bin=$(realpath "$1"); src=$(realpath "$2"); work=$3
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
dense_obj=$(sed -n 's/^objective: //p' "$work/dense.txt"); exact_obj=$(sed -n 's/^objective: //p' "$work/exact.txt")
check "qp-solve: the dense objective equals the exact one to 1e-9 ($dense_obj vs $exact_obj)" \
  "awk -v a=$dense_obj -v b=$exact_obj 'BEGIN { d = a - b; if (d < 0) d = -d; s = (b < 0 ? -b : b); exit !(d <= 1e-9 * (s > 1 ? s : 1)) }'"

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
for f in report.md fig1_nominal.svg fig1_nominal.pdf fig2_restricted.svg fig3_restricted_output_bounds.pdf fig3_restricted_output_bounds.csv \
         fig4_horizon_bounds.pdf fig5_gait_disturbance.svg fig5_plane.pdf fig5_tube.csv fig6_minus.pdf fig6_plus_tube.csv; do
  check "reproduce writes $f" "[ -s $work/paper/$f ]"
done
check "no temporary files left" "[ -z \"\$(ls -A $work/paper | grep '^\.')\" ]"
# --- Security: output paths are never handed to a shell.
for name in "q'x;touch owned;'" "with space" $'new\nline' "-dash" "ünï-çødé"; do
  ( cd "$work" && "$bin" reproduce --no-figures --section section2 -o "./$name" > /dev/null 2>&1 ); rc=$?
  ok=false; [ $rc -eq 0 ] && [ -s "$work/$name/report.md" ] && ok=true
  check "reproduce into a folder named [${name//$'\n'/\\n}] exits 0 and writes report.md" $ok
done
( cd "$work" && "$bin" reproduce --section section2 -o "./q'y;touch owned2;'" > /dev/null 2>&1 ); rc=$?
ok=false; [ $rc -eq 0 ] && [ -s "$work/q'y;touch owned2;'/fig1_nominal.pdf" ] && ok=true
check "reproduce with figures into a quoted path runs gnuplot without a shell" $ok
check "no command was injected" "[ ! -e $work/owned ] && [ ! -e $work/owned2 ] && [ ! -e owned ] && [ ! -e owned2 ]"

# --- Bad arguments: one line with the prefix, exit 2, nothing written.
one_line_error() {  # args: description, expected key, command...
  local what=$1 key=$2; shift 2
  "$@" > "$work/out.txt" 2> "$work/err.txt"; local rc=$?
  check "$what: exit 2" "[ $rc -eq 2 ]"
  check "$what: one line 'tubempc: error:' naming $key" "[ \$(wc -l < $work/err.txt) -eq 1 ] && grep -q '^tubempc: error: ' $work/err.txt && grep -qF -- '$key' $work/err.txt"
}
sc="$src/datasets/scenarios/section2_3.yaml"
# --- Sweeps: sharded + merged equals unsharded byte for byte; a lost cell is redone on resume.
grid="$src/reports/sweep/example_grid.yaml"
"$bin" sweep "$grid" -o "$work/sw_all" --threads 2 > /dev/null; rc=$?
check "sweep exits 0" "[ $rc -eq 0 ] && [ -s $work/sw_all/sweep.csv ]"
# run --nominal: every formulation's registry counterpart, the same trajectory as running it by name,
# and not the restricted run (Section 4's constant push binds the restriction of each).
for pair in lqr-tube:nominal-mpc restricted-is-mpc:nominal-is-mpc shrinking-box-is-mpc:nominal-is-mpc restricted-tracking-is-mpc:tracking-is-mpc; do
  f=${pair%%:*}; n=${pair##*:}
  "$bin" run "$src/datasets/scenarios/section4_is_mpc.yaml" --formulation "$f" --nominal -o "$work/nom_$f" > /dev/null 2>&1
  "$bin" run "$src/datasets/scenarios/section4_is_mpc.yaml" --formulation "$n" -o "$work/nom_by_name_$f" > /dev/null 2>&1
  # Every column but the last two (the solve times).
  check "run --formulation $f --nominal runs $n" "[ -s $work/nom_$f/trajectory.csv ] && cmp -s <(cut -d, -f1-26 $work/nom_$f/trajectory.csv) <(cut -d, -f1-26 $work/nom_by_name_$f/trajectory.csv)"
done
"$bin" run "$src/datasets/scenarios/section4_is_mpc.yaml" --formulation restricted-tracking-is-mpc -o "$work/nom_restricted" > /dev/null 2>&1
check "run --nominal differs from the restricted run it strips" "! cmp -s <(cut -d, -f1-26 $work/nom_restricted/trajectory.csv) <(cut -d, -f1-26 $work/nom_restricted-tracking-is-mpc/trajectory.csv)"
# A robot scenario (JVRC-1 in MuJoCo): the LIP outputs plus the robot's, when MuJoCo is built in.
if "$bin" run "$src/datasets/scenarios/jvrc1_stabilised.yaml" -o "$work/robot" > "$work/robot.txt" 2>&1; then
  check "run on the robot writes the trajectory, the LIP residuals, the landings and the filmstrip" \
    "[ -s $work/robot/trajectory.csv ] && [ -s $work/robot/lip_residuals.json ] && [ \$(grep -c . $work/robot/landings.csv) -eq 11 ] && [ -s $work/robot/filmstrip_side.svg ] && [ -s $work/robot/filmstrip_top.pdf ]"
  check "the robot walks straight_10 from its 2.5 s start (plant.start_stand) to its end and stands 2 s after it under the LQR tube (1101 + 200 samples), balanced" "grep -q '^wrote .*: 1301 samples.*, balanced$' $work/robot.txt && ! grep -q 'fell at' $work/robot.txt"
  check "run on the robot writes the joints (34 x q, qdot, tau) and the contact forces of every sample" \
    "[ \$(head -1 $work/robot/joints.csv | tr ',' '\\n' | grep -c '^tau_') -eq 34 ] && [ \$(grep -c . $work/robot/joints.csv) -eq 1302 ] && head -1 $work/robot/contact_forces.csv | grep -q '^t,left_fx,left_fy,left_fz,right_fx,right_fy,right_fz$' && [ \$(grep -c . $work/robot/contact_forces.csv) -eq 1302 ] && grep -q single_support $work/robot/lip_residuals_by_phase.json && [ -s $work/robot/filmstrip_plan.csv ] && [ -s $work/robot/filmstrip_support.csv ]"
  # robot_log.csv is in simulate-log's log format (docs/ROBOT.md "Outputs"), which fit reads: its
  # header is simulate-log's, and fit on it gives the committed reports/robot/fit.md's omega.
  "$bin" simulate-log "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/robot_sl.csv" > /dev/null 2>&1
  check "robot_log.csv has simulate-log's columns, one row per sample" \
    "[ \"\$(grep -v '^#' $work/robot/robot_log.csv | head -1)\" = \"\$(grep -v '^#' $work/robot_sl.csv | head -1)\" ] && [ \$(grep -vc '^#' $work/robot/robot_log.csv) -eq 1302 ]"
  "$bin" fit "$work/robot/robot_log.csv" -o "$work/robot_fit.yaml" > /dev/null 2>&1
  check "fit reads the robot's log and gives reports/robot/fit.md's omega" \
    "grep -q '^# omega = 3.00437' $work/robot_fit.yaml && grep -q '| omega \[1/s\] | 3.0044 ' $src/reports/robot/fit.md"
else
  check "without MuJoCo the robot scenario is refused naming plant.kind" "grep -q 'plant.kind: mujoco' $work/robot.txt"
fi
# One sweep cell equals a direct `run` of the same scenario written out by hand (issue 18 item 3):
# turning_12, nominal MPC, eq. 19, constant upper vertex, wbar 0.3 (a run that falls).
sed -e 's/formulation: lqr-tube/formulation: nominal-mpc/' -e 's/standard: straight_10/standard: turning_12/' \
  -e 's/-0.12, upper: 0.12/-0.3, upper: 0.3/g' -e '/^restriction:/d' "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/cell_direct.yaml"
printf 'kind: sweep\nscenario: %s\ngrid:\n  plan: [turning_12]\n  formulation: [nominal-mpc]\n  direction: [eq19]\n  generator: [constant+]\n  wbar: [0.3]\n  omega_error: [0.0]\n' \
  "$src/datasets/scenarios/section3_lqr_tube.yaml" > "$work/cell_grid.yaml"
"$bin" sweep "$work/cell_grid.yaml" -o "$work/cell_sw" > /dev/null && "$bin" run "$work/cell_direct.yaml" -o "$work/cell_run" > /dev/null
cat > "$work/cell_compare.py" <<'PY'
import csv, json, sys
row = next(csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith('#')))
m = json.load(open(sys.argv[2]))
pairs = [('balanced', int(m['balanced'])), ('polygon_violations', m['polygon_violations']),
         ('min_polygon_margin', m['min_polygon_margin']), ('max_dcm_error', m['max_dcm_error']),
         ('infeasible_qps', sum(m['infeasible_steps'])), ('samples', m['steps']), ('fallen_at', m['fallen_at'])]
bad = [(k, row[k], v) for k, v in pairs if float(row[k]) != float(v)]
if bad or (len(sys.argv) < 4 and m['fallen_at'] <= 0):
    print('differ:', bad, 'fallen_at', m['fallen_at'])
    sys.exit(1)
PY
check "one sweep cell equals a direct run (every summary field)" "python3 $work/cell_compare.py $work/cell_sw/sweep.csv $work/cell_run/summary.json"
# The omega_error axis with its documented sign: a cell with omega_error e is the run with the
# plant's omega* = omega (1 + e) (plant.omega_scale), for e = -0.1 and +0.1, which differ.
for e in -0.1 0.1; do
  sed -e "s/omega_error: \[0.0\]/omega_error: [$e]/" -e 's/wbar: \[0.3\]/wbar: [0.1]/' "$work/cell_grid.yaml" > "$work/cell_grid_$e.yaml"
  sed -e 's/-0.3, upper: 0.3/-0.1, upper: 0.1/g' "$work/cell_direct.yaml" > "$work/cell_direct_$e.yaml"
  echo "plant: {omega_scale: $(python3 -c "print(1 + $e)")}" >> "$work/cell_direct_$e.yaml"
  "$bin" sweep "$work/cell_grid_$e.yaml" -o "$work/cell_sw_$e" > /dev/null && "$bin" run "$work/cell_direct_$e.yaml" -o "$work/cell_run_$e" > /dev/null
  check "a sweep cell with omega_error $e equals the run with plant.omega_scale 1 + ($e)" "python3 $work/cell_compare.py $work/cell_sw_$e/sweep.csv $work/cell_run_$e/summary.json any"
done
check "omega_error -0.1 and +0.1 give different runs" "! cmp -s $work/cell_run_-0.1/trajectory.csv $work/cell_run_0.1/trajectory.csv"
"$bin" sweep "$grid" -o "$work/sw_0" --shard 0/3 > /dev/null && "$bin" sweep "$grid" -o "$work/sw_1" --shard 1/3 > /dev/null &&
  "$bin" sweep "$grid" -o "$work/sw_2" --shard 2/3 > /dev/null && "$bin" merge "$work/sw_0" "$work/sw_1" "$work/sw_2" -o "$work/sw_m" > /dev/null
check "three shards merged equal the unsharded table" "cmp -s $work/sw_all/sweep.csv $work/sw_m/sweep.csv"
rm "$work/sw_1/cells/cell_4.csv"
"$bin" sweep "$grid" -o "$work/sw_1" --shard 1/3 > "$work/resume.txt"
check "a resumed shard runs only the missing cell" "grep -q '1 run, 7 already done' $work/resume.txt"
"$bin" merge "$work/sw_0" "$work/sw_1" "$work/sw_2" -o "$work/sw_m2" > /dev/null
check "the resumed table is identical" "cmp -s $work/sw_all/sweep.csv $work/sw_m2/sweep.csv"
one_line_error "merge with a shard missing" "cells missing" "$bin" merge "$work/sw_0" "$work/sw_1" -o "$work/sw_m3"
one_line_error "a bad --shard" "--shard" "$bin" sweep "$grid" -o "$work/sw_bad" --shard 3/3
one_line_error "compare with a missing --bench file" "--bench" "$bin" compare "$src/datasets/scenarios/section3_lqr_tube.yaml" -o "$work/cmp_bad" --bench "$work/none.json"
check "nothing written for the refused compare" "[ ! -e $work/cmp_bad ]"
# --- compare on several scenarios (issue 32: both robots in one report): the one report's rows are
# the separate reports' rows, in the scenarios' order, each run named scenario/plan.
s3="$src/datasets/scenarios/section3_lqr_tube.yaml" s4="$src/datasets/scenarios/section4_is_mpc.yaml"
"$bin" compare "$s3" "$s4" --plans "$src/datasets/plans" --plans "$src/datasets/plans/g1" -o "$work/cmp_both" --no-figures > /dev/null; rc=$?
check "compare on two scenarios exits 0" "[ $rc -eq 0 ]"
"$bin" compare "$s3" --plans "$src/datasets/plans" -o "$work/cmp_s3" --no-figures > /dev/null
check "compare's note on a plan's own CoM height prints the heights as the shortest text that reads back (0.78, not 0.78000000000000003)" \
  "grep -qF -- '- straight_10.yaml: the plan states com_height 0.78 m; the scenario'\''s model.com_height 0.8 m is used' $work/cmp_s3/compare.md"
"$bin" compare "$s4" --plans "$src/datasets/plans/g1" -o "$work/cmp_s4" --no-figures > /dev/null
cat > "$work/cmp_join.py" <<'PY'
import csv, sys
def table(d):
    rows = list(csv.DictReader(open(d + "/compare.csv")))
    names = {r["index"]: r["plan"] for r in csv.DictReader(open(d + "/compare_margin.csv"))}
    return rows, names
both, both_names = table(sys.argv[1])
parts = [table(d) for d in sys.argv[2:4]]
prefixes = [sys.argv[4] + "/", sys.argv[5] + "/"]
expected, offset = [], 0
for (rows, names), prefix in zip(parts, prefixes):
    for r in rows:
        expected.append((str(int(float(r["plan_index"])) + offset), prefix + names[str(int(float(r["plan_index"])))], r))
    offset += len(names)
assert len(expected) == len(both), (len(expected), len(both))
for (index, name, r), b in zip(expected, both):
    assert str(int(float(b["plan_index"]))) == index, (index, b["plan_index"])
    assert both_names[index] == name, (both_names[index], name)
    for k in r:
        if k.startswith("solve_") or k == "plan_index": continue
        assert r[k] == b[k], (name, k, r[k], b[k])
print(len(both), "rows")
PY
check "the two-scenario report's rows are each scenario's own report's rows, named scenario/plan" "python3 $work/cmp_join.py $work/cmp_both $work/cmp_s3 $work/cmp_s4 paper-section-3.2 paper-section-4.2"
# The command a compare report prints on its first line runs as printed (one --plans after each
# scenario) and gives the same report: run without a shell, the rows compared but the solve times.
cat > "$work/cmp_rerun.py" <<'PY'
import csv, shlex, subprocess, sys
binary, report, out = sys.argv[1:4]
line = open(report + "/compare.md").readline()
assert line.startswith("# tubempc compare "), line
args = shlex.split(line[len("# tubempc "):]) + ["-o", out, "--no-figures"]
subprocess.run([binary] + args, check=True, stdout=subprocess.DEVNULL)
def rows(d):
    return [{k: v for k, v in r.items() if not k.startswith("solve_")} for r in csv.DictReader(open(d + "/compare.csv"))]
assert rows(report) == rows(out), "the re-run report differs"
print(len(rows(out)), "rows")
PY
check "the two-scenario report's printed command re-runs to the same rows" "python3 $work/cmp_rerun.py $bin $work/cmp_both $work/cmp_rerun"
# A report says when its IS-MPCs ran the nearest bounded plan on infeasible QPs (is_mpc.on_infeasible).
{ grep -v '^is_mpc:' "$s4"; echo "is_mpc: {input_weight: 10, zmp_tracking_weight: 0, tail: anticipative, on_infeasible: nearest-bounded}"; } \
  > "$work/section4_nearest.yaml"
"$bin" compare "$work/section4_nearest.yaml" -o "$work/cmp_nearest" --no-figures > /dev/null; rc=$?
check "compare with is_mpc.on_infeasible: nearest-bounded exits 0" "[ $rc -eq 0 ]"
check "its report names the rule" "grep -q 'applies the nearest bounded plan (is_mpc.on_infeasible: nearest-bounded' $work/cmp_nearest/compare.md"
check "the default report does not" "! grep -q 'nearest bounded' $work/cmp_s4/compare.md"
cat > "$work/cmp_outcome.py" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/compare.csv")))
cells = list(csv.DictReader(open(sys.argv[1] + "/compare_outcome.csv")))
plans = len({r["plan_index"] for r in rows})
assert len(cells) == len(rows), (len(cells), len(rows))
for r, c in zip(rows, cells):
    # the same run: formulation, and the plan counted from the top
    assert int(c["formulation_index"]) == int(float(r["formulation"])), (c, r["formulation"])
    assert int(c["plan_row"]) == plans - 1 - int(float(r["plan_index"])), (c, r["plan_index"])
    built, balanced = float(r["built"]) == 1, float(r["balanced"]) == 1
    expected = 4 if not built else 0 if balanced else None
    if expected is not None:
        assert int(c["outcome"]) == expected, (c, r)
    else:
        assert int(c["outcome"]) in (1, 2, 3), (c, r)
gp = open(sys.argv[1] + "/compare_outcome.gp").read()
n = sum(float(r["balanced"]) == 1 for r in rows)
assert ("Outcome of each run: %d of %d balanced" % (n, len(rows))) in gp, gp[:400]
print(n, "of", len(rows), "balanced")
PY
check "the outcome figure's cells and title agree with compare.csv" "python3 $work/cmp_outcome.py $work/cmp_both"
# Past eight plans the margin and width figures are grids of one cell per run (a value each, NaN
# where not built, the colour scale over the values), up to eight clustered bars.
"$bin" compare "$s3" --plans "$src/datasets/plans/lwc-hrp4" -o "$work/cmp_h4" --no-figures > /dev/null
cat > "$work/cmp_grid.py" <<'PY'
import csv, math, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/compare.csv")))
plans = len({r["plan_index"] for r in rows})
for name, column, diverging in (("compare_margin", "min_polygon_margin", True), ("compare_width", "mean_width_y", False)):
    cells = list(csv.DictReader(open("%s/%s_cells.csv" % (sys.argv[1], name))))
    assert len(cells) == len(rows), (name, len(cells), len(rows))
    values = []
    for r, c in zip(rows, cells):
        assert int(c["formulation_index"]) == int(float(r["formulation"])), (c, r["formulation"])
        assert int(c["plan_row"]) == plans - 1 - int(float(r["plan_index"])), (c, r["plan_index"])
        if float(r["built"]) != 1:
            assert c["value"] == "NaN", (name, c)
            continue
        v = float(c["value"])
        assert math.isclose(v, float(r[column]), rel_tol=1e-3, abs_tol=1e-12), (name, c, r[column])
        values.append(v)
    lo, hi = min(values), max(values)
    if diverging:  # symmetric about 0
        hi = max(abs(lo), abs(hi))
        lo = -hi
    gp = open("%s/%s.gp" % (sys.argv[1], name)).read()
    assert "with boxxyerror" in gp and "histogram" not in gp, name
    assert "using 1:(column(3) == column(3) ? column(2) : NaN)" in gp, name  # not-built cells stay grey
    line = [l for l in gp.splitlines() if l.startswith("set cbrange [")][0]
    a, b = (float(x) for x in line[len("set cbrange ["):-1].split(":"))
    assert math.isclose(a, lo, rel_tol=1e-6, abs_tol=1e-12) and math.isclose(b, hi, rel_tol=1e-6, abs_tol=1e-12), (name, line, lo, hi)
    if diverging:
        assert "0 '#f7f7f7'" in gp, gp  # white at zero
print(plans, "plans as grids")
PY
check "past eight plans the margin and width figures are grids that agree with compare.csv" "python3 $work/cmp_grid.py $work/cmp_h4"
check "up to eight plans they are bars" "grep -q 'set style data histograms' $work/cmp_both/compare_margin.gp && [ ! -e $work/cmp_both/compare_margin_cells.csv ]"
check "the two-scenario report lists both scenarios" "grep -q '^- .paper-section-3.2/.: ' $work/cmp_both/compare.md && grep -q '^- .paper-section-4.2/.: .*plans/g1: 4 runs' $work/cmp_both/compare.md"
# --- Gait scenarios: run and sets on a real HRP-4 plan; errors name the key.
gs="$src/datasets/scenarios/hrp4_forward_30cm.yaml"
"$bin" run "$gs" -o "$work/gait" --dump-qp "$work/gait_qps" > "$work/gait.txt"; rc=$?
check "gait run exits 0" "[ $rc -eq 0 ]"
check "gait run writes trajectory.csv and summary.json" "[ -s $work/gait/trajectory.csv ] && grep -q '\"balanced\": true' $work/gait/summary.json"
check "gait run dumps both axes' QPs" "[ -s $work/gait_qps/qp_x_0.json ] && [ -s $work/gait_qps/qp_y_100.json ]"
"$bin" qp-solve "$work/gait_qps/qp_y_100.json" --solver exact > "$work/gait_exact.txt"
check "a gait QP re-solves exactly" "grep -q 'status: OPTIMAL' $work/gait_exact.txt"
"$bin" sets "$gs" --sample 200 > "$work/gait_sets.txt"; rc=$?
check "gait sets prints the horizon" "[ $rc -eq 0 ] && [ \$(grep -c '^[0-9]' $work/gait_sets.txt) -eq 100 ] && grep -q '^# x: W' $work/gait_sets.txt"
mkdir -p "$work/sc" && cp -r "$src/datasets/plans" "$work/plans"  # ../plans/... resolves from the scenario's folder
sed 's/horizon: 100/horizon: 0/' "$gs" > "$work/sc/bad_gait.yaml"
one_line_error "gait horizon 0" "sampling.horizon" "$bin" run "$work/sc/bad_gait.yaml" -o "$work/bg"
check "no output for a bad gait scenario" "[ ! -e $work/bg ]"
one_line_error "gait --sample beyond the plan" "--sample" "$bin" sets "$gs" --sample 99999
one_line_error "--steps -1" "--steps" "$bin" run "$sc" -o "$work/s1" --steps -1
one_line_error "--steps 0" "--steps" "$bin" run "$sc" -o "$work/s0" --steps 0
one_line_error "--steps abc" "--steps" "$bin" run "$sc" -o "$work/sabc" --steps abc
one_line_error "missing -o argument" "--output" "$bin" run "$sc" -o
one_line_error "--solver bogus" "--solver" "$bin" qp-solve "$work/qps/qp_0.json" --solver bogus
one_line_error "-o empty" "-o" "$bin" run "$sc" -o ""
touch "$work/a_file"
one_line_error "-o naming an existing file" "a_file" "$bin" run "$sc" -o "$work/a_file"
one_line_error "missing QP file" "nope.json" "$bin" qp-solve "$work/nope.json"
one_line_error "sets /dev/zero" "not a regular file" "$bin" sets /dev/zero
head -c 17000000 /dev/zero | tr '\0' ' ' > "$work/huge.yaml"
one_line_error "a 17 MB scenario is refused by the input limit" "above the input limit" "$bin" sets "$work/huge.yaml"
check "nothing written by bad arguments" "[ ! -e $work/s1 ] && [ ! -e $work/s0 ] && [ ! -e $work/sabc ] && [ ! -e \"\" ]"
printf '{"format": "tubempc-qp", "version": 99, "n": 1, "H": [[1]], "f": [0]}' > "$work/v99.json"
one_line_error "QP version 99" "qp.version" "$bin" qp-solve "$work/v99.json"
printf '{"format": "tubempc-qp", "version": 1, "n": 1, "H": [[1]], "f": [0], "f": [1]}' > "$work/dupf.json"
one_line_error "duplicate QP key" "qp.f" "$bin" qp-solve "$work/dupf.json"
printf '{"format": "tubempc-qp", "version": 1, "n": 1, "H": [[1]], "f": [0], "[1]": 2}' > "$work/key1.json"
one_line_error "QP key [1]" "qp.[1]" "$bin" qp-solve "$work/key1.json"
sed 's/horizon: 20/horizon: 10000/' "$sc" > "$work/h10000.yaml"
start=$(date +%s)
one_line_error "horizon 10000 refused by its memory estimate" "mpc.horizon" "$bin" run "$work/h10000.yaml" -o "$work/h"
check "horizon 10000 refused within 5 s" "[ \$(( \$(date +%s) - start )) -le 5 ]"
one_line_error "--steps 10000000 refused" "--max-steps" "$bin" run "$sc" -o "$work/big" --steps 10000000
printf 'system: {A: [[1]], B: [[1]], C: [[1]], time: continuous, sample_time: 1e10, disturbance_time: continuous}\nconstraints: {output: {lower: [-1], upper: [1]}}\ndisturbance: {lower: [0], upper: [0.1]}\nlqr: {}\n' > "$work/dt.yaml"
one_line_error "non-finite discretisation names sample_time" "system.sample_time" "$bin" sets "$work/dt.yaml"
sed 's/rinf_epsilon: 1.0e-6/rinf_epsilon: 1e300/' "$sc" > "$work/eps.yaml"
one_line_error "rinf_epsilon 1e300" "mpc.rinf_epsilon" "$bin" sets "$work/eps.yaml"
sed 's/restriction: true, /restriction: true, target_output: [1e10], /' "$sc" > "$work/target.yaml"
one_line_error "target_output 1e10" "mpc.target_output" "$bin" run "$work/target.yaml" -o "$work/t"

# --- Outputs all or nothing: a killed run and a failing write leave the old outputs intact.
"$bin" run "$sc" -o "$work/keep" > /dev/null
cp "$work/keep/summary.json" "$work/summary.before"
sed 's/horizon: 20/horizon: 120/' "$sc" > "$work/slow.yaml"
"$bin" run "$work/slow.yaml" -o "$work/keep" --steps 100000 > /dev/null 2>&1 &
pid=$!; sleep 1; kill -9 $pid; wait $pid 2> /dev/null
check "killed run: old outputs intact" "cmp -s $work/keep/summary.json $work/summary.before"
"$bin" run "$sc" -o "$work/keep" --steps 50 > /dev/null
check "the next run removes the killed run's staging folder" "[ -z \"\$(ls -A $work | grep '^\.keep\.staging')\" ]"
check "the next run replaced both files" "grep -q '\"steps\": 50' $work/keep/summary.json && [ \$(wc -l < $work/keep/trajectory.csv) -eq 51 ]"
cp "$work/keep/summary.json" "$work/summary.before"
( ulimit -f 4; "$bin" run "$sc" -o "$work/keep" --steps 2000 > /dev/null 2> "$work/err.txt" ); rc=$?
check "a failing write (file size limit) exits 1 with one line" "[ $rc -eq 1 ] && [ \$(wc -l < $work/err.txt) -eq 1 ] && grep -q 'write failed' $work/err.txt"
check "a failing write leaves the old outputs and no staging folder" "cmp -s $work/keep/summary.json $work/summary.before && [ -z \"\$(ls -A $work | grep '^\.keep\.staging')\" ]"
echo "mine" > "$work/keep/notes.txt"
"$bin" run "$sc" -o "$work/keep" --steps 20 > /dev/null
check "files of others in the output folder are kept" "grep -q mine $work/keep/notes.txt && grep -q '\"steps\": 20' $work/keep/summary.json"

[ $fail -eq 0 ] && echo "cli: all checks passed"
exit $fail
