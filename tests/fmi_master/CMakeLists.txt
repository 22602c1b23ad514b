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
