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

# The end of the route (docs/traffic.md, "The end of the route"): a drive ends standing before the end of its route,
# whatever --stop says. Short forms in the suite, started a few hundred metres before the end (the city's one off the
# route, straight on to the T junction n10_5 at the map's edge); the long set runs every stock scenario with a vehicle
# for 600 s (LABELS long: scripts/test.sh leaves it out unless --long; ctest -L long runs it alone).
if(TARGET adas-cosim AND TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET driver_fmu AND TARGET vp_fmu
   AND TARGET adas_fmu AND TARGET scripted_driver_fmu AND TARGET scripted_ego_fmu)
  set(route_end ${ADAS_STRESS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_route_end.py --cosim $<TARGET_FILE:adas-cosim>
                --fmu-dir ${ADAS_FMU_DIR} --firmware-dir ${ADAS_FIRMWARE_DIR})
  add_test(NAME route_end_city_short
           COMMAND ${route_end} --scenario city_adas --stop 40 --route-end
                   --param vehicle.start_edge=n8_5-n9_5 --param vehicle.start_pos=150)
  add_test(NAME route_end_country_short
           COMMAND ${route_end} --scenario country_adas --stop 30 --route-end
                   --param vehicle.start_edge=main_e8 --param vehicle.start_pos=600)
  set_tests_properties(route_end_city_short route_end_country_short PROPERTIES LABELS stress TIMEOUT 300)
  foreach(s city_scd country_scd city_sca city_scb city_scc country_sca country_scb country_scc city_adas
            country_adas city_driver vehicle_country)
    add_test(NAME long_${s} COMMAND ${route_end} --scenario ${s} --stop 600 --route-end)
    set_tests_properties(long_${s} PROPERTIES LABELS long TIMEOUT 7200)
  endforeach()
  # may not reach the end of the route within 600 s (not measured): the ego in the congested stress city, the truck
  # (the car arrives at 582 s)
  foreach(s city_stress_scd vehicle_country_truck)
    add_test(NAME long_${s} COMMAND ${route_end} --scenario ${s} --stop 600)
    set_tests_properties(long_${s} PROPERTIES LABELS long TIMEOUT 7200)
  endforeach()
  foreach(s vehicle_acceleration vehicle_acceleration_truck)
    add_test(NAME long_${s} COMMAND ${route_end} --scenario ${s} --stop 600 --flat)
    set_tests_properties(long_${s} PROPERTIES LABELS long TIMEOUT 3600)
  endforeach()
  foreach(s traffic_city traffic_country traffic_city_stress)
    add_test(NAME long_${s} COMMAND ${route_end} --scenario ${s} --stop 600 --vehicle ego)
    set_tests_properties(long_${s} PROPERTIES LABELS long TIMEOUT 7200)
  endforeach()
endif()
