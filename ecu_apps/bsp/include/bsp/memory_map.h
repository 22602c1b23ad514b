/* vECU memory map (docs/vp-memory-map.md): a modified ARM Versatile PB. The VP's C++ copy is
 * vp/include/adas/vp/memory_map.h; tests/vp/test_memory_map.cpp checks that both agree. */
#ifndef BSP_MEMORY_MAP_H
#define BSP_MEMORY_MAP_H

#define RAM_BASE 0x00000000u

#define SYSCTRL_BASE 0x10000000u /* our system controller (Versatile's system-register slot) */
#define CAN0_BASE 0x10010000u    /* our CAN controller (docs/vp-can.md) */
#define VIC_BASE 0x10140000u     /* PL190 vectored interrupt controller */
#define TIMER01_BASE 0x101E2000u /* SP804 dual timer: timers 0 and 1 */
#define TIMER23_BASE 0x101E3000u /* SP804 dual timer: timers 2 and 3 */
#define UART0_BASE 0x101F1000u   /* PL011 UART0 */

/* VIC interrupt sources. */
#define IRQ_TIMER01 4u
#define IRQ_TIMER23 5u
#define IRQ_UART0 12u
#define IRQ_CAN0 24u /* CAN controller */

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

/* CAN controller registers (offsets from CAN0_BASE; docs/vp-can.md). */
#define CAN_ID 0x000u
#define CAN_CTRL 0x004u
#define CAN_STATUS 0x008u
#define CAN_INT_STATUS 0x00Cu
#define CAN_INT_ENABLE 0x010u
#define CAN_INT_CLEAR 0x014u
#define CAN_INT_MASKED 0x018u
#define CAN_TX_COUNT 0x020u
#define CAN_RX_COUNT 0x024u
#define CAN_RX_DROPPED 0x028u
#define CAN_RX_FILTERED 0x02Cu
#define CAN_MB(n) (0x100u + 0x20u * (n)) /* transmit mailbox n (0..2); its registers: */
#define CAN_MB_ID 0x00u
#define CAN_MB_DLC 0x04u
#define CAN_MB_DATA_LO 0x08u
#define CAN_MB_DATA_HI 0x0Cu
#define CAN_MB_CMD 0x10u
#define CAN_MB_STATUS 0x14u
#define CAN_MB_TS_LO 0x18u
#define CAN_MB_TS_HI 0x1Cu
#define CAN_RX_ID 0x200u /* head of the receive FIFO */
#define CAN_RX_DLC 0x204u
#define CAN_RX_DATA_LO 0x208u
#define CAN_RX_DATA_HI 0x20Cu
#define CAN_RX_TS_LO 0x210u
#define CAN_RX_TS_HI 0x214u
#define CAN_RX_POP 0x218u
#define CAN_FILTER(n) (0x300u + 0x10u * (n)) /* acceptance filter n (0..3); its registers: */
#define CAN_FILTER_ID 0x0u
#define CAN_FILTER_MASK 0x4u
#define CAN_FILTER_CTRL 0x8u
#define CAN_ID_VALUE 0x43414E31u /* "CAN1" */
#define CAN_MAILBOXES 3u
#define CAN_RX_FIFO_DEPTH 16u
#define CAN_FILTERS 4u
/* CAN register bits. */
#define CAN_CTRL_ENABLE (1u << 0)
#define CAN_CTRL_LOOPBACK (1u << 1)
#define CAN_STATUS_RX_PENDING (1u << 0)
#define CAN_STATUS_RX_OVERFLOW (1u << 1)
#define CAN_STATUS_TX_BUSY (1u << 2)
#define CAN_STATUS_RX_LEVEL(s) (((s) >> 8) & 0x1Fu)
#define CAN_INT_TX_DONE(n) (1u << (n))
#define CAN_INT_RX_PENDING (1u << 4)
#define CAN_INT_RX_OVERFLOW (1u << 5)
#define CAN_INT_ERROR (1u << 6)
#define CAN_ID_IDE (1u << 31) /* in CAN_MB_ID, CAN_RX_ID, CAN_FILTER_ID/MASK: extended identifier */
#define CAN_ID_RTR (1u << 30) /* remote frame */
#define CAN_CMD_REQUEST (1u << 0)
#define CAN_CMD_ABORT (1u << 1)
#define CAN_MB_PENDING (1u << 0)
#define CAN_MB_DONE (1u << 1)
#define CAN_MB_ABORTED (1u << 2)
#define CAN_MB_ERROR (1u << 3)

#endif
