add_executable(pressdem pressdem.cpp)
target_link_libraries(pressdem PRIVATE pressdem_io)
target_compile_definitions(pressdem PRIVATE PRESSDEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
