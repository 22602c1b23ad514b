# bench/run and its accuracy analysis (scripts/quantum_accuracy.py), docs/benchmarks.md.
find_program(ADAS_BENCH_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
# bench_vp and bench_traffic are defined later (bench/ joins after tests/): ADAS_BUILD_BENCH says they will be.
if(ADAS_BENCH_PYTHON3 AND ADAS_BUILD_BENCH AND TARGET adas-cosim AND TARGET vp_fmu AND TARGET traffic_fmu)
  add_executable(test_bench_run test_bench_run.cpp)
  target_link_libraries(test_bench_run PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(test_bench_run PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_bench_run PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADAS_TEST_BUILD_DIR="${PROJECT_BINARY_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    ADAS_PYTHON3="${ADAS_BENCH_PYTHON3}")
  add_dependencies(test_bench_run adas-cosim bench_vp bench_traffic sumo_nets traffic_fmu vehicle_fmu driver_fmu vp_fmu
    fw_sc_sca fw_sc_scb fw_sc_scc_atc fw_sc_scc_lka fw_sc_scd_ecu1 fw_sc_scd_ecu2)
  # The quick suite takes well under a minute on a quiet machine; the timeout allows for a loaded one.
  gtest_discover_tests(test_bench_run DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 900 LABELS "bench;e2e")
endif()
