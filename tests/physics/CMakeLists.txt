pressdem_add_test(physics_impact
  SOURCES test_impact.cpp
  LABELS physics
  LIBS pressdem_physics)

## The Chung and Ooi (2011) particle-impact benchmarks, one file per contact law.
pressdem_add_test(physics_chung_ooi_hertz
  SOURCES test_chung_ooi_hertz.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_chung_ooi_linear
  SOURCES test_chung_ooi_linear.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_hysteretic_law
  SOURCES test_hysteretic_law.cpp
  LABELS physics
  LIBS pressdem_physics)
set_tests_properties(physics_hysteretic_law PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

pressdem_add_test(physics_epsd_rolling
  SOURCES test_epsd_rolling.cpp
  LABELS physics
  LIBS pressdem_physics)
set_tests_properties(physics_epsd_rolling PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

pressdem_add_test(physics_rolling
  SOURCES test_rolling.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_rolling_resistance
  SOURCES test_rolling_resistance.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_ball_lanes
  SOURCES test_ball_lanes.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_critical_step
  SOURCES test_critical_step.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_bed
  SOURCES test_bed.cpp
  LABELS physics
  LIBS pressdem_physics)
## Two OpenMP threads on a shared two-core machine: spinning waits cost 10x the work, so let idle
## threads sleep (the results do not depend on it).
set_tests_properties(physics_bed PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

## Measurement tests (press_measurements, servo, helicoid sectors; reference paper sections 2.6, 3.2).
pressdem_add_test(physics_measure_sectors
  SOURCES test_measure_sectors.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_measure_servo
  SOURCES test_measure_servo.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_measure_janssen
  SOURCES test_measure_janssen.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_measure_bookkeeping
  SOURCES test_measure_bookkeeping.cpp
  LABELS physics
  LIBS pressdem_io)
target_compile_definitions(physics_measure_bookkeeping PRIVATE PRESSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_tests_properties(physics_measure_bookkeeping PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

## Press-specific physics: single balls on the helicoid (restitution, normal, conveying, power-screw
## torque), fills, and the filled reference scene with the worm turning.
pressdem_add_test(physics_press_fill
  SOURCES test_press_fill.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_press_helicoid_impact
  SOURCES test_press_helicoid_impact.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_press_screw
  SOURCES test_press_screw.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_press_scene
  SOURCES test_press_scene.cpp
  LABELS physics
  LIBS pressdem_io)
## The same executable's hidden [.validation] case: one full worm revolution (2 s) of okb1_fill.
add_test(NAME physics_press_scene_revolution COMMAND physics_press_scene "[.validation]"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(physics_press_scene_revolution PROPERTIES LABELS validation)

pressdem_add_test(physics_step_allocation
  SOURCES test_step_allocation.cpp
  LABELS physics
  LIBS pressdem_physics)
set_tests_properties(physics_step_allocation PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

pressdem_add_test(physics_contact_model
  SOURCES test_contact_model.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_damping_model
  SOURCES test_damping_model.cpp
  LABELS physics
  LIBS pressdem_io)

## Balls inserted and removed between steps (physics/ball_changes.hpp).
pressdem_add_test(physics_ball_changes
  SOURCES test_ball_changes.cpp
  LABELS physics
  LIBS pressdem_physics)
set_tests_properties(physics_ball_changes PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

## Unit tests of physics/ pieces: contact laws, SIMD batches and headers (label unit).
pressdem_add_test(unit_contact_law
  SOURCES test_contact_law.cpp
  LABELS unit
  LIBS pressdem_physics)

pressdem_add_test(unit_pair_batch
  SOURCES test_pair_batch.cpp
  LABELS unit
  LIBS pressdem_physics)

pressdem_add_test(unit_wall_batch
  SOURCES test_wall_batch.cpp
  LABELS unit
  LIBS pressdem_physics)

pressdem_add_test(unit_simd_lanes
  SOURCES test_simd_lanes.cpp
  LABELS unit
  LIBS pressdem_physics)

## The instruction sets PRESSDEM_ARCH leaves out: the units with SIMD kernels (the pair and wall
## loops, instantiated in contact_model_registry.cpp, with the pair batch, the wall batch and the
## Highway lanes of flat_lanes.hpp and gather_lanes.hpp, and the integrator) checked by the compiler,
## syntax and templates only, for an AVX-512 target, an AVX2 one and a plain x86-64 one (Highway's
## two-lane fallback), so that an edit made on one machine kind cannot break another's build unseen.
get_target_property(pressdem_eigen_dirs Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
list(APPEND pressdem_eigen_dirs ${HWY_INCLUDE_DIR})
list(TRANSFORM pressdem_eigen_dirs PREPEND "-I")
set(pressdem_simd_sources
  ${CMAKE_SOURCE_DIR}/physics/contact_model_registry.cpp
  ${CMAKE_SOURCE_DIR}/physics/integrator_drift.cpp
  ${CMAKE_SOURCE_DIR}/physics/integrator_finish.cpp)
foreach(isa icelake-server haswell x86-64)
  add_test(NAME unit_compiles_for_${isa}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++${CMAKE_CXX_STANDARD} -fsyntax-only -fopenmp -march=${isa} -DHWY_COMPILE_ONLY_STATIC=1 -DHWY_DISABLE_PCLMUL_AES=1 -I${CMAKE_SOURCE_DIR}
            ${pressdem_eigen_dirs} ${pressdem_simd_sources})
  set_tests_properties(unit_compiles_for_${isa} PROPERTIES LABELS unit)
endforeach()

## The facade's header keeps the engine's state, SIMD kernels and per-thread scratch private to
## physics/: physics/simulation.hpp compiles on its own and includes none of their headers (-H lists
## every header it includes).
add_test(NAME unit_simulation_header_private
  COMMAND ${CMAKE_CXX_COMPILER} -std=c++${CMAKE_CXX_STANDARD} -fsyntax-only -H -fopenmp -march=${PRESSDEM_ARCH} -DHWY_COMPILE_ONLY_STATIC=1 -DHWY_DISABLE_PCLMUL_AES=1 -I${CMAKE_SOURCE_DIR}
          ${pressdem_eigen_dirs} -x c++ ${CMAKE_SOURCE_DIR}/physics/simulation.hpp)
set_tests_properties(unit_simulation_header_private PROPERTIES LABELS unit
  FAIL_REGULAR_EXPRESSION "physics/(engine_state|pair_batch|wall_batch|flat_lanes|gather_lanes|step_schedule)\\.hpp|hwy/highway\\.h")

## The stream of a continuous press: feed, outlets, mass balance, residence times.
pressdem_add_test(physics_ball_flow
  SOURCES test_ball_flow.cpp
  LABELS physics
  LIBS pressdem_physics)

## Ball size distributions: drawn moments against the requested laws (issue 28).
pressdem_add_test(unit_size_distribution
  SOURCES test_size_distribution.cpp
  LABELS unit
  LIBS pressdem_physics)

## Bulk density, angle of repose, piston and wall start (the calibration scenes, configs/calibration/).
pressdem_add_test(physics_calibration_measures
  SOURCES test_calibration_measures.cpp
  LABELS physics
  LIBS pressdem_physics)

## Materials per ball and per wall: each pair's parameters in one run.
pressdem_add_test(physics_material_pairs
  SOURCES test_material_pairs.cpp
  LABELS physics
  LIBS pressdem_io)
