cmake_minimum_required(VERSION 3.25)
project(pressdem VERSION 0.1.0 LANGUAGES C CXX)

option(DEM_ENABLE_TESTS "Build the Catch2 test suite" ON)
option(DEM_ENABLE_BENCH "Build the benchmarks" ON)
set(DEM_SANITIZE "" CACHE STRING "Sanitizer: address, undefined or thread (empty: none)")
# The instruction set, the one place it is chosen: passed as -march=PRESSDEM_ARCH to every target.
# The SIMD kernels (Highway, static dispatch) take the widest vectors it allows: x86-64-v2 (the
# portable default, for packages) two lanes of doubles, x86-64-v3 (AVX2, FMA) four, an AVX-512
# machine's `native` eight. scripts/setup.sh (./run.sh, ./test.sh) builds with `native`.
set(PRESSDEM_ARCH "x86-64-v2" CACHE STRING "Instruction set, passed as -march= (x86-64-v2, x86-64-v3, native, ...)")

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# -fno-trapping-math: no code here reads floating-point exception flags or enables traps. Without it
# g++ will not execute a select's division or square root on both sides, so on targets without
# AVX-512's masked arithmetic (AVX2) the contact law's batch loop stays scalar; with it, it
# vectorises. Each operation still rounds as before, so results do not change.
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -fno-math-errno -fno-trapping-math -DNDEBUG")
add_compile_options(-march=${PRESSDEM_ARCH})

if(DEM_SANITIZE)
  add_compile_options(-fsanitize=${DEM_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${DEM_SANITIZE})
endif()
add_compile_options(-Wall -Wextra -Wpedantic)
# g++ 12 at -O3 reports overlapping copies inside std::string's operator+ ("'" + text) that cannot
# happen (GCC bug 105651); the warning is off for g++ 12 only, whose builds would print it for io/.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# Google Highway (Debian: libhwy-dev), header-only as used here (static dispatch).
find_path(HWY_INCLUDE_DIR hwy/highway.h REQUIRED)

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE PRESSDEM_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT PRESSDEM_GIT_COMMIT)
  set(PRESSDEM_GIT_COMMIT "unknown")
endif()

add_subdirectory(core)
add_subdirectory(geometry)
add_subdirectory(physics)
add_subdirectory(io)
add_subdirectory(apps)
if(DEM_ENABLE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEM_ENABLE_BENCH)
  add_subdirectory(bench)
endif()
