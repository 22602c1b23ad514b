/* vECU memory map (docs/vp-memory-map.md): a modified ARM Versatile PB. The VP's C++ copy is
 * vp/include/adas/vp/memory_map.h; tests/vp/test_memory_map.cpp checks that both agree. */
#ifndef BSP_MEMORY_MAP_H
#define BSP_MEMORY_MAP_H

#define RAM_BASE 0x00000000u

#define SYSCTRL_BASE 0x10000000u /* our system controller (Versatile's system-register slot) */
#define CAN0_BASE 0x10010000u    /* reserved: CAN controller (later issue) */
#define VIC_BASE 0x10140000u     /* PL190 vectored interrupt controller */
#define TIMER01_BASE 0x101E2000u /* SP804 dual timer: timers 0 and 1 */
#define TIMER23_BASE 0x101E3000u /* SP804 dual timer: timers 2 and 3 */
#define UART0_BASE 0x101F1000u   /* PL011 UART0 */

/* VIC interrupt sources. */
#define IRQ_TIMER01 4u
#define IRQ_TIMER23 5u
#define IRQ_UART0 12u
#define IRQ_CAN0 24u /* reserved */

/* SP804 reference clock on the Versatile PB: 1 MHz, one tick per microsecond. */
#define TIMCLK_HZ 1000000u

/* System controller registers (offsets). */
#define SYSCTRL_ID 0x00u
#define SYSCTRL_VERSION 0x04u
#define SYSCTRL_EXIT 0x08u
#define SYSCTRL_CYCLE_LO 0x0Cu
#define SYSCTRL_CYCLE_HI 0x10u
#define SYSCTRL_TIME_LO 0x14u
#define SYSCTRL_TIME_HI 0x18u
#define SYSCTRL_TRACE 0x1Cu
#define SYSCTRL_CLOCK_HZ 0x20u
#define SYSCTRL_RAM_SIZE 0x24u
#define SYSCTRL_SCRATCH 0x28u
#define SYSCTRL_ID_VALUE 0x41444153u /* "ADAS" */

#endif
