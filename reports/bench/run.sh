#!/usr/bin/env bash
# The benchmark suite in one command: every Google Benchmark program with JSON output into
# reports/bench/, and the machine described (lscpu, compiler, git commit, the build) beside it.
#   usage: reports/bench/run.sh [BUILD_DIR]
# The default BUILD_DIR, build/native, is configured and built here with -DTUBEMPC_NATIVE=ON
# (-march=native, as the peers' benchmarks are built); a BUILD_DIR you give is used as it is.
# Each program's JSON states the build it measured (context "tubempc_build").
set -euo pipefail
cd "$(dirname "$0")/../.."
out=reports/bench
build=${1:-}
if [ -z "$build" ]; then
  build=build/native
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DTUBEMPC_NATIVE=ON -DTUBEMPC_BUILD_TESTS=OFF \
    -DTUBEMPC_BUILD_PYTHON=OFF > /dev/null
  cmake --build "$build" --parallel 2 --target bench_qp bench_sets bench_margins bench_fit > /dev/null
fi
native=$(grep -E '^TUBEMPC_NATIVE:BOOL=' "$build/CMakeCache.txt" | cut -d= -f2 || echo unknown)
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit: $(git rev-parse HEAD 2>/dev/null || echo unknown)"
  echo "compiler: $(c++ --version | head -1)"
  echo "build: $build, TUBEMPC_NATIVE=$native ($([ "$native" = ON ] && echo '-march=native' || echo 'portable, no -march'))"
  echo "cores: $(nproc)"
  lscpu | grep -E '^(Model name|CPU\(s\)|Thread|Core|Socket|L1d|L2|L3|CPU max MHz)' || true
} > "$out/machine.txt"
for b in bench_qp bench_sets bench_margins bench_fit; do
  echo "== $b"
  "$build/benchmarks/$b" --benchmark_out="$out/$b.json" --benchmark_out_format=json --benchmark_counters_tabular=true
done
echo "wrote $out/machine.txt and $out/bench_*.json"
