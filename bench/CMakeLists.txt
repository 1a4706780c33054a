add_executable(coalition_bench coalition_bench.cpp)
target_link_libraries(coalition_bench PRIVATE pursuit::coordinator benchmark::benchmark benchmark::benchmark_main)

add_executable(simulation_bench simulation_bench.cpp)
target_link_libraries(simulation_bench PRIVATE pursuit::app benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(simulation_bench PRIVATE PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
