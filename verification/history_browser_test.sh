#!/usr/bin/env bash
# The history page in a real browser (issue 36): records made with `tubempc history-record` from
# fixture runs (three nights, the middle one failing a property with seed 20261102; three bench
# runs, the third 30 % slower with 10 repetitions a side, p about 2e-4 < 0.01; two reproduce runs
# with one changed number), the page made with `tubempc history`, then opened by headless
# Chromium inside a harness page (this test's own file) whose script reads the page's rendered
# DOM: the failed cell's computed colour and seed, the flagged regression and its figure (the
# SVG loaded, its flagged point drawn red), the replay command. A screenshot of the page is kept
# in WORK/history_page.png. Exit 77 (skipped) when Chromium is missing.
#   usage: history_browser_test.sh TUBEMPC SOURCE_DIR WORK
set -u
bin=$(realpath "$1"); work=$3
chromium=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chromium" ]; then
  echo "SKIPPED: no chromium on this machine (.ci/setup installs Debian's chromium)"
  exit 77
fi
rm -rf "$work"; mkdir -p "$work/in"
fail=0
check() { if ! eval "$2"; then echo "FAILED: $1"; fail=1; else echo "ok: $1"; fi; }

printf 'compiler: c++ 12\nModel name: test CPU\ncores: 2\n' > "$work/in/machine.txt"
night() {  # night SEED STATUS
  cat <<VERDICT
{"seed": $1, "samples_per_property": 1500, "passed": true, "failed": 0, "tests": [
 {"kind": "program", "suite": "junit", "name": "test_sets.nightly", "status": "$2", "seconds": 3.5},
 {"kind": "case", "suite": "test_sets", "name": "Sets.ReachableSetsAreNested", "status": "$2", "seconds": 1.0},
 {"kind": "case", "suite": "test_sets", "name": "Sets.PontryaginDifferenceIsExact", "status": "passed", "seconds": 0.5}]}
VERDICT
}
bench() {  # bench BASE_NS: BM_Solve at BASE (1 + 0.001 i), BM_Sets at 500 ns, 10 repetitions
  printf '{"context": {"host_name": "vm"}, "benchmarks": ['
  local first=1
  for name in BM_Solve BM_Sets; do
    for i in 0 1 2 3 4 5 6 7 8 9; do
      local base=$1; [ "$name" = BM_Sets ] && base=500
      local t; t=$(awk -v b="$base" -v i="$i" 'BEGIN { printf "%.6f", b * (1 + 0.001 * i) }')
      [ $first = 1 ] || printf ','
      first=0
      printf '{"name": "%s", "run_name": "%s", "run_type": "iteration", "real_time": %s, "cpu_time": %s, "time_unit": "ns"}' "$name" "$name" "$t" "$t"
    done
  done
  printf ']}\n'
}
numbers() {  # numbers MARGIN
  printf '{"format": "tubempc-paper-numbers", "version": 1, "numbers": {"section3.margin.tube_balance_limit": %s, "section4.hold_h_at_1s.y": 30}}\n' "$1"
}
record() { "$bin" history-record "$@" --machine "$work/in/machine.txt" -d "$work/history" > /dev/null || { echo "FAILED: history-record $*"; fail=1; }; }
day=1
for spec in "20261101 passed 1000 0.32" "20261102 failed 1010 0.32" "20261103 passed 1313 0.33"; do
  set -- $spec
  commit=$(printf '%s' "$day$day$day$day$day$day$day" abcde)
  night "$1" "$2" > "$work/in/verdict_$day.json"
  mkdir -p "$work/in/b$day"; bench "$3" > "$work/in/b$day/bench_qp.json"
  numbers "$4" > "$work/in/numbers_$day.json"
  record --kind verify --input "$work/in/verdict_$day.json" --commit "$commit" --date "2026-11-0${day}T03:00:00Z"
  record --kind bench --input "$work/in/b$day/bench_qp.json" --commit "$commit" --date "2026-11-0${day}T04:00:00Z"
  record --kind reproduce --input "$work/in/numbers_$day.json" --commit "$commit" --date "2026-11-0${day}T05:00:00Z"
  day=$((day + 1))
done
"$bin" history "$work/history" -o "$work/page" > "$work/summary.txt"
check "the page is written" "[ -f $work/page/index.html ]"
check "the summary names the failing test, its seed and replay" \
  "grep -qF 'test_sets/Sets.ReachableSetsAreNested failed on 2026-11-02' $work/summary.txt && grep -qF \"TUBEMPC_NIGHTLY_SEED=20261102 ctest --preset nightly -R '^test_sets\\.nightly\$'\" $work/summary.txt"
check "the summary flags the slowdown" "grep -q 'SLOWER bench_qp/BM_Solve: +30.0 %' $work/summary.txt"

# The harness: the page in an iframe; once it and the flagged figure have loaded, the script
# writes what the browser rendered into <pre id="result">, one "key=value" per line.
cat > "$work/page/harness.html" <<'HARNESS'
<!DOCTYPE html>
<html><body>
<iframe id="page" src="index.html" width="1400" height="900"></iframe>
<pre id="result">pending</pre>
<script>
const lines = [];
function done() { document.getElementById('result').textContent = lines.join('\n'); }
document.getElementById('page').addEventListener('load', () => {
  const d = document.getElementById('page').contentDocument;
  if (!d) { lines.push('error=no access to the page'); done(); return; }
  for (const td of d.querySelectorAll('td.failed'))
    lines.push('failed_cell=' + td.textContent + '|' + td.dataset.seed + '|' + getComputedStyle(td).backgroundColor);
  for (const li of d.querySelectorAll('li.flag.regression')) lines.push('regression=' + li.dataset.benchmark + '|' + li.textContent);
  for (const li of d.querySelectorAll('li.flag.failure')) lines.push('failure=' + li.dataset.test + '|' + li.dataset.seed + '|' + li.querySelector('code.replay').textContent);
  for (const li of d.querySelectorAll('li.flag.paper-change')) lines.push('paper_change=' + li.dataset.key);
  for (const tr of d.querySelectorAll('table.bench-table tr.regression')) lines.push('bench_row=' + tr.cells[0].textContent + '|' + getComputedStyle(tr.cells[0]).backgroundColor);
  const figs = d.querySelectorAll('figure.bench.regression img');
  lines.push('flagged_figures=' + figs.length);
  if (!figs.length) { done(); return; }
  // The flagged figure's SVG, loaded as a document of its own, its flagged point's colour.
  const svg = document.createElement('iframe');
  svg.src = figs[0].getAttribute('src');
  svg.addEventListener('load', () => {
    const s = svg.contentDocument;
    const bad = s.querySelector('parsererror');
    lines.push('svg_parse=' + (bad ? 'error ' + bad.textContent : 'ok'));
    const c = s.querySelector('circle.flag.regression');
    lines.push('svg_flag=' + (c ? c.getAttribute('fill') + '|' + c.querySelector('title').textContent : 'none'));
    lines.push('svg_title=' + s.querySelector('text').textContent);
    done();
  });
  document.body.appendChild(svg);
});
</script>
</body></html>
HARNESS
# No shell between us and the browser: the arguments are passed as they are.
flags=(--headless --no-sandbox --disable-gpu --disable-dev-shm-usage --no-first-run --allow-file-access-from-files)
timeout 120 "$chromium" "${flags[@]}" --virtual-time-budget=15000 --dump-dom "file://$work/page/harness.html" \
  > "$work/dom.html" 2> "$work/chromium_dom.log"
# The result block alone (the harness's own script text is in the DOM too).
sed -n '/<pre id="result">/,/<\/pre>/p' "$work/dom.html" | sed -e 's|<pre id="result">||' -e 's|</pre>.*||' > "$work/result.txt"
check "chromium rendered the harness" "grep -q '^failed_cell=' $work/result.txt"
echo "--- what the browser saw:"; cat "$work/result.txt"; echo "---"
check "the failing night's cell is red with its seed" "grep -qF 'failed_cell=failedseed 20261102|20261102|rgb(214, 39, 40)' $work/result.txt"
check "only the failing night is red" "[ \$(grep -c '^failed_cell=' $work/result.txt) -eq 2 ]"
check "the failure names its test, seed and replay command" \
  "grep -qF \"failure=test_sets/Sets.ReachableSetsAreNested|20261102|TUBEMPC_NIGHTLY_SEED=20261102 ctest --preset nightly -R '^test_sets\\.nightly\$'\" $work/result.txt"
check "the planted slowdown is flagged" "grep -qF 'regression=bench_qp/BM_Solve|bench_qp/BM_Solve slower +30.0 %' $work/result.txt"
check "only the planted slowdown is flagged" "[ \$(grep -c '^regression=' $work/result.txt) -eq 1 ]"
check "its table row is red" "grep -qF 'bench_row=bench_qp/BM_Solve|rgb(248, 208, 208)' $work/result.txt"
check "the changed paper number is flagged" "grep -qF 'paper_change=section3.margin.tube_balance_limit' $work/result.txt && [ \$(grep -c '^paper_change=' $work/result.txt) -eq 1 ]"
check "the flagged figure's SVG parses, its point red" "grep -qF 'svg_parse=ok' $work/result.txt && grep -qF 'svg_flag=#d62728|' $work/result.txt"
timeout 120 "$chromium" "${flags[@]}" --hide-scrollbars --window-size=1400,2400 --screenshot="$work/history_page.png" \
  "file://$work/page/index.html" > /dev/null 2> "$work/chromium_shot.log"
check "a screenshot is kept ($work/history_page.png)" "[ -s $work/history_page.png ]"
exit $fail
