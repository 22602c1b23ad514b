# Host unit tests of the ADAS functions (ecu_apps/adas) and their model-in-the-loop FMU.
foreach(t lka atc)
  add_executable(test_${t} test_${t}.cpp)
  target_link_libraries(test_${t} PRIVATE adas_apps GTest::gtest GTest::gtest_main)
  gtest_discover_tests(test_${t} DISCOVERY_TIMEOUT 30 PROPERTIES LABELS ecu_apps)
endforeach()

# The system configurations' adas.dbc codec (ecu_apps/sc/common) against the C++ DBC reader.
add_executable(test_sc_frames test_sc_frames.cpp)
target_link_libraries(test_sc_frames PRIVATE sc_frames adas_vp GTest::gtest GTest::gtest_main)
target_compile_definitions(test_sc_frames PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sc_frames DISCOVERY_TIMEOUT 30 PROPERTIES LABELS ecu_apps)

# The configurations end to end through adas-cosim (real traffic, vehicle and ADAS FMUs).
if(TARGET adas-cosim AND TARGET vehicle_fmu AND TARGET traffic_fmu)
  add_executable(test_configurations test_configurations.cpp)
  target_link_libraries(test_configurations PRIVATE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_include_directories(test_configurations PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_configurations PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
    ADAS_TEST_FIRMWARE_DIR="${ADAS_FIRMWARE_DIR}")
  add_dependencies(test_configurations adas-cosim adas_fmu vehicle_fmu traffic_fmu driver_fmu)
  if(TARGET vp_fmu)
    add_dependencies(test_configurations vp_fmu fw_sc_sca fw_sc_scc_atc fw_sc_scc_lka)
    add_dependencies(test_configurations fw_sc_scb fw_sc_scd_ecu1 fw_sc_scd_ecu2)
  endif()
  gtest_discover_tests(test_configurations DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300 LABELS ecu_apps)

  # Every frame of SCA–SCD at its adas.dbc cycle, from the VP's candump trace (2 s of each country drive).
  if(TARGET vp_fmu)
    add_executable(test_sc_frame_periods test_sc_frame_periods.cpp)
    target_link_libraries(test_sc_frame_periods PRIVATE adas_vp GTest::gtest GTest::gtest_main)
    target_include_directories(test_sc_frame_periods PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_compile_definitions(test_sc_frame_periods PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
      ADAS_TEST_FIRMWARE_DIR="${ADAS_FIRMWARE_DIR}")
    add_dependencies(test_sc_frame_periods adas-cosim vehicle_fmu traffic_fmu driver_fmu vp_fmu fw_sc_sca fw_sc_scb
      fw_sc_scc_atc fw_sc_scc_lka fw_sc_scd_ecu1 fw_sc_scd_ecu2)
    gtest_discover_tests(test_sc_frame_periods DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 LABELS ecu_apps)
  endif()
endif()

# The ten generated system-configuration scenarios match their generator (docs/adas-apps.md "Scenarios").
find_program(ADAS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ADAS_PYTHON3)
  add_test(NAME sc_scenarios_up_to_date
           COMMAND ${ADAS_PYTHON3} ${PROJECT_SOURCE_DIR}/scenarios/tools/gen_sc_scenarios.py --check)
  set_tests_properties(sc_scenarios_up_to_date PROPERTIES LABELS ecu_apps)
endif()
