#!/usr/bin/env bash
# The benchmark suite in one command: every Google Benchmark program with JSON output into
# reports/bench/ (each benchmark repeated, 5 times by default, so that two runs can be compared
# by the U test), the machine described beside it (machine.sh: compiler, build, CPU, caches,
# commit), and one record of the run appended to the history folder (tubempc history-record;
# reports/history/ by default, never rewriting a record).
#   usage: reports/bench/run.sh [-o DIR] [--history DIR | --no-history] [--repetitions N] [--filter REGEX] [BUILD_DIR]
# (-o: where the JSON and machine.txt go, default reports/bench)
# The default BUILD_DIR, build/native, is configured and built here with -DTUBEMPC_NATIVE=ON
# (-march=native, as the peers' benchmarks are built); a BUILD_DIR you give is used as it is.
# Each program's JSON states the build it measured (context "tubempc_build"). --filter passes a
# --benchmark_filter to every program (a program it leaves empty is skipped).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=reports/bench history=reports/history repetitions=5 filter= build=
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out=$2; shift 2 ;;
    --history) history=$2; shift 2 ;;
    --no-history) history=; shift ;;
    --repetitions) repetitions=$2; shift 2 ;;
    --filter) filter=$2; shift 2 ;;
    -*) echo "run.sh: unknown option $1" >&2; exit 2 ;;
    *) build=$1; shift ;;
  esac
done
case "$repetitions" in ''|*[!0-9]*) echo "run.sh: --repetitions '$repetitions' is not a whole number" >&2; exit 2 ;; esac
if [ "$repetitions" -lt 5 ]; then echo "run.sh: --repetitions $repetitions: the U test needs >= 5" >&2; exit 2; fi
mkdir -p "$out"
if [ -z "$build" ]; then
  build=build/native
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTUBEMPC_NATIVE=ON -DTUBEMPC_BUILD_TESTS=OFF \
    -DTUBEMPC_BUILD_PYTHON=OFF > /dev/null
  cmake --build "$build" --parallel 2 --target tubempc bench_qp bench_sets bench_margins bench_fit > /dev/null
fi
reports/bench/machine.sh "$build" > "$out/machine.txt.tmp"
mv "$out/machine.txt.tmp" "$out/machine.txt"
written=()
for b in bench_qp bench_sets bench_margins bench_fit; do
  echo "== $b"
  args=(--benchmark_out="$out/$b.json.tmp" --benchmark_out_format=json --benchmark_counters_tabular=true
        --benchmark_repetitions="$repetitions")
  [ -n "$filter" ] && args+=(--benchmark_filter="$filter")
  "$build/benchmarks/$b" "${args[@]}"
  if grep -q '"run_type": "iteration"' "$out/$b.json.tmp"; then
    mv "$out/$b.json.tmp" "$out/$b.json"
    written+=("$out/$b.json")
  else
    rm -f "$out/$b.json.tmp"
    echo "   (no benchmark of $b matched the filter)"
  fi
done
echo "wrote $out/machine.txt and ${written[*]}"
if [ -n "$history" ] && [ "${#written[@]}" -gt 0 ]; then
  inputs=()
  for f in "${written[@]}"; do inputs+=(--input "$f"); done
  "$build/tubempc" history-record --kind bench "${inputs[@]}" --machine "$out/machine.txt" \
    --commit "$(git rev-parse HEAD)" -d "$history"
fi
