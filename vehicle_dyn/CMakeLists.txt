# vehicle_dyn: the ODE ego vehicle (adas_vehicle), its FIP tool adas-vehicle-tool and FMU vehicle.fmu, the vehicle
# presets, and a scripted lane-following driver FMU for scenarios and tests (docs/vehicle.md).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The presets are copied into the build tree so a build finds them by name without the sources.
set(ADAS_VEHICLE_PRESET_DIR ${PROJECT_BINARY_DIR}/share/adas/vehicles CACHE INTERNAL "vehicle presets in the build tree")
set(vehicle_presets ${CMAKE_CURRENT_SOURCE_DIR}/vehicles/car.json ${CMAKE_CURRENT_SOURCE_DIR}/vehicles/truck.json)
set(preset_copies)
foreach(p IN LISTS vehicle_presets)
  get_filename_component(n ${p} NAME)
  add_custom_command(OUTPUT ${ADAS_VEHICLE_PRESET_DIR}/${n}
    COMMAND ${CMAKE_COMMAND} -E copy ${p} ${ADAS_VEHICLE_PRESET_DIR}/${n}
    DEPENDS ${p} VERBATIM)
  list(APPEND preset_copies ${ADAS_VEHICLE_PRESET_DIR}/${n})
endforeach()
add_custom_target(vehicle_presets ALL DEPENDS ${preset_copies})

# The SUMO network reader (lanes, connections, route checks) without ODE: the driver and the master's scenario
# command use it too.
add_library(adas_road_network STATIC src/road_network.cpp)
target_include_directories(adas_road_network PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adas_road_network PUBLIC adas_core Eigen3::Eigen PRIVATE pugixml::pugixml)

add_library(adas_vehicle STATIC
  src/vehicle_spec.cpp
  src/tyre.cpp
  src/powertrain.cpp
  src/weather.cpp
  src/road_geometry.cpp
  src/lane_sensor.cpp
  src/vehicle_model.cpp
  src/vehicle_simulation.cpp
  src/trajectory.cpp)
target_include_directories(adas_vehicle PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adas_vehicle
  PUBLIC adas_core adas_road_network PkgConfig::ODE Eigen3::Eigen
  PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json)
target_compile_definitions(adas_vehicle PRIVATE
  ADAS_VEHICLE_PRESET_DIR="${ADAS_VEHICLE_PRESET_DIR}"
  ADAS_VEHICLE_SOURCE_PRESET_DIR="${CMAKE_CURRENT_SOURCE_DIR}/vehicles"
  ADAS_SUMO_NET_DIR="${PROJECT_BINARY_DIR}/sumo_nets")
add_dependencies(adas_vehicle vehicle_presets)
install(FILES ${vehicle_presets} DESTINATION share/adas/vehicles)

# The FIP tool and its FMU, once the tool stub library and the packager exist.
if(TARGET adas_fip)
  add_executable(adas-vehicle-tool tool/vehicle_tool.cpp)
  target_link_libraries(adas-vehicle-tool PRIVATE adas_vehicle adas_fip)
  install(TARGETS adas-vehicle-tool RUNTIME DESTINATION bin)
  adas_add_tool_module(adas-vehicle-fip SOURCES tool/vehicle_tool.cpp LIBRARIES adas_vehicle adas_fip)
  if(TARGET fip_adapter AND TARGET fip-package)
    adas_add_tool_fmu(vehicle
      VARIABLES ${CMAKE_CURRENT_SOURCE_DIR}/tool/vehicle.json
      TOOL adas-vehicle-tool
      IN_PROCESS adas-vehicle-fip
      RESOURCES ${vehicle_presets})
  endif()
endif()

# The scripted lane-following driver (native FMU, test support until the driver model exists).
adas_add_fmu(scripted_driver
  MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/test-support/scripted_driver.xml.in
  SOURCES ${PROJECT_SOURCE_DIR}/tests/fmus/fmu_framework.c ${CMAKE_CURRENT_SOURCE_DIR}/test-support/scripted_driver.c
  LIBRARIES Threads::Threads m)
target_include_directories(fmu_scripted_driver PRIVATE ${PROJECT_SOURCE_DIR}/tests/fmus)
