# Results file (HDF5), XDMF index and the plot script.
set(PRESSDEM_IO_TEST_OUT ${CMAKE_CURRENT_BINARY_DIR}/out)

pressdem_add_test(io_results_file SOURCES test_results_file.cpp LABELS io LIBS pressdem_io)
pressdem_add_test(io_xdmf SOURCES test_xdmf.cpp LABELS io LIBS pressdem_io pugixml::pugixml)
pressdem_add_test(io_sample_run SOURCES test_sample_run.cpp LABELS io LIBS pressdem_io)
pressdem_add_test(io_checkpoint SOURCES test_checkpoint.cpp LABELS io LIBS pressdem_io)
pressdem_add_test(io_flow_restart SOURCES test_flow_restart.cpp LABELS io LIBS pressdem_io)
set_tests_properties(io_results_file io_xdmf io_sample_run io_checkpoint PROPERTIES ENVIRONMENT "PRESSDEM_IO_TEST_DIR=${PRESSDEM_IO_TEST_OUT}")
set_tests_properties(io_sample_run PROPERTIES FIXTURES_SETUP io_sample_run)

# Debian's interpreter first: python3-matplotlib and python3-h5py (scripts/setup.sh) belong to it.
find_program(PRESSDEM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(PRESSDEM_PYTHON3 python3)
set(sample ${PRESSDEM_IO_TEST_OUT}/sample_run)
add_test(NAME io_xdmf_minidom
         COMMAND ${PRESSDEM_PYTHON3} -c "import sys, xml.dom.minidom\nxml.dom.minidom.parse(sys.argv[1])"
                 ${sample}/run/particles.xdmf)
add_test(NAME io_plot_results
         COMMAND ${PRESSDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_plot_results.py
                 ${CMAKE_SOURCE_DIR}/scripts/plot_results.py ${sample})
add_test(NAME io_plot_regimes
         COMMAND ${PRESSDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_plot_regimes.py
                 ${CMAKE_SOURCE_DIR}/scripts/plot_regimes.py ${sample}/run ${PRESSDEM_IO_TEST_OUT}/plot_regimes)
set_tests_properties(io_xdmf_minidom io_plot_results io_plot_regimes PROPERTIES FIXTURES_REQUIRED io_sample_run LABELS io)

# ParaView is optional (not installed by scripts/setup.sh): where it is, both its XDMF readers must
# see the sample run's three snapshots (io_sample_run writes 10, 20, 30 particles at 0, 0.1, 0.2 s).
find_program(PRESSDEM_PVPYTHON pvpython)
if(PRESSDEM_PVPYTHON)
  add_test(NAME io_xdmf_paraview
           COMMAND ${PRESSDEM_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_xdmf_paraview.py ${sample}/run/particles.xdmf
                   --times 0 0.1 0.2 --points 10 20 30)
  set_tests_properties(io_xdmf_paraview PROPERTIES FIXTURES_REQUIRED io_sample_run LABELS io)
endif()

## Unit tests of io/ pieces: scene reader, limits, text escapes, folder lock (label unit).
pressdem_add_test(unit_scene_errors
  SOURCES test_scene_errors.cpp
  LABELS unit
  LIBS pressdem_io)
## The CLI half of the test runs the real pressdem binary.
add_dependencies(unit_scene_errors pressdem)
target_compile_definitions(unit_scene_errors PRIVATE PRESSDEM_BINARY="$<TARGET_FILE:pressdem>")

pressdem_add_test(unit_scene_hertz
  SOURCES test_scene_hertz.cpp
  LABELS unit
  LIBS pressdem_io)

pressdem_add_test(unit_text_escape
  SOURCES test_text_escape.cpp
  LABELS unit
  LIBS pressdem_io)

pressdem_add_test(unit_recent_rate
  SOURCES test_recent_rate.cpp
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

pressdem_add_test(unit_flow_scene
  SOURCES test_flow_scene.cpp
  LABELS unit
  LIBS pressdem_io)

## Size distributions in scenes and balls read from files (issue 28).
pressdem_add_test(unit_scene_sizes
  SOURCES test_scene_sizes.cpp
  LABELS unit
  LIBS pressdem_io)
add_dependencies(unit_scene_sizes pressdem)
target_compile_definitions(unit_scene_sizes PRIVATE PRESSDEM_BINARY="$<TARGET_FILE:pressdem>")

pressdem_add_test(unit_ball_files
  SOURCES test_ball_files.cpp
  LABELS unit
  LIBS pressdem_io)
set_tests_properties(unit_ball_files PROPERTIES ENVIRONMENT "PRESSDEM_IO_TEST_DIR=${PRESSDEM_IO_TEST_OUT}")

pressdem_add_test(unit_scene_calibration
  SOURCES test_scene_calibration.cpp
  LABELS unit
  LIBS pressdem_io)
set_tests_properties(unit_scene_calibration PROPERTIES ENVIRONMENT "PRESSDEM_IO_TEST_DIR=${PRESSDEM_IO_TEST_OUT}")

pressdem_add_test(io_calibration_run SOURCES test_calibration_run.cpp LABELS io LIBS pressdem_io)
set_tests_properties(io_calibration_run PROPERTIES ENVIRONMENT "PRESSDEM_IO_TEST_DIR=${PRESSDEM_IO_TEST_OUT}")

pressdem_add_test(unit_scene_materials
  SOURCES test_scene_materials.cpp
  LABELS unit
  LIBS pressdem_io)
