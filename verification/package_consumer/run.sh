#!/usr/bin/env bash
# install the built tree into a scratch prefix, then configure, build and run the consumer.
set -euo pipefail
# A fourth argument: the parent build's CMAKE_CXX_FLAGS (a sanitizer build's static libraries
# need the same flags, hence the same runtime, in the consumer).
build_dir=$1; source_dir=$2; work=$3; flags=${4:-}
rm -rf "$work"; mkdir -p "$work"
cmake --install "$build_dir" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$source_dir" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$flags" > "$work/configure.log"
cmake --build "$work/build" > "$work/build.log"
"$work/build/consumer"
