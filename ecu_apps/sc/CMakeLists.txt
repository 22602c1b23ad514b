# System configurations SCA–SCD (docs/adas-apps.md, "System configurations"): the adas.dbc codec shared by their
# firmware (host library for the cross-check test, firmware library for the images) and the firmware itself.
add_library(sc_frames STATIC common/sc_frames.c)
target_include_directories(sc_frames PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
set_target_properties(sc_frames PROPERTIES POSITION_INDEPENDENT_CODE ON C_STANDARD 99)
target_compile_options(sc_frames PRIVATE -Wall -Wextra)

adas_add_firmware_library(sc_frames
  SOURCES common/sc_frames.c common/sc_cal_lka.c common/sc_cal_atc.c
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/common ${PROJECT_SOURCE_DIR}/ecu_apps/adas/include)
set_property(GLOBAL PROPERTY ADAS_FW_INCLUDES_sc_frames ${CMAKE_CURRENT_SOURCE_DIR}/common)

# SCA: LKA and ATC bare metal on one vECU; SCC: ATC on ecu1, LKA on ecu2 (platform files sca/, scc/).
adas_add_firmware(sc_sca SOURCES sca/sca.c LIBRARIES bsp adas_apps sc_frames)
adas_add_firmware(sc_scc_atc SOURCES scc/scc.c LIBRARIES bsp adas_apps sc_frames DEFINES ROLE_ATC=1)
adas_add_firmware(sc_scc_lka SOURCES scc/scc.c LIBRARIES bsp adas_apps sc_frames DEFINES ROLE_LKA=1)

# SCB: LKA and ATC as OSEK tasks on one vECU; SCD: ATC on ecu1, LKA on ecu2, as OSEK tasks (scb/, scd/).
add_subdirectory(scb)
add_subdirectory(scd)
