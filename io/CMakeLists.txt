add_library(pressdem_io STATIC
  checkpoint.cpp
  progress.cpp
  scene_reader.cpp
  yaml_map.cpp
)
target_include_directories(pressdem_io PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pressdem_io PUBLIC pressdem_physics yaml-cpp)
