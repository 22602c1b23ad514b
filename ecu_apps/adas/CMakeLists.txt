# The ADAS functions (docs/adas-apps.md): LKA and ATC as portable C, compiled three ways — a host library for the
# unit tests and the native `adas` FMU (model in the loop), and a firmware library for the vECU images.
add_library(adas_apps STATIC src/lka.c src/atc.c)
target_include_directories(adas_apps PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(adas_apps PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99)
target_compile_options(adas_apps PRIVATE -Wall -Wextra)

adas_add_fmu(adas
  MODEL_DESCRIPTION ${CMAKE_CURRENT_SOURCE_DIR}/fmu/adas.xml.in
  SOURCES ${PROJECT_SOURCE_DIR}/tests/fmus/fmu_framework.c ${CMAKE_CURRENT_SOURCE_DIR}/fmu/adas_fmu.c
  LIBRARIES adas_apps Threads::Threads)
target_include_directories(fmu_adas PRIVATE ${PROJECT_SOURCE_DIR}/tests/fmus)

adas_add_firmware_library(adas_apps
  SOURCES src/lka.c src/atc.c
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_property(GLOBAL PROPERTY ADAS_FW_INCLUDES_adas_apps ${CMAKE_CURRENT_SOURCE_DIR}/include)
