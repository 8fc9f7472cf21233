#!/usr/bin/env bash
# The benchmark suite in one command: every Google Benchmark program with JSON output into
# reports/bench/, and the machine described (lscpu, compiler, git commit) beside it.
#   usage: reports/bench/run.sh [BUILD_DIR]       (default build/release; build it first)
set -euo pipefail
build=${1:-build/release}
out=$(dirname "$0")
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git rev-parse HEAD 2>/dev/null || echo unknown)"
  echo "compiler: $(c++ --version | head -1)"
  echo "cores: $(nproc)"
  lscpu | grep -E '^(Model name|CPU\(s\)|Thread|Core|Socket|L1d|L2|L3|CPU max MHz)' || true
} > "$out/machine.txt"
for b in bench_qp bench_sets bench_margins bench_fit; do
  echo "== $b"
  "$build/benchmarks/$b" --benchmark_out="$out/$b.json" --benchmark_out_format=json --benchmark_counters_tabular=true
done
echo "wrote $out/machine.txt and $out/bench_*.json"
