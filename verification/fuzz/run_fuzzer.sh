#!/usr/bin/env bash
# Builds the scenario fuzzer with clang (libFuzzer + AddressSanitizer) from the library sources
# and runs it for a bounded time on a corpus seeded with datasets/scenarios.
# usage: run_fuzzer.sh SOURCE_DIR WORK_DIR SECONDS
set -euo pipefail
src=$1; work=$2; seconds=$3
mkdir -p "$work/corpus" "$work/obj"
cp "$src"/datasets/scenarios/*.yaml "$work/corpus/"
CXX="clang++"
command -v ccache > /dev/null && CXX="ccache clang++"
flags="-std=c++20 -O1 -fsanitize=fuzzer-no-link,address -I$src/lib/include -I/usr/include/eigen3 -DNDEBUG"
objs=()
for f in common/checks model/lti_system lqr/dare sets/linear_program sets/sets sets/reachable_sets qp/qp_problem \
         qp/dense_qp_solver mpc/restricted_mpc io/files io/scenario sim/closed_loop; do
  o="$work/obj/$(echo "$f" | tr / _).o"
  $CXX $flags -c "$src/lib/src/$f.cpp" -o "$o" &
  objs+=("$o")
  [ "$(jobs -r | wc -l)" -ge 2 ] && wait -n
done
wait
$CXX $flags -fsanitize=fuzzer "$src/verification/fuzz/scenario_fuzzer.cpp" "${objs[@]}" -lyaml-cpp -o "$work/scenario_fuzzer"
cd "$work"
./scenario_fuzzer -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=4096 corpus 2>&1 | tail -5
