#!/usr/bin/env bash
# The machine's facts, one "key: value" per line, on standard output: what a timing depends on
# (the compiler, the build, the CPU and its caches) and, for the record, the date and commit.
# reports/bench/run.sh writes them beside the benchmark JSON (machine.txt) and verify.sh beside
# its verdict; `tubempc history-record --machine` stores them in the run's record, and the
# history page compares timings only between records whose facts (date and commit aside) agree.
#   usage: reports/bench/machine.sh BUILD_DIR
set -euo pipefail
build=$1
native=$(grep -E '^TUBEMPC_NATIVE:BOOL=' "$build/CMakeCache.txt" 2>/dev/null | cut -d= -f2 || true)
type=$(grep -E '^CMAKE_BUILD_TYPE:STRING=' "$build/CMakeCache.txt" 2>/dev/null | cut -d= -f2 || true)
echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
echo "commit: $(git rev-parse HEAD 2>/dev/null || echo unknown)"
echo "compiler: $(c++ --version | head -1)"
echo "build: ${type:-unknown}, TUBEMPC_NATIVE=${native:-OFF} ($([ "${native:-OFF}" = ON ] && echo '-march=native' || echo 'portable, no -march'))"
echo "cores: $(nproc)"
lscpu | grep -E '^(Model name|CPU\(s\)|Thread|Core|Socket|L1d|L2|L3|CPU max MHz)' | sed -E 's/:[[:space:]]+/: /' || true
