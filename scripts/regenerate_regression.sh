#!/usr/bin/env bash
# Regenerates tests/validation/okb1_main_regression.json, the stored figures of the okb1_main
# regression test (tests/validation/okb1_main_regression.cpp), from a Release build.
#
# Usage: scripts/regenerate_regression.sh [BUILD_DIR]   (default: build)
# Builds the test target in BUILD_DIR (configuring it first when it has no cache), runs it on one
# thread with PRESSDEM_REGENERATE_REGRESSION pointing at the stored file, then shows the diff.
# Review the diff like code: a physics change moves the figures by more than the test's tolerance, a
# harmless rounding change by less (see the test's comment).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DDEM_ENABLE_BENCH=OFF
fi
jobs="${JOBS:-2}"
cmake --build "$build" -j"$jobs" --target validation_okb1_regression
stored="tests/validation/okb1_main_regression.json"
OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive PRESSDEM_REGENERATE_REGRESSION="$PWD/$stored" \
  "$build/tests/validation/validation_okb1_regression"
echo "wrote $stored"
git --no-pager diff --stat -- "$stored" || true
git --no-pager diff -- "$stored" || true
