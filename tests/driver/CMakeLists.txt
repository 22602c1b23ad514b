# driver/ suites (docs/driver.md "Tests"): the model on a point-mass/bicycle plant, the PRNG, manoeuvre files and
# drive logs without any FMU; the route mode's path and its closed loop on small nets; then driver.fmu through
# adas-cosim: record a city drive with real SUMO and replay it bit for bit, the replay errors, a route through the
# city with the ODE vehicle.
if(NOT TARGET adas_driver)
  return()
endif()

function(adas_driver_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_driver GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)
endfunction()

adas_driver_test(test_driver_model test_driver_model.cpp)
adas_driver_test(test_driver_prng test_prng.cpp)
adas_driver_test(test_manoeuvres test_manoeuvres.cpp)
adas_driver_test(test_drive_log test_drive_log.cpp)

# Route mode on small nets built by netconvert (the options of tests/vehicle_dyn's nets): cross (from
# tests/vehicle_dyn/nets) and this folder's motorway and block.
find_program(NETCONVERT netconvert)
if(NETCONVERT)
  set(driver_net_dir ${CMAKE_CURRENT_BINARY_DIR}/nets)
  set(driver_nets)
  foreach(spec cross:${PROJECT_SOURCE_DIR}/tests/vehicle_dyn/nets motorway:${CMAKE_CURRENT_SOURCE_DIR}/nets
               block:${CMAKE_CURRENT_SOURCE_DIR}/nets)
    string(REPLACE ":" ";" spec ${spec})
    list(GET spec 0 net)
    list(GET spec 1 src)
    adas_plain_test_net(built NAME ${net} SOURCE_DIR ${src} OUTPUT_DIR ${driver_net_dir})
    list(APPEND driver_nets ${built})
  endforeach()
  add_custom_target(driver_test_nets DEPENDS ${driver_nets})
  foreach(t test_route_path test_driver_route)
    adas_driver_test(${t} ${t}.cpp)
    target_compile_definitions(${t} PRIVATE ADAS_DRIVER_TEST_NET_DIR="${driver_net_dir}")
    add_dependencies(${t} driver_test_nets)
  endforeach()
else()
  message(WARNING "netconvert not found (install sumo): the route mode tests of the driver are not built")
endif()

# End to end through the master: needs the driver FMU, and for the city drive traffic.fmu, vehicle.fmu and the nets.
if(TARGET driver_fmu AND TARGET adas-cosim)
  adas_driver_test(test_driver_fmu test_driver_fmu.cpp)
  add_dependencies(test_driver_fmu driver_fmu adas-cosim clock_fmu gain_fmu integrator_fmu) # + examples/chain.ssd
  if(TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET sumo_nets)
    target_compile_definitions(test_driver_fmu PRIVATE ADAS_DRIVER_TEST_CITY=1
      ADAS_DRIVER_TEST_CITY_NET="${CMAKE_BINARY_DIR}/sumo_nets/city/city.net.xml")
    add_dependencies(test_driver_fmu traffic_fmu vehicle_fmu sumo_nets)
  endif()
endif()
