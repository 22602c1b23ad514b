# vehicle_dyn suites (docs/vehicle.md "Tests"): vehicle files, powertrain, dynamics against hand-computed bounds,
# road geometry and lane sensors on small known nets, and the vehicle FMU end to end through adas-cosim.
if(NOT TARGET adas_vehicle)
  return()
endif()

# Small nets with known geometry, built by netconvert like the project's nets (same options that matter).
find_program(NETCONVERT netconvert)
if(NOT NETCONVERT)
  message(WARNING "netconvert not found (install sumo): the vehicle_dyn tests are not built")
  return()
endif()
set(test_net_dir ${CMAKE_CURRENT_BINARY_DIR}/nets)
set(test_nets)
foreach(net straight curve cross grade crest)
  adas_plain_test_net(built NAME ${net} SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/nets OUTPUT_DIR ${test_net_dir})
  list(APPEND test_nets ${built})
endforeach()
# An OpenDRIVE import with elevation (a 1.5 % grade on road 1, a 7 m crest on road 4), as tests/nets imports it.
add_custom_command(OUTPUT ${test_net_dir}/small_roads.net.xml
  COMMAND ${CMAKE_COMMAND} -E make_directory ${test_net_dir}
  COMMAND ${CMAKE_COMMAND} -E env SUMO_HOME=/usr/share/sumo
          ${NETCONVERT} --opendrive-files ${PROJECT_SOURCE_DIR}/tests/nets/small_roads.xodr
          --output-file ${test_net_dir}/small_roads.net.xml --offset.disable-normalization true --no-turnarounds true
          --junctions.corner-detail 5 --opendrive.import-all-lanes false --no-warnings true
  DEPENDS ${PROJECT_SOURCE_DIR}/tests/nets/small_roads.xodr
  COMMENT "netconvert test net small_roads (OpenDRIVE)" VERBATIM)
list(APPEND test_nets ${test_net_dir}/small_roads.net.xml)
add_custom_target(vehicle_test_nets DEPENDS ${test_nets})

function(adas_vehicle_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_vehicle GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ADAS_VEHICLE_TEST_NET_DIR="${test_net_dir}"
    ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}"
    ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(${name} vehicle_test_nets)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endfunction()

adas_vehicle_test(test_vehicle_files test_vehicle_files.cpp)
target_link_libraries(test_vehicle_files PRIVATE nlohmann_json::nlohmann_json)
adas_vehicle_test(test_powertrain test_powertrain.cpp)
adas_vehicle_test(test_vehicle_dynamics test_vehicle_dynamics.cpp)
adas_vehicle_test(test_road_sensors test_road_sensors.cpp)
adas_vehicle_test(test_road_network test_road_network.cpp)
adas_vehicle_test(test_road_elevation test_road_elevation.cpp)
adas_vehicle_test(test_disturbances test_disturbances.cpp)
adas_vehicle_test(test_trajectory test_trajectory.cpp)

# End to end through the master: needs the FIP adapter (vehicle.fmu) and the scripted driver FMU.
if(TARGET vehicle_fmu AND TARGET adas-cosim)
  adas_vehicle_test(test_vehicle_fmu test_vehicle_fmu.cpp)
  target_link_libraries(test_vehicle_fmu PRIVATE nlohmann_json::nlohmann_json)
  add_dependencies(test_vehicle_fmu vehicle_fmu scripted_driver_fmu clock_fmu gain_fmu adas-cosim)
  if(TARGET traffic_fmu AND TARGET sumo_nets)
    target_compile_definitions(test_vehicle_fmu PRIVATE ADAS_VEHICLE_TEST_TRAFFIC=1)
    add_dependencies(test_vehicle_fmu traffic_fmu sumo_nets)
  endif()
endif()

# Standard manoeuvres (docs/manoeuvres.md): bench_manoeuvres' figures checked against the single-track model and the
# expected outcomes (the speed of the bench is not checked).
find_program(ADAS_VEHICLE_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ADAS_VEHICLE_PYTHON3 AND ADAS_BUILD_BENCH AND TARGET adas_vehicle)  # bench/ is added after tests/
  add_test(NAME vehicle_manoeuvres
           COMMAND ${ADAS_VEHICLE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_manoeuvres.py --bench $<TARGET_FILE:bench_manoeuvres>)
  set_tests_properties(vehicle_manoeuvres PROPERTIES LABELS vehicle TIMEOUT 120)
endif()
