find_package(benchmark REQUIRED)
add_executable(jointflow_bench core_bench.cpp)
target_link_libraries(jointflow_bench PRIVATE jointflow_core benchmark::benchmark)
target_compile_definitions(jointflow_bench PRIVATE JOINTFLOW_DATA_DIR="${JOINTFLOW_DATA_DIR}")

add_executable(jointflow_fit_latency fit_latency.cpp)
target_link_libraries(jointflow_fit_latency PRIVATE jointflow_core)
