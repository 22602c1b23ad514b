/* CAN acceptance filters and receive-FIFO overflow through the BSP driver. Built twice:
 * - SENDER: sends 40 frames 0x080..0x0A7 (1 data byte = index) back to back through whichever mailbox is free, waits
 *   until all are out and exits.
 * - otherwise (receiver): accepts only even identifiers (filter 0: 0x080 with mask 0x781), does not read the FIFO
 *   until 20 ms, then prints the counters, the overflow flag and the identifiers in the FIFO. */
#include <stdio.h>

#include "bsp/bsp.h"

#define FRAMES 40u

int main(void)
{
    if (can_init(0) != 0) return 1;
#ifdef SENDER
    for (unsigned i = 0; i < FRAMES; ++i) {
        struct can_msg m = {.id = 0x080 + i, .dlc = 1, .data = {(uint8_t)i}};
        while (can_send(&m) < 0) {
        }
    }
    while (REG32(CAN0_BASE + CAN_STATUS) & CAN_STATUS_TX_BUSY) {
    }
    printf("sent %u\n", (unsigned)can_tx_count());
#else
    can_set_filter(0, 0x080, 0x781, 0);
    while (sysctrl_time_ns() < 20000000u) {
    }
    const uint32_t status = REG32(CAN0_BASE + CAN_STATUS);
    printf("rx %u filtered %u dropped %u overflow %u level %u\n", (unsigned)can_rx_count(),
           (unsigned)REG32(CAN0_BASE + CAN_RX_FILTERED), (unsigned)can_rx_dropped(),
           (status & CAN_STATUS_RX_OVERFLOW) ? 1u : 0u, can_rx_level());
    struct can_msg m;
    printf("fifo");
    while (can_receive(&m)) printf(" %03x:%u", (unsigned)m.id, m.data[0]);
    printf("\n");
    can_clear_irq(CAN_INT_RX_OVERFLOW);
    printf("after clear overflow %u\n", (REG32(CAN0_BASE + CAN_STATUS) & CAN_STATUS_RX_OVERFLOW) ? 1u : 0u);
#endif
    return 0;
}
