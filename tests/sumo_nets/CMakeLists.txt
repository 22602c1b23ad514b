# The networks as built (test_sumo_nets) and the committed plain-XML sources against their generators.
add_executable(test_sumo_nets test_sumo_nets.cpp)
target_link_libraries(test_sumo_nets PRIVATE adas_traffic pugixml::pugixml GTest::gtest GTest::gtest_main)
target_compile_definitions(test_sumo_nets PRIVATE ADAS_TEST_NETS_DIR="${PROJECT_BINARY_DIR}/sumo_nets")
add_dependencies(test_sumo_nets sumo_nets)
gtest_discover_tests(test_sumo_nets DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 300)

find_program(ADAS_TEST_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(ADAS_TEST_SYSTEM_PYTHON)
  add_test(NAME sumo_nets_sources_up_to_date
    COMMAND ${ADAS_TEST_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/sumo_nets/tools/check_sources.py)
  set_tests_properties(sumo_nets_sources_up_to_date PROPERTIES TIMEOUT 60)
endif()
