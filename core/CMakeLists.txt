add_library(pressdem_core STATIC
  cell_grid.cpp
  neighbour_list.cpp
  particle_store.cpp
)
target_include_directories(pressdem_core PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pressdem_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
