# System configurations SCA–SCD (docs/adas-apps.md, "System configurations"): the adas.dbc codec shared by their
# firmware (host library for the cross-check test, firmware library for the images) and the firmware itself.
add_library(sc_frames STATIC common/sc_frames.c)
target_include_directories(sc_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
set_target_properties(sc_frames PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99)
target_compile_options(sc_frames PRIVATE -Wall -Wextra)

adas_add_firmware_library(sc_frames
  SOURCES common/sc_frames.c
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/common)
set_property(GLOBAL PROPERTY ADAS_FW_INCLUDES_sc_frames ${CMAKE_CURRENT_SOURCE_DIR}/common)

# The OSEK configurations (engineer SCB): SCB one vECU, SCD two vECUs.
add_subdirectory(scb)
add_subdirectory(scd)
