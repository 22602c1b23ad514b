# SUMO networks (docs/sumo-nets.md): plain-XML sources → netconvert → build/sumo_nets/<net>/, with the demand and
# the ego path generated from the built net. Target `sumo_nets` builds all of them; `sumo_nets_pictures` re-renders
# docs/img/<net>.png (needs python3-matplotlib).
find_package(SUMO CONFIG REQUIRED)
get_filename_component(ADAS_SUMO_HOME "${SUMO_DIR}/.." ABSOLUTE)
find_program(ADAS_NETCONVERT netconvert HINTS ${ADAS_SUMO_HOME}/bin REQUIRED)
# Debian's interpreter, not whatever python3 comes first on PATH: the scripts use only its standard library
# (render_net.py also matplotlib from python3-matplotlib).
find_program(ADAS_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)

set(nets_out ${CMAKE_CURRENT_BINARY_DIR})
set(tools ${CMAKE_CURRENT_SOURCE_DIR}/tools)
# netconvert and SUMO validate against the schemas of SUMO_HOME; without it they try the web and fail offline.
set(sumo_env ${CMAKE_COMMAND} -E env SUMO_HOME=${ADAS_SUMO_HOME})

# Demand per network: population at the stress level (SUMO --scale 0.1 = normal), route length, expected mean speed
# and the mix of vehicle types (gen_demand.py).
set(city_demand --population 5000 --routes 400 --route-length 6000 --speed 7
    --mix car=0.78,truck=0.05,bus=0.03,motorcycle=0.08,bicycle=0.06 --seed 1)
set(country_demand --population 500 --routes 60 --route-length 20000 --speed 18
    --mix car=0.82,truck=0.08,bus=0.02,motorcycle=0.05,bicycle=0.03 --seed 1)

set(all_outputs)
foreach(net city country)
  set(src ${CMAKE_CURRENT_SOURCE_DIR}/${net})
  set(out ${nets_out}/${net})
  file(GLOB plain CONFIGURE_DEPENDS ${src}/${net}.*.xml)
  add_custom_command(OUTPUT ${out}/${net}.net.xml
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}
    COMMAND ${sumo_env} ${ADAS_NETCONVERT} -c ${src}/${net}.netccfg -o ${out}/${net}.net.xml --no-warnings
    DEPENDS ${src}/${net}.netccfg ${plain}
    COMMENT "netconvert: ${net}.net.xml" VERBATIM)

  set(copies)
  foreach(f ${net}.sumocfg ${net}.poly.xml ${net}.ego.rou.xml)
    add_custom_command(OUTPUT ${out}/${f}
      COMMAND ${CMAKE_COMMAND} -E copy ${src}/${f} ${out}/${f}
      DEPENDS ${src}/${f} VERBATIM)
    list(APPEND copies ${out}/${f})
  endforeach()
  add_custom_command(OUTPUT ${out}/vtypes.add.xml
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/common/vtypes.add.xml ${out}/vtypes.add.xml
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/vtypes.add.xml VERBATIM)
  list(APPEND copies ${out}/vtypes.add.xml)

  add_custom_command(OUTPUT ${out}/${net}.rou.xml
    COMMAND ${ADAS_SYSTEM_PYTHON} ${tools}/gen_demand.py ${out}/${net}.net.xml ${out}/${net}.rou.xml
            --vtypes ${CMAKE_CURRENT_SOURCE_DIR}/common/vtypes.add.xml ${${net}_demand}
    DEPENDS ${tools}/gen_demand.py ${out}/${net}.net.xml ${CMAKE_CURRENT_SOURCE_DIR}/common/vtypes.add.xml
    COMMENT "demand: ${net}.rou.xml" VERBATIM)
  add_custom_command(OUTPUT ${out}/${net}.ego_path.csv
    COMMAND ${ADAS_SYSTEM_PYTHON} ${tools}/gen_ego_path.py ${out}/${net}.net.xml ${src}/${net}.ego.rou.xml
            ${out}/${net}.ego_path.csv
    DEPENDS ${tools}/gen_ego_path.py ${out}/${net}.net.xml ${src}/${net}.ego.rou.xml
    COMMENT "ego path: ${net}.ego_path.csv" VERBATIM)

  set(${net}_outputs ${out}/${net}.net.xml ${out}/${net}.rou.xml ${out}/${net}.ego_path.csv ${copies})
  add_custom_target(sumo_net_${net} DEPENDS ${${net}_outputs})
  list(APPEND all_outputs ${${net}_outputs})
endforeach()
add_custom_target(sumo_nets ALL DEPENDS ${all_outputs})
# The files other folders package or read (traffic/ bundles them into traffic.fmu's resources).
set_property(GLOBAL PROPERTY ADAS_SUMO_NET_FILES ${all_outputs})

# Pictures for docs/sumo-nets.md, written into the source tree on demand.
set(img ${PROJECT_SOURCE_DIR}/docs/img)
add_custom_target(sumo_nets_pictures
  COMMAND ${CMAKE_COMMAND} -E make_directory ${img}
  COMMAND ${ADAS_SYSTEM_PYTHON} ${tools}/render_net.py ${nets_out}/city/city.net.xml ${img}/city.png
          --poly ${nets_out}/city/city.poly.xml --route ${nets_out}/city/city.ego.rou.xml
          --title "city: 10 x 10 blocks of 200 m"
  COMMAND ${ADAS_SYSTEM_PYTHON} ${tools}/render_net.py ${nets_out}/country/country.net.xml ${img}/country.png
          --poly ${nets_out}/country/country.poly.xml --route ${nets_out}/country/country.ego.rou.xml
          --title "country: 5.8 km road through a village"
  COMMAND ${ADAS_SYSTEM_PYTHON} ${tools}/render_net.py ${nets_out}/country/country.net.xml ${img}/country_village.png
          --poly ${nets_out}/country/country.poly.xml --route ${nets_out}/country/country.ego.rou.xml
          --bbox 2650,-350,3450,550 --size 7 --title "country: the village"
  DEPENDS sumo_nets
  COMMENT "Rendering docs/img/city.png, country.png, country_village.png" VERBATIM)
