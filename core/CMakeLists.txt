add_library(pressdem_core INTERFACE)
target_include_directories(pressdem_core INTERFACE ${CMAKE_SOURCE_DIR})
target_link_libraries(pressdem_core INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)
