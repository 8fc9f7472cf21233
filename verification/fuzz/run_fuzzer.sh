#!/usr/bin/env bash
# Runs a prebuilt libFuzzer target (built by the main build) for a bounded time on a corpus
# seeded from the given files.
# usage: run_fuzzer.sh FUZZER WORK_DIR SECONDS SEED_FILE...
set -euo pipefail
fuzzer=$1; work=$2; seconds=$3; shift 3
mkdir -p "$work/corpus"
for f in "$@"; do cp -- "$f" "$work/corpus/"; done
cd "$work"
"$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 corpus 2>&1 | tail -5
exit "${PIPESTATUS[0]}"
