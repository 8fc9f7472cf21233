#!/usr/bin/env bash
# Runs a property-test program with the nightly sample count and a seed that changes every night
# (the UTC date, YYYYMMDD), printed first so that a failure can be replayed:
#   TUBEMPC_NIGHTLY_SEED=<seed> ctest --preset nightly
# usage: nightly.sh PROGRAM [ARGS...]
set -euo pipefail
seed=${TUBEMPC_NIGHTLY_SEED:-$(date -u +%Y%m%d)}
echo "nightly rapidcheck seed: $seed (replay: TUBEMPC_NIGHTLY_SEED=$seed ctest --preset nightly)"
export RC_PARAMS="seed=$seed max_success=${TUBEMPC_NIGHTLY_SAMPLES:-1500} verbose_progress=0"
# The seeded loops outside rapidcheck (the induction property, the fit's coverage) read it too.
export TUBEMPC_NIGHTLY_SEED=$seed
# Under verify.sh: the program's GoogleTest XML (one case per property) for the verdict.
if [ -n "${TUBEMPC_VERIFY_GTEST_DIR:-}" ]; then
  exec "$@" "--gtest_output=xml:$TUBEMPC_VERIFY_GTEST_DIR/$(basename "$1").xml"
fi
exec "$@"
