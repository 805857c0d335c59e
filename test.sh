#!/usr/bin/env bash
# Installs what is missing, builds, then runs the whole test suite (validation runs included).
# Pass ctest options through, e.g. ./test.sh -LE validation to skip the long runs.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/setup.sh
cd build
OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}" ctest --output-on-failure -j "$(nproc)" "$@"
