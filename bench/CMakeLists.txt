find_package(benchmark REQUIRED)
add_executable(shearjam_bench bench_steps.cpp bench_kernels.cpp)
target_link_libraries(shearjam_bench PRIVATE shearjam::core shearjam_warnings benchmark::benchmark benchmark::benchmark_main)
