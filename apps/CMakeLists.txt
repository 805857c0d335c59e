add_executable(pressdem pressdem.cpp)
target_link_libraries(pressdem PRIVATE pressdem_io)
