## Tests of the benchmarks' own machinery (bench/): not of speed, which is never asserted.
pressdem_add_test(bench_consolidated_state
  SOURCES test_consolidated_state.cpp
  LABELS unit
  LIBS pressdem_io)
target_include_directories(bench_consolidated_state PRIVATE ${CMAKE_SOURCE_DIR})
