#!/usr/bin/env bash
# Nightly verification in one command: the `nightly` label (property suites with 1500 samples
# and the night's seed, the fuzz targets for 10 minutes each) and, unless --no-asan, the
# sanitizer build's suite; writes DIR/junit.xml (CTest's JUnit), DIR/verdict.json (the seed
# and samples, and pass/fail and time per CTest test and per property: verdict.sh) and
# DIR/machine.txt (reports/bench/machine.sh), runs `tubempc reproduce` into DIR/paper, and
# appends two records to the history folder (tubempc history-record: the verdict, and the
# paper's headline numbers; reports/history/ by default, never rewriting a record).
#   usage: verification/verify.sh [-o DIR] [--no-asan] [-R REGEX] [--history DIR | --no-history]
#   (default -o: reports/verify; -R: only the nightly tests matching REGEX, as ctest -R)
set -euo pipefail
out=reports/verify asan=1 history=reports/history only=
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out=$2; shift 2 ;;
    --no-asan) asan=0; shift ;;
    -R) only=$2; shift 2 ;;
    --history) history=$2; shift 2 ;;
    --no-history) history=; shift ;;
    *) echo "verify.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
seed=${TUBEMPC_NIGHTLY_SEED:-$(date -u +%Y%m%d)}
samples=${TUBEMPC_NIGHTLY_SAMPLES:-1500}
export TUBEMPC_NIGHTLY_SEED=$seed TUBEMPC_NIGHTLY_SAMPLES=$samples
mkdir -p "$out"
# nightly.sh writes each property program's GoogleTest XML here (one case per property).
export TUBEMPC_VERIFY_GTEST_DIR="$(realpath "$out")/gtest"
rm -rf "$TUBEMPC_VERIFY_GTEST_DIR" "$out"/junit*.xml
mkdir -p "$TUBEMPC_VERIFY_GTEST_DIR"
cmake --preset release > /dev/null && cmake --build --preset release > /dev/null
reports/bench/machine.sh build/release > "$out/machine.txt"
status=0
select=()
[ -n "$only" ] && select=(-R "$only")
ctest --preset nightly "${select[@]}" --output-junit "$(realpath "$out")/junit.xml" || status=1
if [ "$asan" = 1 ]; then
  cmake --preset debug-asan > /dev/null && cmake --build --preset debug-asan > /dev/null
  ctest --preset debug-asan "${select[@]}" --output-junit "$(realpath "$out")/junit_asan.xml" || status=1
fi
# The verdict: one entry per CTest test and per GoogleTest case (verdict.sh); written to a
# temporary file and renamed into place.
"$(dirname "$0")/verdict.sh" "$out" "$TUBEMPC_VERIFY_GTEST_DIR" "$seed" "$samples" > "$out/verdict.json.tmp"
mv "$out/verdict.json.tmp" "$out/verdict.json"
grep -q '"passed": true' "$out/verdict.json" || status=1
build/release/tubempc reproduce -o "$out/paper" > /dev/null || status=1
if [ -n "$history" ]; then
  commit=$(git rev-parse HEAD)
  build/release/tubempc history-record --kind verify --input "$out/verdict.json" --machine "$out/machine.txt" --commit "$commit" -d "$history" || status=1
  if [ -f "$out/paper/numbers.json" ]; then
    build/release/tubempc history-record --kind reproduce --input "$out/paper/numbers.json" --machine "$out/machine.txt" --commit "$commit" -d "$history" || status=1
  fi
fi
echo "verify: $([ $status = 0 ] && echo PASSED || echo FAILED), seed $seed; wrote $out/junit.xml, $out/verdict.json, $out/paper"
exit $status
