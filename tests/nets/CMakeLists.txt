# Road networks the project did not draw (issue 22, docs/own-network.md): the OSM and OpenDRIVE inputs of this
# folder import with the product's options and each net has a route for a test drive (build_nets.sh); then one
# command from each map to a drive (test_own_network.py: adas-cosim run --osm/--opendrive/--net, drive_metrics
# --check): the driver alone on every net, and the SCD ECU stack (LKA and ATC on two vECUs) on three of them in the
# suite, on the others in the long set (LABELS long: scripts/test.sh --long).
find_program(ADAS_NETS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT ADAS_NETS_PYTHON3)
  return()
endif()

add_test(NAME nets_import COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_nets.sh ${CMAKE_CURRENT_BINARY_DIR}/nets)
set_tests_properties(nets_import PROPERTIES LABELS nets TIMEOUT 120 ENVIRONMENT SUMO_HOME=/usr/share/sumo)

if(TARGET adas-cosim AND TARGET traffic_fmu AND TARGET vehicle_fmu AND TARGET driver_fmu AND TARGET vp_fmu)
  set(own ${ADAS_NETS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_own_network.py --cosim $<TARGET_FILE:adas-cosim>
          --fmu-dir ${ADAS_FMU_DIR} --firmware-dir ${ADAS_FIRMWARE_DIR})
  foreach(case grid spider random_1 random_2 small_town small_roads motorway foreign_sumocfg)
    add_test(NAME own_network_${case}_driver COMMAND ${own} --case ${case} --sc none)
    set_tests_properties(own_network_${case}_driver PROPERTIES LABELS "nets;e2e" TIMEOUT 300
                         ENVIRONMENT SUMO_HOME=/usr/share/sumo)
  endforeach()
  foreach(case small_town small_roads motorway)
    add_test(NAME own_network_${case}_scd COMMAND ${own} --case ${case} --sc scd)
    set_tests_properties(own_network_${case}_scd PROPERTIES LABELS "nets;e2e" TIMEOUT 600
                         ENVIRONMENT SUMO_HOME=/usr/share/sumo)
  endforeach()
  foreach(case grid spider random_1 random_2)
    add_test(NAME long_own_network_${case}_scd COMMAND ${own} --case ${case} --sc scd)
    set_tests_properties(long_own_network_${case}_scd PROPERTIES LABELS "nets;e2e;long" TIMEOUT 900
                         ENVIRONMENT SUMO_HOME=/usr/share/sumo)
  endforeach()
endif()
