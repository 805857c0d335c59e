add_library(pressdem_io STATIC
  atomic_file.cpp
  ball_file.cpp
  checkpoint.cpp
  child_process.cpp
  folder_lock.cpp
  memory_estimate.cpp
  progress.cpp
  run_driver.cpp
  run_summary.cpp
  scene_ball_files.cpp
  scene_calibration.cpp
  scene_material_file.cpp
  scene_materials.cpp
  calibration_figures.cpp
  scene_measurements.cpp
  flow_summary.cpp
  scene_flow.cpp
  scene_particles.cpp
  scene_reader.cpp
  scene_sizes.cpp
  scene_walls.cpp
  sweep.cpp
  text_escape.cpp
  yaml_map.cpp
  hdf5_support.cpp
  results_file.cpp
  results_file_restart.cpp
  results_snapshot.cpp
  xdmf.cpp
)
target_include_directories(pressdem_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pressdem_io PUBLIC pressdem_physics yaml-cpp)
target_link_libraries(pressdem_io PUBLIC ${HDF5_C_LIBRARIES})
target_include_directories(pressdem_io PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(pressdem_io PRIVATE PRESSDEM_VERSION="${PROJECT_VERSION}"
  PRESSDEM_GIT_COMMIT="${PRESSDEM_GIT_COMMIT}" PRESSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
