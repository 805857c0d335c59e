pressdem_add_test(unit_neighbour_list
  SOURCES test_neighbour_list.cpp
  LABELS unit
  LIBS pressdem_core OpenMP::OpenMP_CXX)

pressdem_add_test(unit_contact_law
  SOURCES test_contact_law.cpp
  LABELS unit
  LIBS pressdem_physics)

pressdem_add_test(unit_scene_errors
  SOURCES test_scene_errors.cpp
  LABELS unit
  LIBS pressdem_io)
## The CLI half of the test runs the real pressdem binary.
add_dependencies(unit_scene_errors pressdem)
target_compile_definitions(unit_scene_errors PRIVATE PRESSDEM_BINARY="$<TARGET_FILE:pressdem>")
## Two OpenMP threads on a shared machine: let idle threads sleep instead of spinning.
set_tests_properties(unit_neighbour_list PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

pressdem_add_test(unit_pair_batch
  SOURCES test_pair_batch.cpp
  LABELS unit
  LIBS pressdem_physics)

pressdem_add_test(unit_wall_batch
  SOURCES test_wall_batch.cpp
  LABELS unit
  LIBS pressdem_physics)

## The AVX2 four-lane helpers exist only where the target has AVX2 but not AVX-512.
include(CheckCXXSourceCompiles)
string(TOUPPER "${CMAKE_BUILD_TYPE}" pressdem_build_type)
set(CMAKE_REQUIRED_FLAGS "${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${pressdem_build_type}}")
check_cxx_source_compiles("
#if !defined(__AVX2__) || defined(__AVX512F__)
#error not an AVX2-only target
#endif
int main() { return 0; }" PRESSDEM_AVX2_ONLY)
unset(CMAKE_REQUIRED_FLAGS)
if(PRESSDEM_AVX2_ONLY)
  pressdem_add_test(unit_four_lanes
    SOURCES test_four_lanes.cpp
    LABELS unit
    LIBS pressdem_physics)
endif()

## The instruction-set paths that -march=native leaves out on this machine: the units with SIMD
## kernels (the pair and wall loops, instantiated in contact_model_registry.cpp, with the pair batch,
## the wall batch, flat_components.hpp and four_lanes.hpp) checked by
## the compiler, syntax and templates only, for an AVX-512 target and for an AVX2-only one, so that an
## edit made on one machine kind cannot break the other's build unseen.
get_target_property(pressdem_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(TRANSFORM pressdem_eigen_dirs PREPEND "-I")
set(pressdem_simd_sources
  ${CMAKE_SOURCE_DIR}/physics/contact_model_registry.cpp
  ${CMAKE_SOURCE_DIR}/physics/integrator_drift.cpp
  ${CMAKE_SOURCE_DIR}/physics/integrator_finish.cpp)
foreach(isa icelake-server haswell)
  add_test(NAME unit_compiles_for_${isa}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++${CMAKE_CXX_STANDARD} -fsyntax-only -fopenmp -march=${isa} -I${CMAKE_SOURCE_DIR}
            ${pressdem_eigen_dirs} ${pressdem_simd_sources})
  set_tests_properties(unit_compiles_for_${isa} PROPERTIES LABELS unit)
endforeach()

## The facade's header keeps the engine's state, SIMD kernels and per-thread scratch private to
## physics/: physics/simulation.hpp compiles on its own and includes none of their headers (-H lists
## every header it includes).
add_test(NAME unit_simulation_header_private
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++${CMAKE_CXX_STANDARD} -fsyntax-only -H -fopenmp -march=native -I${CMAKE_SOURCE_DIR}
          ${pressdem_eigen_dirs} -x c++ ${CMAKE_SOURCE_DIR}/physics/simulation.hpp)
set_tests_properties(unit_simulation_header_private PROPERTIES LABELS unit
  FAIL_REGULAR_EXPRESSION "physics/(engine_state|pair_batch|wall_batch|four_lanes|flat_components|step_schedule)\\.hpp")

pressdem_add_test(unit_affine_queue
  SOURCES test_affine_queue.cpp
  LABELS unit
  LIBS pressdem_core OpenMP::OpenMP_CXX)
set_tests_properties(unit_affine_queue PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

pressdem_add_test(unit_balanced_split
  SOURCES test_balanced_split.cpp
  LABELS unit
  LIBS pressdem_core)

pressdem_add_test(unit_round_flags
  SOURCES test_round_flags.cpp
  LABELS unit
  LIBS pressdem_core OpenMP::OpenMP_CXX)

pressdem_add_test(unit_large_page_allocator
  SOURCES test_large_page_allocator.cpp
  LABELS unit
  LIBS pressdem_core)

pressdem_add_test(unit_text_escape
  SOURCES test_text_escape.cpp
  LABELS unit
  LIBS pressdem_io)

pressdem_add_test(unit_folder_lock
  SOURCES test_folder_lock.cpp
  LABELS unit
  LIBS pressdem_io)

pressdem_add_test(unit_scene_limits
  SOURCES test_scene_limits.cpp
  LABELS unit
  LIBS pressdem_io)

pressdem_add_test(unit_particle_fields
  SOURCES test_particle_fields.cpp
  LABELS unit
  LIBS pressdem_core)
