pressdem_add_test(physics_impact
  SOURCES test_impact.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_rolling
  SOURCES test_rolling.cpp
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
  SOURCES measure_sectors.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_measure_servo
  SOURCES measure_servo.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_measure_janssen
  SOURCES measure_janssen.cpp
  LABELS physics
  LIBS pressdem_physics)

pressdem_add_test(physics_measure_bookkeeping
  SOURCES measure_bookkeeping.cpp
  LABELS physics
  LIBS pressdem_io)
target_compile_definitions(physics_measure_bookkeeping PRIVATE PRESSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
set_tests_properties(physics_measure_bookkeeping PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

## Press-specific physics: single balls on the helicoid (restitution, normal, conveying, power-screw
## torque), fills, and the filled reference scene with the worm turning.
pressdem_add_test(physics_press_fill
  SOURCES press_fill.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_press_helicoid_impact
  SOURCES press_helicoid_impact.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_press_screw
  SOURCES press_screw.cpp
  LABELS physics
  LIBS pressdem_io)

pressdem_add_test(physics_press_scene
  SOURCES press_scene_run.cpp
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

## Balls inserted and removed between steps (physics/ball_changes.hpp).
pressdem_add_test(physics_ball_changes
  SOURCES test_ball_changes.cpp
  LABELS physics
  LIBS pressdem_physics)
set_tests_properties(physics_ball_changes PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")
