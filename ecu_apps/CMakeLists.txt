# ARM firmware for the vECUs: the BSP library, test firmware (tests/vp) and benchmark firmware (bench/vp).
# Everything lands in build/firmware/ (cmake/adas_firmware.cmake).
include(adas_firmware)

set(BSP_DIR ${CMAKE_CURRENT_SOURCE_DIR}/bsp)
set_property(GLOBAL PROPERTY ADAS_FW_DEFAULT_LINKER_SCRIPT ${BSP_DIR}/link/vecu.ld)
set_property(GLOBAL PROPERTY ADAS_FW_INCLUDES_bsp ${BSP_DIR}/include)

adas_add_firmware_library(bsp
  SOURCES bsp/src/vectors.S bsp/src/board.c bsp/src/drivers.c bsp/src/syscalls.c bsp/src/can.c
  INCLUDES ${BSP_DIR}/include)

add_subdirectory(adas)
add_subdirectory(tests)
add_subdirectory(bench)
add_subdirectory(osek)
add_subdirectory(sc) # after osek: SCB/SCD use adas_add_osek_firmware()
