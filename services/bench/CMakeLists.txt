# Benchmark (not a ctest test; tests/dds registers a 1 s smoke run).
add_executable(bench_dds_latency bench_dds_latency.cpp)
target_link_libraries(bench_dds_latency PRIVATE pronk::services pronk::testing pronk::warnings)
