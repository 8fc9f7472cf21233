#!/usr/bin/env bash
# Nightly verification in one command: the `nightly` label (property suites with 1500 samples
# and the night's seed, the fuzz targets for 10 minutes each) and, unless --no-asan, the
# sanitizer build's suite; writes DIR/junit.xml (CTest's JUnit) and DIR/verdict.json
# (pass/fail, time and, for the property programs, the seed, per test).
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
export TUBEMPC_NIGHTLY_SEED=$seed
mkdir -p "$out"
cmake --preset release > /dev/null && cmake --build --preset release > /dev/null
status=0
ctest --preset nightly --output-junit "$(realpath "$out")/junit.xml" || status=1
if [ "$asan" = 1 ]; then
  cmake --preset debug-asan > /dev/null && cmake --build --preset debug-asan > /dev/null
  ctest --preset debug-asan --output-junit "$(realpath "$out")/junit_asan.xml" || status=1
fi
# The verdict: one entry per <testcase> of the JUnit files.
{
  echo "{"
  echo "  \"seed\": $seed,"
  echo "  \"passed\": $([ $status = 0 ] && echo true || echo false),"
  echo "  \"tests\": ["
  first=1
  for f in "$out"/junit*.xml; do
    [ -f "$f" ] || continue
    grep -o '<testcase [^>]*>' "$f" | while read -r line; do
      name=$(sed -n 's/.*name="\([^"]*\)".*/\1/p' <<< "$line")
      time=$(sed -n 's/.*time="\([^"]*\)".*/\1/p' <<< "$line")
      st=$(sed -n 's/.*status="\([^"]*\)".*/\1/p' <<< "$line")
      printf '%s    {"suite": "%s", "name": "%s", "status": "%s", "seconds": %s}' \
        "$([ $first = 1 ] || echo ',')" "$(basename "$f" .xml)" "$name" "${st:-run}" "${time:-0}"
      echo
      first=0
    done
  done
  echo "  ]"
  echo "}"
} > "$out/verdict.json.tmp" && mv "$out/verdict.json.tmp" "$out/verdict.json"
echo "verify: $([ $status = 0 ] && echo PASSED || echo FAILED), seed $seed; wrote $out/junit.xml and $out/verdict.json"
exit $status
