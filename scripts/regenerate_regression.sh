#!/usr/bin/env bash
# Regenerates tests/validation/okb1_main_regression.json, the stored figures of the okb1_main
# regression test (tests/validation/okb1_main_regression.cpp), from a Release build.
#
# Usage: scripts/regenerate_regression.sh [--add-build] [BUILD_DIR]   (default: build)
# Builds the test target in BUILD_DIR (configuring it first when it has no cache) and runs it on one
# thread, then shows the diff.
#  - Without --add-build: new figures from this build, which becomes the only build listed with them
#    (after an intended change of the engine's round-off; the other builds must be added again).
#  - With --add-build: this build joins the builds whose runs the exact tier checks, if its run
#    reproduces the stored figures bit for bit; the test fails and the file is left as it was if not.
# Review the diff like code: a physics change moves the figures by more than the test's tolerance, a
# harmless rounding change by less (see the test's comment).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=PRESSDEM_REGENERATE_REGRESSION
if [[ "${1:-}" == "--add-build" ]]; then
  mode=PRESSDEM_REGRESSION_ADD_BUILD
  shift
fi
build="${1:-build}"
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DDEM_ENABLE_BENCH=OFF
fi
jobs="${JOBS:-2}"
cmake --build "$build" -j"$jobs" --target validation_okb1_regression
stored="tests/validation/okb1_main_regression.json"
scratch="$(mktemp)"
trap 'rm -f "$scratch"' EXIT
env OMP_NUM_THREADS=1 OMP_WAIT_POLICY=passive "$mode=$scratch" "$build/tests/validation/validation_okb1_regression"
cp "$scratch" "$stored"
echo "wrote $stored"
git --no-pager diff --stat -- "$stored" || true
git --no-pager diff -- "$stored" || true
