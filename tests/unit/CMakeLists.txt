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
