#!/usr/bin/env bash
# Usage: ./run.sh [SCENE.yaml] [extra pressdem run options]
# Installs what is missing, builds, then runs the scene (default: the main press simulation).
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/setup.sh
scene="${1:-configs/okb1_main.yaml}"
shift || true
exec ./build/apps/pressdem run "$scene" "$@"
