#!/usr/bin/env bash
# A benchmark program's JSON states the build it measured (context "tubempc_build"), and it is the
# build's own: "-march=native" exactly when the tree was configured with TUBEMPC_NATIVE=ON.
#   build_context_test.sh BENCH_QP CMAKE_CACHE WORK_DIR
set -euo pipefail
bench=$1 cache=$2 work=$3
mkdir -p "$work"
list=$("$bench" --benchmark_list_tests)  # whole (a pipe into head would SIGPIPE it under pipefail)
first=${list%%$'\n'*}
"$bench" --benchmark_filter="^${first}$" --benchmark_min_time=0.01 --benchmark_out="$work/context.json" \
  --benchmark_out_format=json > /dev/null
native=$(grep -E '^TUBEMPC_NATIVE:BOOL=' "$cache" | cut -d= -f2)
context=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["context"]["tubempc_build"])' "$work/context.json")
echo "TUBEMPC_NATIVE=$native, tubempc_build: $context"
if [ "$native" = ON ]; then [[ "$context" == *"-march=native"* ]]; else [[ "$context" == *"portable"* && "$context" != *"native"* ]]; fi
echo "1 passed, 0 failed"
