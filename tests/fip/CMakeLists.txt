# FIP suites. Codec side: frames, values/messages, transports, the tool stub (each fast: the whole set < 10 s).
function(adas_fip_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_fip GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endfunction()

adas_fip_test(test_fip_frame test_fip_frame.cpp)
adas_fip_test(test_fip_values test_fip_values.cpp)
adas_fip_test(test_fip_transport test_fip_transport.cpp)
adas_fip_test(test_fip_tool test_fip_tool.cpp)
adas_fip_test(test_fip_auth test_fip_auth.cpp)
# PROTOCOL.md's worked example is checked frame by frame, so the document cannot drift from the codec.
target_compile_definitions(test_fip_values PRIVATE ADAS_FIP_PROTOCOL_MD="${CMAKE_CURRENT_SOURCE_DIR}/../../fip/PROTOCOL.md")
target_compile_definitions(test_fip_auth PRIVATE ADAS_FIP_PROTOCOL_MD="${CMAKE_CURRENT_SOURCE_DIR}/../../fip/PROTOCOL.md")

# --- adapter side (test_adapter*, test_e2e*) below ---
add_subdirectory(tools)

# The adapter FMU through the master's importer (fmu_instance, execution) and through adas-cosim. FMUs come from
# ADAS_TEST_FMU_DIR (build/fmus); every test uses its own temporary directories, so ctest -j is safe.
function(adas_adapter_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_master fip_adapter_core GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}"
    ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  get_property(tool_fmus GLOBAL PROPERTY ADAS_TOOL_FMUS)
  add_dependencies(${name} ${tool_fmus} mass_native_fmu clock_fmu gain_fmu fip-package fip-test-tool fip-impostor adas-cosim)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endfunction()
adas_adapter_test(test_adapter test_adapter.cpp)
adas_adapter_test(test_adapter_failures test_adapter_failures.cpp)
adas_adapter_test(test_adapter_in_process test_adapter_in_process.cpp)
adas_adapter_test(test_adapter_package test_adapter_package.cpp)
adas_adapter_test(test_e2e test_e2e.cpp)
# Fault injection through adas-cosim: SIGKILL, garbage, disk full (docs/failure.md).
adas_adapter_test(test_e2e_faults test_e2e_faults.cpp)
# FIP TCP on loopback unless an address is named (docs/failure.md "Security").
adas_adapter_test(test_adapter_security test_adapter_security.cpp)
