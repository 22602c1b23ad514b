add_executable(bench_master bench_master.cpp)
target_link_libraries(bench_master PRIVATE adas_master nlohmann_json::nlohmann_json)
target_include_directories(bench_master PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_master PRIVATE ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}")
