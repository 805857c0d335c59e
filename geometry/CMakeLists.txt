add_library(pressdem_geometry STATIC
  helicoid_distance.cpp
  helicoid_patch.cpp
  thread_solid.cpp
  wall_broad_phase.cpp
  worm.cpp
)
target_include_directories(pressdem_geometry PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pressdem_geometry PUBLIC pressdem_core)
