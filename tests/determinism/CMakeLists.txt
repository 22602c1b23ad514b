# Determinism of the default scenario (docs/failure.md): scenarios/city_scd.ssd for 5 s with 1 master and 1 VP
# thread, then twice with 2 and 2, gives byte-identical results.csv, CAN trace, drive log and task traces (≈ 15 s of
# CPU in all; the time-out leaves room for a loaded machine). The full 60 s and all five combinations:
# scripts/determinism.sh.
find_program(ADAS_DETERMINISM_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ADAS_DETERMINISM_PYTHON3)
  return()
endif()
if(TARGET adas-cosim AND TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET driver_fmu AND TARGET vp_fmu)
  add_test(NAME determinism_city_scd
           COMMAND ${ADAS_DETERMINISM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_determinism.py
                   --cosim $<TARGET_FILE:adas-cosim> --fmu-dir ${ADAS_FMU_DIR} --firmware-dir ${ADAS_FIRMWARE_DIR}
                   --stop 5 --runs 1x1,2x2,2x2)
  set_tests_properties(determinism_city_scd PROPERTIES LABELS determinism TIMEOUT 240)
endif()
