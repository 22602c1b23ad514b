# Test drives with verdicts (docs/testing.md): the ADAS metrics and criteria files of scripts/drive_metrics.py on
# synthetic runs; adas-cosim test end to end on a small entry; the catalogue's scenarios up to date with their
# generator; a short subset of the catalogue itself (MiL and SCD) through adas-cosim test.
find_program(ADAS_TESTING_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ADAS_TESTING_PYTHON3)
  return()
endif()

add_test(NAME adas_metrics COMMAND ${ADAS_TESTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_adas_metrics.py)
set_tests_properties(adas_metrics PROPERTIES LABELS testing TIMEOUT 120)
add_test(NAME catalogue_up_to_date
         COMMAND ${ADAS_TESTING_PYTHON3} ${PROJECT_SOURCE_DIR}/scenarios/tools/gen_catalogue.py --check)
set_tests_properties(catalogue_up_to_date PROPERTIES LABELS testing)

if(TARGET adas-cosim AND TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET driver_fmu AND TARGET vp_fmu
   AND TARGET adas_fmu AND TARGET replay_fmu)
  add_test(NAME adas_cosim_test
           COMMAND ${ADAS_TESTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_adas_cosim_test.py
                   --cosim $<TARGET_FILE:adas-cosim>)
  set_tests_properties(adas_cosim_test PROPERTIES LABELS testing TIMEOUT 600)
  add_test(NAME broken_firmware
           COMMAND ${ADAS_TESTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_broken_firmware.py
                   --cosim $<TARGET_FILE:adas-cosim>)
  set_tests_properties(broken_firmware PROPERTIES LABELS testing TIMEOUT 900 PROCESSORS 2)
  add_test(NAME resim
           COMMAND ${ADAS_TESTING_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_resim.py --cosim $<TARGET_FILE:adas-cosim>)
  set_tests_properties(resim PROPERTIES LABELS testing TIMEOUT 600)
  # The catalogue in CI: its shortest entries, as MiL and SCD, through adas-cosim test (the whole catalogue:
  # `adas-cosim test -j 2`, docs/testing.md).
  add_test(NAME catalogue_short
           COMMAND $<TARGET_FILE:adas-cosim> test ${PROJECT_SOURCE_DIR}/scenarios/catalogue/lane_change
                   ${PROJECT_SOURCE_DIR}/scenarios/catalogue/lane_drift --sc adas,scd -j 2
                   --out ${CMAKE_CURRENT_BINARY_DIR}/catalogue_short)
  set_tests_properties(catalogue_short PROPERTIES LABELS testing TIMEOUT 900 PROCESSORS 2)
endif()
