find_package(benchmark REQUIRED)

add_executable(bed_throughput bed_throughput.cpp)
target_link_libraries(bed_throughput PRIVATE pressdem_physics)

add_executable(micro_benchmarks micro_benchmarks.cpp)
target_link_libraries(micro_benchmarks PRIVATE pressdem_physics benchmark::benchmark)
