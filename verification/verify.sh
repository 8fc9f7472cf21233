#!/usr/bin/env bash
# Nightly verification in one command: the `nightly` label (property suites with 1500 samples
# and the night's seed, the fuzz targets for 10 minutes each) and, unless --no-asan, the
# sanitizer build's suite; writes DIR/junit.xml (CTest's JUnit) and DIR/verdict.json (the seed
# and samples, and pass/fail and time per CTest test and per property: verdict.sh).
#   usage: verification/verify.sh [-o DIR] [--no-asan]      (default DIR: reports/verify)
set -euo pipefail
out=reports/verify asan=1
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out=$2; shift 2 ;;
    --no-asan) asan=0; shift ;;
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
status=0
ctest --preset nightly --output-junit "$(realpath "$out")/junit.xml" || status=1
if [ "$asan" = 1 ]; then
  cmake --preset debug-asan > /dev/null && cmake --build --preset debug-asan > /dev/null
  ctest --preset debug-asan --output-junit "$(realpath "$out")/junit_asan.xml" || status=1
fi
# The verdict: one entry per CTest test and per GoogleTest case (verdict.sh); written to a
# temporary file and renamed into place.
"$(dirname "$0")/verdict.sh" "$out" "$TUBEMPC_VERIFY_GTEST_DIR" "$seed" "$samples" > "$out/verdict.json.tmp"
mv "$out/verdict.json.tmp" "$out/verdict.json"
grep -q '"passed": true' "$out/verdict.json" || status=1
echo "verify: $([ $status = 0 ] && echo PASSED || echo FAILED), seed $seed; wrote $out/junit.xml and $out/verdict.json"
exit $status
