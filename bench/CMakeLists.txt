find_package(benchmark REQUIRED)
add_executable(shearjam_bench bench_steps.cpp bench_kernels.cpp bench_machine.cpp)
target_link_libraries(shearjam_bench PRIVATE shearjam::core shearjam_warnings benchmark::benchmark benchmark::benchmark_main
  OpenMP::OpenMP_CXX)

# Whole runs from pre-sheared states: the README's performance table (scripts/bench.sh).
add_executable(shearjam_bench_runs bench_runs.cpp)
target_compile_definitions(shearjam_bench_runs PRIVATE SHEARJAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(shearjam_bench_runs PRIVATE shearjam::core shearjam_warnings fmt::fmt)

# Paired in-process A/B of two starting configurations (docs/performance.md, session 17).
add_executable(shearjam_bench_ab bench_ab.cpp)
target_link_libraries(shearjam_bench_ab PRIVATE shearjam::core shearjam_warnings)

# Target 3 in one process: Systems of different N in turn, ratios per round (session 18).
add_executable(shearjam_bench_scale bench_scale.cpp)
target_link_libraries(shearjam_bench_scale PRIVATE shearjam::core shearjam_warnings)
