# bench_traffic (docs/traffic.md, "Performance"): run on demand through scripts/bench.sh, never as a test.
add_executable(bench_traffic bench_traffic.cpp)
target_link_libraries(bench_traffic PRIVATE adas_traffic adas_ego_script nlohmann_json::nlohmann_json)
target_compile_definitions(bench_traffic PRIVATE ADAS_BENCH_NETS_DIR="${PROJECT_BINARY_DIR}/sumo_nets")
add_dependencies(bench_traffic sumo_nets)
