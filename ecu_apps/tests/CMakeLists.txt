# Test firmware (tests/vp). Bare assembly programs use bare.ld; the rest link the BSP.
set(bare_ld ${CMAKE_CURRENT_SOURCE_DIR}/bare.ld)
adas_add_firmware(exit42 SOURCES exit42.S LINKER_SCRIPT ${bare_ld} LINK_OPTIONS -nostdlib)
adas_add_firmware(count_loop SOURCES count_loop.S LINKER_SCRIPT ${bare_ld} LINK_OPTIONS -nostdlib)
foreach(fw int_arith vfp_arith newlib_io timer_irq timer_wake nested_irq irq_unmask wfi_idle hello)
  adas_add_firmware(${fw} SOURCES ${fw}.c LIBRARIES bsp)
endforeach()
adas_add_firmware(fault_data SOURCES fault.c LIBRARIES bsp DEFINES FAULT_KIND=1)
adas_add_firmware(fault_undef SOURCES fault.c LIBRARIES bsp DEFINES FAULT_KIND=2)
adas_add_firmware(fault_prefetch SOURCES fault.c LIBRARIES bsp DEFINES FAULT_KIND=3)
adas_add_firmware(fault_rom SOURCES fault.c LIBRARIES bsp DEFINES FAULT_KIND=4)
# Fault injection (tests/vp/test_vp_faults.cpp): a data abort 20 ms into the run, a hung ECU with interrupts
# masked (busy loop, WFI), a babbling CAN node.
adas_add_firmware(fault_late SOURCES fault.c LIBRARIES bsp DEFINES FAULT_KIND=1 FAULT_AFTER_NS=20000000)
adas_add_firmware(irq_off_spin SOURCES irq_off_loop.c LIBRARIES bsp DEFINES MODE=1)
adas_add_firmware(irq_off_wfi SOURCES irq_off_loop.c LIBRARIES bsp DEFINES MODE=2)
adas_add_firmware(can_flood SOURCES can_flood.c LIBRARIES bsp)
# -Og: variables stay visible to gdb.
adas_add_firmware(gdb_target SOURCES gdb_target.c LIBRARIES bsp OPTIONS -Og)
# CAN (tests/vp/test_can.cpp): ping-pong between two vECUs, arbitration between two vECUs.
adas_add_firmware(can_ping SOURCES can_ping.c LIBRARIES bsp)
adas_add_firmware(can_pong SOURCES can_pong.c LIBRARIES bsp)
adas_add_firmware(can_arb_high SOURCES can_arb.c LIBRARIES bsp DEFINES MY_ID=0x120 BLOCKER=1)
adas_add_firmware(can_arb_low SOURCES can_arb.c LIBRARIES bsp DEFINES MY_ID=0x110)
adas_add_firmware(can_burst_tx SOURCES can_burst.c LIBRARIES bsp DEFINES SENDER=1)
adas_add_firmware(can_burst_rx SOURCES can_burst.c LIBRARIES bsp)
# Residual-bus echo (tests/vp/test_vp_fmu.cpp): answers vp.fmu's adas.dbc frames with a known function.
adas_add_firmware(can_echo_lka SOURCES can_echo.c LIBRARIES bsp DEFINES ROLE_LKA=1)
adas_add_firmware(can_echo_atc SOURCES can_echo.c LIBRARIES bsp DEFINES ROLE_ATC=1)
