## Validation runs of the main scene (configs/okb1_main.yaml, shortened): slower than the unit and
## physics tests (tens of seconds), labelled `validation` so that `ctest -LE validation` skips them.
pressdem_add_test(validation_energy_ledger
  SOURCES energy_ledger_main.cpp
  LABELS validation
  LIBS pressdem_io)
target_compile_definitions(validation_energy_ledger PRIVATE PRESSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

## Stored figures: tests/validation/okb1_main_regression.json, written by scripts/regenerate_regression.sh.
pressdem_add_test(validation_okb1_regression
  SOURCES okb1_main_regression.cpp
  LABELS validation
  LIBS pressdem_io)
target_compile_definitions(validation_okb1_regression PRIVATE PRESSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

set_tests_properties(validation_energy_ledger validation_okb1_regression PROPERTIES
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
