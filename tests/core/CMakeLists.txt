## Unit tests of core/ (label unit).

pressdem_add_test(unit_neighbour_list
  SOURCES test_neighbour_list.cpp
  LABELS unit
  LIBS pressdem_core OpenMP::OpenMP_CXX)
## Two OpenMP threads on a shared machine: let idle threads sleep instead of spinning.
set_tests_properties(unit_neighbour_list PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=passive")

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

pressdem_add_test(unit_particle_fields
  SOURCES test_particle_fields.cpp
  LABELS unit
  LIBS pressdem_core)
