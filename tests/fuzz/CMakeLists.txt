# fuzz/ in the normal (gcc) build (docs/fuzzing.md):
# 1. test_fuzz_replay_<target>: the fuzz target's source compiled by gcc against the real libraries, replaying its
#    seeds and regression inputs (fuzz/corpus/<target>/), no clang needed;
# 2. if clang with libFuzzer is installed: fuzz_build (fixture: scripts/fuzz.sh configures and builds the clang
#    tree in build/fuzz) and fuzz_<target>, each running its libFuzzer target for ADAS_FUZZ_CI_RUNS executions.
set(fuzz_src ${PROJECT_SOURCE_DIR}/fuzz)

# adas_fuzz_replay_test(target libraries...)
function(adas_fuzz_replay_test target)
  foreach(lib ${ARGN})
    if(NOT TARGET ${lib})
      return()
    endif()
  endforeach()
  set(name test_fuzz_replay_${target})
  add_executable(${name} ${fuzz_src}/fuzz_${target}.cpp test_corpus_replay.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${fuzz_src})
  target_compile_definitions(${name} PRIVATE ADAS_FUZZ_CORPUS_DIR="${fuzz_src}/corpus/${target}")
  gtest_discover_tests(${name} TEST_PREFIX "${target}." DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120)
  set_property(GLOBAL APPEND PROPERTY ADAS_FUZZ_REPLAYED ${target})
endfunction()

adas_fuzz_replay_test(fip_frame adas_fip)
adas_fuzz_replay_test(fip_message adas_fip)
adas_fuzz_replay_test(fip_json fip_adapter_core)
adas_fuzz_replay_test(model_description adas_fmi)
adas_fuzz_replay_test(ssd adas_ssp)
adas_fuzz_replay_test(ssv adas_ssp)
adas_fuzz_replay_test(dbc adas_vp)
adas_fuzz_replay_test(elf adas_vp)
adas_fuzz_replay_test(platform_json adas_vp nlohmann_json::nlohmann_json)
adas_fuzz_replay_test(vehicle_json adas_vehicle)
adas_fuzz_replay_test(oil adas_oil)
adas_fuzz_replay_test(drive_log adas_driver)
adas_fuzz_replay_test(manoeuvre adas_driver)

if(TARGET adas_vp)
  add_executable(test_fuzz_tree test_fuzz_tree.cpp)
  target_link_libraries(test_fuzz_tree PRIVATE adas_vp GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_fuzz_tree PRIVATE ADAS_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_fuzz_tree DISCOVERY_TIMEOUT 30)
endif()

# The libFuzzer runs, when clang and its fuzzer runtime (libclang-rt-14-dev) are installed.
set(ADAS_FUZZ_CI_RUNS 20000 CACHE STRING "executions per fuzz target in the fuzz_<target> CTests")
find_program(ADAS_FUZZ_CLANG NAMES clang)
find_program(ADAS_FUZZ_BASH NAMES bash)
set(fuzz_runtime "")
if(ADAS_FUZZ_CLANG)
  execute_process(COMMAND ${ADAS_FUZZ_CLANG} -print-file-name=libclang_rt.fuzzer-${CMAKE_SYSTEM_PROCESSOR}.a
    OUTPUT_VARIABLE fuzz_runtime OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
endif()
if(NOT ADAS_FUZZ_CLANG OR NOT ADAS_FUZZ_BASH OR NOT EXISTS "${fuzz_runtime}")
  message(STATUS "fuzz: clang with libFuzzer not found: the fuzz_<target> CTests are skipped (install clang and "
                 "libclang-rt-14-dev, scripts/setup.sh)")
  return()
endif()
set(fuzz_tree ${PROJECT_BINARY_DIR}/fuzz)
add_test(NAME fuzz_build COMMAND ${ADAS_FUZZ_BASH} ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build-only --build-dir ${fuzz_tree})
set_tests_properties(fuzz_build PROPERTIES FIXTURES_SETUP adas_fuzz_tree TIMEOUT 900)
get_property(replayed GLOBAL PROPERTY ADAS_FUZZ_REPLAYED)
foreach(target IN LISTS replayed)
  add_test(NAME fuzz_${target} COMMAND ${ADAS_FUZZ_BASH} ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --no-build
    --build-dir ${fuzz_tree} --runs ${ADAS_FUZZ_CI_RUNS} ${target})
  set_tests_properties(fuzz_${target} PROPERTIES FIXTURES_REQUIRED adas_fuzz_tree TIMEOUT 300)
endforeach()
