# bench_fip: FIP round trips, tool vs in-process FMU, 1 vs 4 tools stepped together (docs/fip.md, "Benchmark").
if(TARGET fip_adapter)
  add_executable(bench_fip bench_fip.cpp)
  target_link_libraries(bench_fip PRIVATE adas_master nlohmann_json::nlohmann_json)
  target_include_directories(bench_fip PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(bench_fip PRIVATE ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}")
  add_dependencies(bench_fip mass_fmu mass_tcp_fmu mass_native_fmu)
  if(TARGET clock_fmu) # the test FMUs (ADAS_BUILD_TESTS) drive the multi-tool systems
    add_dependencies(bench_fip clock_fmu)
  endif()
endif()
