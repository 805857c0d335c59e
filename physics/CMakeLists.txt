add_library(pressdem_physics STATIC
  fill.cpp
  helicoid_sectors.cpp
  press_measurements.cpp
  servo_controller.cpp
  simulation.cpp
  travel_guard.cpp
)
target_include_directories(pressdem_physics PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pressdem_physics PUBLIC pressdem_geometry pressdem_core)
