# driver/ suites (docs/driver.md "Tests"): the model on a point-mass/bicycle plant, the PRNG, manoeuvre files and
# drive logs without any FMU.
if(NOT TARGET adas_driver)
  return()
endif()

function(adas_driver_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE adas_driver GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADAS_TEST_FMU_DIR="${ADAS_FMU_DIR}" ADAS_TEST_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
endfunction()

adas_driver_test(test_driver_model test_driver_model.cpp)
adas_driver_test(test_driver_prng test_prng.cpp)
adas_driver_test(test_manoeuvres test_manoeuvres.cpp)
adas_driver_test(test_drive_log test_drive_log.cpp)
