#!/usr/bin/env bash
# Installs the Debian packages pressdem needs (only the missing ones), then configures and builds
# a Release build into build/. Idempotent: when everything is present it only runs the build.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(g++ cmake make git pkg-config libeigen3-dev libgomp1 libhdf5-dev libyaml-cpp-dev catch2
          libbenchmark-dev libpugixml-dev libhwy-dev python3 python3-matplotlib python3-h5py hdf5-tools openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc)
if [ ! -f build/CMakeCache.txt ]; then
  # native: the widest vectors this machine has (the SIMD kernels follow them; the portable default
  # of CMakeLists.txt, x86-64-v2, is for packages).
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPRESSDEM_ARCH=native ${PRESSDEM_CMAKE_ARGS:-} > build-configure.log 2>&1 \
    || { cat build-configure.log; exit 1; }
fi
cmake --build build -j "$jobs"
