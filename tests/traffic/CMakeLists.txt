# The traffic tool with real SUMO (docs/traffic.md). Each gtest case runs in its own process (gtest_discover_tests),
# which libsumo's one simulation per process needs. Light demand and short simulated times: the whole folder runs in
# well under a minute on two cores.
function(adas_traffic_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_traffic adas_ego_script GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ADAS_TEST_NETS_DIR="${PROJECT_BINARY_DIR}/sumo_nets"
    ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}" ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(${name} sumo_nets)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endfunction()

adas_traffic_test(test_sumo_config test_sumo_config.cpp)
adas_traffic_test(test_ego_script test_ego_script.cpp)
adas_traffic_test(test_traffic_simulation test_traffic_simulation.cpp)
adas_traffic_test(test_traffic_backends test_traffic_backends.cpp)
if(TARGET adas_vehicle)  # the test net cross is built by tests/vehicle_dyn (vehicle_test_nets)
  adas_traffic_test(test_foreign_config test_foreign_config.cpp)
  target_compile_definitions(test_foreign_config PRIVATE
    ADAS_TEST_CROSS_NET="${PROJECT_BINARY_DIR}/tests/vehicle_dyn/nets/cross.net.xml")
  add_dependencies(test_foreign_config vehicle_test_nets)
endif()

# End to end: adas-cosim runs scenarios/traffic_*.ssd with traffic.fmu (the tool through the FIP adapter) and the
# scripted ego.
if(TARGET traffic_fmu)
  adas_traffic_test(test_traffic_fmu test_traffic_fmu.cpp)
  target_link_libraries(test_traffic_fmu PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(test_traffic_fmu traffic_fmu scripted_ego_fmu adas-cosim)
endif()
