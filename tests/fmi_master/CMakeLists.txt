# One test executable per concept; FMU paths come in through ADAS_TEST_FMU_DIR.
function(adas_master_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_master GTest::gtest GTest::gtest_main PkgConfig::LIBZIP)
  target_compile_definitions(${name} PRIVATE ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}"
    ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  get_property(fmus GLOBAL PROPERTY ADAS_FMUS)
  if(fmus)
    add_dependencies(${name} ${fmus})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endfunction()
adas_master_test(test_execution test_execution.cpp)
adas_master_test(test_step_thread test_step_thread.cpp)

adas_master_test(test_model_description test_model_description.cpp)
adas_master_test(test_fmu_package test_fmu_package.cpp)
adas_master_test(test_fmu_instance test_fmu_instance.cpp)
adas_master_test(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cli adas-cosim)
if(TARGET mass_fmu) # a tool FMU, for the temporary-directory tests
  add_dependencies(test_cli mass_fmu fip-mass-tool)
endif()
# adas-cosim scenario: needs the FMUs it points at and the test net cross (tests/vehicle_dyn, vehicle_test_nets).
if(TARGET adas_vehicle)
  adas_master_test(test_scenario test_scenario.cpp)
  target_link_libraries(test_scenario PRIVATE nlohmann_json::nlohmann_json pugixml::pugixml)
  target_compile_definitions(test_scenario PRIVATE
    ADAS_TEST_CROSS_NET="${PROJECT_BINARY_DIR}/tests/vehicle_dyn/nets/cross.net.xml")
  add_dependencies(test_scenario adas-cosim vehicle_test_nets traffic_fmu vehicle_fmu driver_fmu vp_fmu)
endif()
adas_master_test(test_sweep test_sweep.cpp)
target_link_libraries(test_sweep PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_sweep PRIVATE ADAS_TEST_FIRMWARE_DIR="${ADAS_FIRMWARE_DIR}")
add_dependencies(test_sweep adas-cosim)
if(TARGET fw_wfi_idle)
  add_dependencies(test_sweep fw_wfi_idle) # a vp.fmu sweep (Sweep.ParallelVpRunsKeepTheirOwnOutputs)
endif()
adas_master_test(test_system_structure test_system_structure.cpp)
# adas-cosim report on real 3 s runs of the country road (SCD on the VP, and MiL): needs the tool FMUs and the SCD firmware.
if(TARGET vp_fmu AND TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET adas_fmu)
  adas_master_test(test_report test_report.cpp)
  target_compile_definitions(test_report PRIVATE ADAS_TEST_FIRMWARE_DIR="${ADAS_FIRMWARE_DIR}")
  target_link_libraries(test_report PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(test_report adas-cosim adas_fmu driver_fmu traffic_fmu vehicle_fmu vp_fmu fw_sc_scd_ecu1 fw_sc_scd_ecu2)
endif()
# The overview plot's state panels (tls_state, lka_mode) carry the states' names: Debian's python3 + matplotlib.
add_test(NAME plot_results_state_names COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_plot_results.py)
set_tests_properties(plot_results_state_names PROPERTIES LABELS fmi_master)
# The live view's server, controls and observer (civetweb's client in the test); docs/live.md.
adas_master_test(test_live_server test_live_server.cpp)
target_link_libraries(test_live_server PRIVATE adas_live civetweb::civetweb nlohmann_json::nlohmann_json)
# A real 3 s city drive with --live 0 --live-token, paced at real time, checked by scripts/live_client.py: the page, net.json,
# frames with the ego's signals and SUMO's vehicles, a pause that holds the simulated time, resume.
# Also a foreign Host or Origin and a missing token refused with 403 (--refusals --token; docs/live.md "Security").
if(TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET driver_fmu)
  add_test(NAME live_city_driver
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/live_client.py --pause --refusals --token
            --run $<TARGET_FILE:adas-cosim> scenarios/city_driver.ssd --stop 3 --out ${CMAKE_CURRENT_BINARY_DIR}/live_city_driver
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(live_city_driver PROPERTIES TIMEOUT 120)
  # The page in headless chromium (scripts/live_browser_test.py): lanes, ego and vehicles drawn, frames arriving,
  # space pauses and resumes, the throttle key drives (--live-drive) and reaches results.csv, the recorded drive
  # replays bit for bit; the screenshot goes to build/tests/fmi_master/live_browser/live.png. Skipped (77) without
  # chromium.
  add_test(NAME live_browser
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/live_browser_test.py --drive --replay-check
            --out ${CMAKE_CURRENT_BINARY_DIR}/live_browser
            --run $<TARGET_FILE:adas-cosim> scenarios/city_driver.ssd --stop 8 --out ${CMAKE_CURRENT_BINARY_DIR}/live_browser/run
            --record-drive ${CMAKE_CURRENT_BINARY_DIR}/live_browser/drive.log
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # The chromium tests pace at real time: never two at once (ctest -j2), so neither starves the other's pacing.
  set_tests_properties(live_browser PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77 RESOURCE_LOCK live_chromium)
  # A person's acceptance run of the default scenario with the VP (city_scd) at real time: started paused
  # (--live-paused) and started from the page, the panel shows each vECU's MIPS, the traffic lights are drawn, the
  # page shows "finished" after 20 s of simulated time; the frame rate the page received is printed, not asserted.
  if(TARGET vp_fmu)
    add_test(NAME live_city_scd
      COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/live_browser_test.py --paused --vecus --lights --finished
              --out ${CMAKE_CURRENT_BINARY_DIR}/live_city_scd
              --run $<TARGET_FILE:adas-cosim> scenarios/city_scd.ssd --stop 20 --out ${CMAKE_CURRENT_BINARY_DIR}/live_city_scd/run
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(live_city_scd PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 RESOURCE_LOCK live_chromium)
  endif()
endif()
