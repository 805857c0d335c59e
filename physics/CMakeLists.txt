add_library(pressdem_physics STATIC
  ball_changes.cpp
  ball_feed.cpp
  ball_flow.cpp
  ball_outlet.cpp
  contact_history.cpp
  contact_model_registry.cpp
  material_pair_models.cpp
  damping_model_registry.cpp
  fill.cpp
  helicoid_sectors.cpp
  integrator_drift.cpp
  integrator_finish.cpp
  ledger_terms.cpp
  neighbour_upkeep.cpp
  pair_contacts.cpp
  pair_records.cpp
  press_measurements.cpp
  bulk_density.cpp
  heap_angle.cpp
  piston_controller.cpp
  wall_start.cpp
  servo_controller.cpp
  size_distribution.cpp
  simulation.cpp
  simulation_state.cpp
  stability_guards.cpp
  step_schedule.cpp
  travel_guard.cpp
  wall_contacts.cpp
  work_split.cpp
)
target_include_directories(pressdem_physics PUBLIC ${CMAKE_SOURCE_DIR} ${HWY_INCLUDE_DIR})
# Static dispatch only: Highway compiles the kernels for the target -march names, and no other.
# HWY_DISABLE_PCLMUL_AES: the kernels use no AES or carry-less multiply, so Highway's AVX2 target
# must not require them (else x86-64-v3 gets the two-lane SSE4 target, whose MulAdd is not fused).
target_compile_definitions(pressdem_physics PUBLIC HWY_COMPILE_ONLY_STATIC=1 HWY_DISABLE_PCLMUL_AES=1)
target_link_libraries(pressdem_physics PUBLIC pressdem_geometry pressdem_core)
