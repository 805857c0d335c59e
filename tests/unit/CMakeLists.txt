pressdem_add_test(unit_neighbour_list
  SOURCES test_neighbour_list.cpp
  LABELS unit
  LIBS pressdem_core OpenMP::OpenMP_CXX)
