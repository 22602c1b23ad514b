# The SUMO traffic tool (docs/traffic.md):
#   adas_traffic        library: SUMO behind sumo_api (libsumo and libtraci), the ego coupling (traffic_simulation)
#   adas-traffic-tool   the FIP tool executable (when the FIP stub library adas_fip exists)
#   traffic.fmu         its tool FMU through the generic adapter, with both networks in resources/
#   scripted_ego.fmu    a native FMU that drives the ego along a lane-centre path (scenarios/traffic_*.ssd)
#   adas_ego_script     its driving logic as a library (tested in tests/traffic)
find_package(SUMO CONFIG REQUIRED)
get_filename_component(ADAS_SUMO_HOME "${SUMO_DIR}/.." ABSOLUTE)
set(ADAS_SUMO_NETS_DIR ${PROJECT_BINARY_DIR}/sumo_nets)

# The .sumocfg reader without SUMO: the master's scenario command reads configurations too.
add_library(adas_sumo_config STATIC src/sumo_config.cpp)
target_include_directories(adas_sumo_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adas_sumo_config PUBLIC adas_core PRIVATE pugixml::pugixml)

add_library(adas_traffic STATIC
  src/sumo_api.cpp
  src/libsumo_api.cpp
  src/libtraci_api.cpp
  src/traffic_simulation.cpp)
target_include_directories(adas_traffic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# libsumocpp and libtracicpp export the same libsumo:: data types and tcpip:: helpers, built from the same sources
# of one SUMO release, and their APIs in different namespaces (libsumo:: / libtraci::): both link into one binary.
target_link_libraries(adas_traffic PUBLIC adas_core adas_sumo_config SUMO::libsumocpp SUMO::libtracicpp PRIVATE adas_road_network pugixml::pugixml)
target_compile_definitions(adas_traffic PUBLIC ADAS_SUMO_HOME="${ADAS_SUMO_HOME}"
  ADAS_SUMO_NETS_DIR="${ADAS_SUMO_NETS_DIR}")

if(TARGET adas_fip)
  add_executable(adas-traffic-tool tool/traffic_tool.cpp)
  target_link_libraries(adas-traffic-tool PRIVATE adas_traffic adas_fip)
  adas_use_allocator(adas-traffic-tool)
  adas_add_tool_module(adas-traffic-fip SOURCES tool/traffic_tool.cpp LIBRARIES adas_traffic adas_fip)
endif()

# The tool FMU, with the built networks as resources (flat: <net>.sumocfg finds its files next to it).
if(TARGET adas-traffic-tool AND TARGET fip_adapter AND TARGET fip-package)
  set(net_files)
  foreach(net city country)
    foreach(f ${net}.sumocfg ${net}.net.xml ${net}.rou.xml ${net}.ego.rou.xml ${net}.poly.xml)
      list(APPEND net_files ${ADAS_SUMO_NETS_DIR}/${net}/${f})
    endforeach()
  endforeach()
  list(APPEND net_files ${ADAS_SUMO_NETS_DIR}/city/vtypes.add.xml)
  adas_add_tool_fmu(traffic VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/tool/traffic.json TOOL adas-traffic-tool
    IN_PROCESS adas-traffic-fip RESOURCES ${net_files})
  add_dependencies(traffic_fmu sumo_nets)
endif()

# scripted_ego: a self-contained native FMU (scripted_ego.cpp) around ego_script, with the ego paths of both
# networks in resources/.
add_library(adas_ego_script STATIC scripted_ego/ego_script.cpp)
target_include_directories(adas_ego_script PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/scripted_ego)
target_link_libraries(adas_ego_script PUBLIC adas_core)
adas_add_fmu(scripted_ego
  MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/scripted_ego/scripted_ego.xml.in
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/scripted_ego/scripted_ego.cpp
  LIBRARIES adas_ego_script
  RESOURCES ${ADAS_SUMO_NETS_DIR}/city/city.ego_path.csv ${ADAS_SUMO_NETS_DIR}/country/country.ego_path.csv)
# The network files are generated in sumo_nets/ (configured after this folder; dependencies resolve at generation).
add_dependencies(scripted_ego_fmu sumo_nets)
