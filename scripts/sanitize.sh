#!/usr/bin/env bash
# The test suite under the sanitizers, in two build folders of their own (slow: two more builds, and
# the sanitized runs take 2 to 20 times longer; not part of ./test.sh or CI).
#  - build-asan: AddressSanitizer + UndefinedBehaviorSanitizer (DEM_SANITIZE=address,undefined),
#    every test but the `validation` label. Any UBSan report stops its test (halt_on_error).
#  - build-tsan: ThreadSanitizer (DEM_SANITIZE=thread), the tests that run two OpenMP threads (the
#    list TSAN_TESTS below: thread-count and restart regressions on 2 threads, the bed, the neighbour
#    list, the affine queue, the round flags and the allocation count).
# libgomp is not built with TSan, so TSan cannot see the synchronisation of OpenMP's barriers and
# reports every hand-over between two parallel regions as a race, in our code's frames (suppressing
# those would hide real races too). So the TSan build links LLVM's OpenMP runtime (libomp, which
# implements the GOMP interface g++ compiles to) and loads its Archer tool (libarcher), which tells
# TSan about every barrier, task and lock: a race it reports is one in our code. Both come with
# clang's OpenMP package (Debian: libomp-dev); LIBOMP_DIR names their folder if it is not found.
# Usage: scripts/sanitize.sh [asan|tsan]... (default: both). JOBS sets the build's parallelism (2).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${JOBS:-2}
what=("$@")
[ ${#what[@]} -gt 0 ] || what=(asan tsan)

launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

# -O2 with debug information (RelWithDebInfo's level): readable stacks at a bearable speed. Not -O1:
# g++ contracts a * b + c into one FMA only from -O2 (-fexpensive-optimizations), and the per-ball
# loops' plain tails must round as their explicit-FMA vector parts do (physics_ball_lanes checks it
# to the bit). PRESSDEM_ARCH=native gives the SIMD kernels this machine's vector width, as
# scripts/setup.sh does for the Release build.
configure() {  # folder sanitizers [more cmake arguments]
  local folder=$1 sanitizers=$2
  shift 2
  cmake -S . -B "$folder" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g -fno-math-errno -fno-trapping-math" -DPRESSDEM_ARCH=native \
    "-DCMAKE_C_FLAGS_RELWITHDEBINFO=-O2 -g" \
    -DDEM_SANITIZE="$sanitizers" -DDEM_ENABLE_BENCH=OFF "${launcher[@]}" "$@" > /dev/null
}

# The folder holding libomp.so and libarcher.so.
find_libomp() {
  local d
  for d in ${LIBOMP_DIR:-} /usr/lib/llvm-*/lib /usr/local/lib /usr/lib/x86_64-linux-gnu; do
    if [ -e "$d/libomp.so" ] && [ -e "$d/libarcher.so" ]; then
      echo "$d"
      return
    fi
  done
  echo "sanitize.sh: the TSan build needs LLVM's libomp.so and libarcher.so (Debian: apt-get install" \
       "libomp-dev); set LIBOMP_DIR to their folder" >&2
  exit 2
}

# Tests on two OpenMP threads (the others set OMP_NUM_THREADS=1 or use one thread), and what they run.
TSAN_TESTS='^(regression_thread_count|regression_restart_tiny_(press|box)_2threads|physics_bed|unit_neighbour_list|unit_affine_queue|unit_round_flags|physics_step_allocation)$'
TSAN_TARGETS=(pressdem checkpoint_spy physics_bed unit_neighbour_list unit_affine_queue unit_round_flags
              physics_step_allocation)

# The TSan build's OpenMP runtime is a Debian package like the others (scripts/setup.sh installs the
# rest): installed here when it is missing.
if [[ " ${what[*]} " == *" tsan "* ]] && [ -z "${LIBOMP_DIR:-}" ] &&
   ! dpkg-query -W -f='${Status}' libomp-dev 2>/dev/null | grep -q "install ok installed"; then
  echo "sanitize.sh: installing libomp-dev"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -q --no-install-recommends libomp-dev
fi

status=0
for w in "${what[@]}"; do
  case "$w" in
    asan)
      configure build-asan address,undefined
      cmake --build build-asan -j "$jobs"
      # regression_bench_alternate times bench/bed_throughput, which DEM_ENABLE_BENCH=OFF leaves out.
      (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
         OMP_WAIT_POLICY=passive ctest -j "$jobs" -LE validation -E '^regression_bench_alternate$' \
         --output-on-failure) || status=1
      ;;
    tsan)
      libomp=$(find_libomp)
      configure build-tsan thread -DOpenMP_CXX_FLAGS=-fopenmp -DOpenMP_CXX_LIB_NAMES=omp \
        "-DOpenMP_omp_LIBRARY=$libomp/libomp.so" "-DCMAKE_BUILD_RPATH=$libomp"
      cmake --build build-tsan -j "$jobs" --target "${TSAN_TARGETS[@]}"
      # ignore_noninstrumented_modules: libomp's own accesses (not instrumented) are not checked.
      (cd build-tsan && OMP_TOOL_LIBRARIES="$libomp/libarcher.so" \
         TSAN_OPTIONS="ignore_noninstrumented_modules=1 halt_on_error=1 second_deadlock_stack=1" \
         OMP_WAIT_POLICY=passive ctest -R "$TSAN_TESTS" --output-on-failure) || status=1
      ;;
    *)
      echo "sanitize.sh: unknown build '$w' (expected asan or tsan)" >&2
      exit 2
      ;;
  esac
done
exit $status
