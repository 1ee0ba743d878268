# Google Benchmark programs: the step loop and whole runs (speed is measured here, never in
# unit tests). Run them with scripts/bench.sh.
find_package(benchmark REQUIRED)
add_executable(hevsim_bench simulation_bench.cpp)
target_link_libraries(hevsim_bench PRIVATE hevsim_hybrid benchmark::benchmark hevsim_warnings)
target_compile_definitions(hevsim_bench PRIVATE HEVSIM_BENCH_DATA_DIR="${HEVSIM_DATA_DIR}")
# The DP fuel bound over the NEDC (hevsim optimal), 1 and 2 threads.
add_executable(hevsim_optimal_bench optimal_bench.cpp)
target_link_libraries(hevsim_optimal_bench PRIVATE hevsim_optimal benchmark::benchmark hevsim_warnings)
target_compile_definitions(hevsim_optimal_bench PRIVATE HEVSIM_BENCH_DATA_DIR="${HEVSIM_DATA_DIR}")
