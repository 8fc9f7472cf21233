#!/usr/bin/env bash
# The committed reports/paper/ is regenerated and its numbers compared (a drift check of the
# published report, not a correctness test: those are the independent checks of the other
# tests). Every CSV is compared field by field, numbers to a relative 1e-9; the columns of
# solve times (solve_us*, solve_time*) vary from run to run and are skipped.
# usage: paper_regression.sh TUBEMPC_BINARY SOURCE_DIR
set -uo pipefail
bin=$1 src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" reproduce --no-figures -o "$work/paper" > /dev/null || { echo "FAIL: reproduce"; exit 1; }
status=0 count=0
for ref in "$src"/reports/paper/*.csv; do
  name=$(basename "$ref")
  new="$work/paper/$name"
  if [ ! -f "$new" ]; then echo "FAIL: $name is no longer written"; status=1; continue; fi
  if ! awk -F, -v name="$name" '
    NR == FNR { a[FNR] = $0; n = FNR; next }
    FNR == 1 { if ($0 != a[1]) { print "FAIL: " name ": header changed"; bad = 1; exit }
               for (i = 1; i <= NF; ++i) skip[i] = ($i ~ /^solve_(us|time)/); next }
    { split(a[FNR], r, ",")
      for (i = 1; i <= NF; ++i) {
        if (skip[i] || $i == r[i]) continue
        x = $i + 0; y = r[i] + 0; d = x - y; if (d < 0) d = -d
        s = (y < 0 ? -y : y); if (s < 1) s = 1
        if (d > 1e-9 * s) { print "FAIL: " name " line " FNR " column " i ": " r[i] " -> " $i; bad = 1; exit }
      } }
    END { if (!bad && FNR != n) { print "FAIL: " name ": " n " lines, now " FNR; bad = 1 } exit bad }' "$ref" "$new"; then
    status=1
  fi
  count=$((count + 1))
done
[ "$count" -gt 10 ] || { echo "FAIL: only $count CSV files in reports/paper"; status=1; }
[ $status -eq 0 ] && echo "reports/paper: $count CSV files regenerate with the same numbers"
exit $status
