find_package(benchmark REQUIRED)
add_executable(thicket_bench bench_main.cpp bench_kernels.cpp bench_analysis.cpp bench_machine.cpp)
target_link_libraries(thicket_bench PRIVATE thicket_engine benchmark::benchmark)
