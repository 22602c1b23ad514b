# driver/: the driver model library (adas_driver: model, route path, manoeuvre files, drive logs) and its native FMU
# driver.fmu with drive record/replay (docs/driver.md). The route mode reads SUMO nets with adas_road_network.
add_library(adas_driver STATIC src/driver_model.cpp src/route_path.cpp src/manoeuvre.cpp src/drive_log.cpp)
target_include_directories(adas_driver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adas_driver PUBLIC adas_core adas_road_network)

adas_add_fmu(driver
  MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/fmu/driver.xml.in
  SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmu/driver_fmu.cpp
  LIBRARIES adas_driver m
  COMPILE_DEFINITIONS DRIVER_VERSION="${PROJECT_VERSION}")
