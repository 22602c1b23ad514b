# The mixed-traffic stress report (docs/stress.md): scripts/drive_metrics.py on a synthetic results.csv, and a short
# run of scenarios/city_stress_scd.ssd with the SCD ECU stack at a lower traffic scale (the full run is on demand:
# scripts/stress.sh).
find_program(ADAS_STRESS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ADAS_STRESS_PYTHON3)
  return()
endif()

add_test(NAME drive_metrics COMMAND ${ADAS_STRESS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_drive_metrics.py)
set_tests_properties(drive_metrics PROPERTIES LABELS stress TIMEOUT 60)

if(TARGET adas-cosim AND TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET driver_fmu AND TARGET vp_fmu)
  add_test(NAME city_stress_scd_short
           COMMAND ${ADAS_STRESS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_city_stress_scd.py
                   --cosim $<TARGET_FILE:adas-cosim> --fmu-dir ${ADAS_FMU_DIR} --firmware-dir ${ADAS_FIRMWARE_DIR}
                   --stop 8 --scale 0.3)
  set_tests_properties(city_stress_scd_short PROPERTIES LABELS stress TIMEOUT 120)
endif()
