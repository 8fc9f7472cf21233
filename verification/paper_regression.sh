#!/usr/bin/env bash
# The committed reports/paper/ is regenerated and its numbers compared (a drift check of the
# published report, not a correctness test: those are the independent checks of the other
# tests). Every CSV is compared field by field: a field that is a finite decimal number on both
# sides to a relative 1e-9, every other field (nan, inf, text) as a string, the field count
# exactly; the columns of solve times (solve_*: solve_us_x, solve_time, solve_median_us, by header name) vary from run to
# run and are skipped. report.md is compared line by line: its text exactly and every number in
# it to a relative 1e-9 (Markdown table columns whose header names a solve time are skipped).
# usage: paper_regression.sh TUBEMPC_BINARY SOURCE_DIR [paper | robot | robot_open_loop | robot_g1 | robot_section4 | compare_NAME]
#   paper (default): reports/paper from `tubempc reproduce`;
#   robot: reports/robot from `tubempc robot-report datasets/scenarios/jvrc1_stabilised.yaml` (the
#     default robot loop);
#   robot_open_loop: reports/robot_open_loop from the same on datasets/scenarios/jvrc1_open_loop.yaml
#     (the loop before issue 32);
#   robot_section4: reports/robot_section4 from the same on datasets/scenarios/jvrc1_section4.yaml;
#   robot_g1: reports/robot_g1 from the same on datasets/scenarios/g1_stabilised.yaml with the G1's
#     plans (--plans-dir datasets/plans/g1 --push-plans side_step_8
#     --held-out-plans turning_12,stop_and_go_10);
#   compare_NAME: reports/compare/NAME (compare.md and its CSV files) from the command that wrote
#     it (reports/README.md): standard_plans, hrp4_plans, section4_eq18 (the LIP, seconds),
#     jvrc1_hrp4_plans (JVRC-1, 4 min), robots (both robots stabilised, 11 min) and robots_section4
#     (the same loops with the paper's Section 4.2 tube, 6 min).
set -uo pipefail
bin=$1 src=$2 report=${3:-paper}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
dir=$report md=report.md
case "$report" in
  paper) "$bin" reproduce --no-figures -o "$work/paper" > /dev/null || { echo "FAIL: reproduce"; exit 1; }
         min_csv=10 ;;
  compare_*)
         # A committed compare report, by its folder's name, with the command that wrote it, run
         # from the source folder (compare.md names the files as given).
         name=${report#compare_} dir=compare/${report#compare_} md=compare.md
         case "$name" in
           standard_plans) args=(datasets/scenarios/section3_lqr_tube.yaml --plans datasets/plans --bench reports/bench/bench_qp.json) ;;
           hrp4_plans) args=(datasets/scenarios/section3_lqr_tube.yaml --plans datasets/plans/lwc-hrp4) ;;
           section4_eq18) args=(datasets/scenarios/section4_is_mpc.yaml --margins) ;;
           jvrc1_hrp4_plans) args=(datasets/scenarios/jvrc1_stabilised.yaml --plans datasets/plans/lwc-hrp4) ;;
           robots) args=(datasets/scenarios/jvrc1_stabilised.yaml datasets/scenarios/jvrc1_stabilised.yaml
                         datasets/scenarios/g1_stabilised.yaml datasets/scenarios/g1_stabilised.yaml --plans datasets/plans
                         --plans datasets/plans/lwc-hrp4 --plans datasets/plans/g1 --plans datasets/plans/lwc-hrp4) ;;
           robots_section4) args=(datasets/scenarios/jvrc1_section4.yaml --plans datasets/plans/lwc-hrp4
                                  datasets/scenarios/g1_section4.yaml --plans datasets/plans/g1) ;;
           *) echo "paper_regression.sh: no committed compare report reports/compare/$name"; exit 2 ;;
         esac
         mkdir -p "$work/compare"
         (cd "$src" && "$bin" compare "${args[@]}" --no-figures -o "$work/$dir" > /dev/null) || { echo "FAIL: compare"; exit 1; }
         min_csv=2 ;;
  robot | robot_open_loop | robot_g1 | robot_section4)
         scenario=jvrc1_stabilised.yaml plans=()
         [ "$report" = robot_open_loop ] && scenario=jvrc1_open_loop.yaml
         [ "$report" = robot_section4 ] && scenario=jvrc1_section4.yaml
         [ "$report" = robot_g1 ] && scenario=g1_stabilised.yaml &&
           plans=(--plans-dir "$src/datasets/plans/g1" --push-plans side_step_8 --held-out-plans turning_12,stop_and_go_10)
         "$bin" robot-report "$src/datasets/scenarios/$scenario" "${plans[@]}" --no-figures -o "$work/$report" > /dev/null ||
           { echo "FAIL: robot-report"; exit 1; }
         min_csv=2 ;;
  *) echo "usage: paper_regression.sh BINARY SOURCE_DIR [paper | robot | robot_open_loop | robot_g1 | robot_section4 | compare_NAME]"; exit 2 ;;
esac
status=0 count=0
for ref in "$src"/reports/$dir/*.csv; do
  name=$(basename "$ref")
  new="$work/$dir/$name"
  if [ ! -f "$new" ]; then echo "FAIL: $name is no longer written"; status=1; continue; fi
  if ! awk -F, -v name="$name" '
    NR == FNR { a[FNR] = $0; n = FNR; next }
    FNR == 1 { if ($0 != a[1]) { print "FAIL: " name ": header changed"; bad = 1; exit }
               for (i = 1; i <= NF; ++i) skip[i] = ($i ~ /^solve_/); next }
    { nr = split(a[FNR], r, ",")
      if (nr != NF) { print "FAIL: " name " line " FNR ": " nr " fields, now " NF; bad = 1; exit }
      for (i = 1; i <= NF; ++i) {
        if (skip[i] || $i == r[i]) continue
        num = "^[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?$"
        if ($i !~ num || r[i] !~ num) { print "FAIL: " name " line " FNR " column " i ": " r[i] " -> " $i; bad = 1; exit }
        x = $i + 0; y = r[i] + 0; d = x - y; if (d < 0) d = -d
        s = (y < 0 ? -y : y); if (s < 1) s = 1
        if (d > 1e-9 * s) { print "FAIL: " name " line " FNR " column " i ": " r[i] " -> " $i; bad = 1; exit }
      } }
    END { if (!bad && FNR != n) { print "FAIL: " name ": " n " lines, now " FNR; bad = 1 } exit bad }' "$ref" "$new"; then
    status=1
  fi
  count=$((count + 1))
done
[ "$count" -gt "$min_csv" ] || { echo "FAIL: only $count CSV files in reports/$dir"; status=1; }
# report.md (compare.md): the text exactly, the numbers to a relative 1e-9; in a Markdown table the cells of
# a column whose header names a time ([us], [ms], solve) are skipped, by name.
if ! awk -v md="$md" '
  function same(ca, cb,    ra, rb, sa, sb, i, x, y, d, s) {
    sa = skeleton(ca, ra); sb = skeleton(cb, rb)
    if (sa != sb || ra[0] != rb[0]) return 0
    for (i = 1; i <= ra[0]; ++i) {
      if (ra[i] == rb[i]) continue
      x = rb[i] + 0; y = ra[i] + 0; d = x - y; if (d < 0) d = -d; s = (y < 0 ? -y : y); if (s < 1) s = 1
      if (d > 1e-9 * s) return 0
    }
    return 1
  }
  function skeleton(line, nums,    n, out) {
    n = 0; out = ""
    while (match(line, /[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?/)) {
      out = out substr(line, 1, RSTART - 1) "#"; nums[++n] = substr(line, RSTART, RLENGTH); line = substr(line, RSTART + RLENGTH)
    }
    nums[0] = n
    return out line
  }
  NR == FNR { a[FNR] = $0; n = FNR; next }
  {
    ref = a[FNR]
    if ($0 !~ /^[|]/) { inside = 0; if (!same(ref, $0)) { print "FAIL: " md " line " FNR ": \"" ref "\" -> \"" $0 "\""; bad = 1; exit } ; next }
    nb = split($0, cb, "|"); na = split(ref, ca, "|")
    if (na != nb) { print "FAIL: " md " line " FNR ": " na " cells, now " nb; bad = 1; exit }
    if (!inside) { inside = 1; for (j = 1; j <= nb; ++j) timed[j] = (cb[j] ~ /\[us\]|\[ms\]|solve|µs/) }
    for (j = 1; j <= nb; ++j) {
      if (timed[j] && ca[j] != cb[j] && cb[j] !~ /[a-zA-Z]/) continue
      if (!same(ca[j], cb[j])) { print "FAIL: " md " line " FNR " cell " j ": \"" ca[j] "\" -> \"" cb[j] "\""; bad = 1; exit }
    }
  }
  END { if (!bad && FNR != n) { print "FAIL: " md ": " n " lines, now " FNR; bad = 1 } exit bad }' "$src/reports/$dir/$md" "$work/$dir/$md"; then
  status=1
fi
[ $status -eq 0 ] && echo "reports/$dir: $count CSV files and $md regenerate with the same numbers"
exit $status
