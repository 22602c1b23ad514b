# Test FMUs (docs/test-fmus.md). Every FMU but dahlquist is a short model file on the shared framework
# (fmu_framework.c); dahlquist is self-contained, in the manner of a tool-exported FMU.

# Flags substituted into the modelDescription templates; the functions below see them (CMake variable scope).
set(TEST_FMU_ONCE_ONLY false)
set(TEST_FMU_ASYNC false)

# test_fmu(<name> <model.c> <modelDescription.xml.in> [COMPILE_DEFINITIONS ...])
function(test_fmu name model xml)
  adas_add_fmu(${name}
    MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/${xml}
    SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmu_framework.c ${CMAKE_CURRENT_SOURCE_DIR}/${model}
    LIBRARIES Threads::Threads m
    ${ARGN})
  target_include_directories(fmu_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endfunction()

test_fmu(gain gain.c gain.xml.in)
test_fmu(integrator integrator.c integrator.xml.in)
set(TEST_FMU_ASYNC true)
test_fmu(async_integrator integrator.c integrator.xml.in COMPILE_DEFINITIONS FW_ASYNC)
set(TEST_FMU_ASYNC false)
test_fmu(counter counter.c counter.xml.in)
test_fmu(clock clock.c clock.xml.in)
test_fmu(failer failer.c failer.xml.in)

adas_add_fmu(dahlquist
  MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/dahlquist.xml.in
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dahlquist.c
  LIBRARIES m)

# Variants for the error paths of the importer.
test_fmu(bad_missing_symbol gain.c gain.xml.in COMPILE_DEFINITIONS FW_OMIT_GET_STRING)
test_fmu(bad_guid gain.c gain.xml.in
  COMPILE_DEFINITIONS FMU_BINARY_GUID="{00000000-0000-0000-0000-00000000bad0}")
set(TEST_FMU_ONCE_ONLY true)
test_fmu(once_only gain.c gain.xml.in COMPILE_DEFINITIONS FW_ONCE_PER_PROCESS)
set(TEST_FMU_ONCE_ONLY false)

# fmu_smoke: loads the binaries straight with dlopen, so the FMUs are checked without the master.
add_executable(fmu_smoke fmu_smoke.c)
target_include_directories(fmu_smoke PRIVATE ${PROJECT_SOURCE_DIR}/fmi_master/include)
target_link_libraries(fmu_smoke PRIVATE ${CMAKE_DL_LIBS} Threads::Threads m)
add_dependencies(fmu_smoke gain_fmu integrator_fmu async_integrator_fmu counter_fmu clock_fmu failer_fmu dahlquist_fmu
  bad_missing_symbol_fmu bad_guid_fmu once_only_fmu)
add_test(NAME fmu_smoke COMMAND fmu_smoke ${ADAS_FMU_DIR})
set_tests_properties(fmu_smoke PROPERTIES TIMEOUT 60)
