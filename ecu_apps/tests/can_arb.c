/* CAN arbitration between vECUs: at 500 us (timer 0 one-shot) send frame MY_ID; with BLOCKER, first send a long
 * frame 0x300 at 450 us so that the bus is busy when both vECUs request and they meet in arbitration at its end.
 * Waits for the TX-done interrupt of its MY_ID frame, prints that frame's end time and exits. */
#include <stdio.h>

#include "bsp/bsp.h"

#ifndef MY_ID
#define MY_ID 0x120
#endif
static volatile int my_mb = -1, tx_done;
static volatile uint64_t done_ns;

static void on_timer(void)
{
    timer_clear_irq(0);
    struct can_msg m = {.id = MY_ID, .dlc = 2, .data = {0xAB, 0xCD}};
    my_mb = can_send(&m);
}

static void on_can(void)
{
    const uint32_t st = can_irq_status();
    for (int mb = 0; mb < (int)CAN_MAILBOXES; ++mb)
        if ((st & CAN_INT_TX_DONE(mb)) && mb == my_mb) {
            done_ns = (uint64_t)REG32(CAN0_BASE + CAN_MB(mb) + CAN_MB_TS_LO) |
                      ((uint64_t)REG32(CAN0_BASE + CAN_MB(mb) + CAN_MB_TS_HI) << 32);
            tx_done = 1;
        }
    can_clear_irq(st & 0x7u);
}

int main(void)
{
    can_init(0);
    vic_attach(IRQ_CAN0, 0, on_can);
    vic_attach(timer_irq_source(0), 1, on_timer);
    can_enable_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
    timer_start_oneshot(0, 500u - (unsigned)(sysctrl_time_ns() / 1000u)); /* ticks of 1 us */
    irq_enable();
#ifdef BLOCKER
    while (sysctrl_time_ns() < 450000u) {
    }
    struct can_msg b = {.id = 0x300, .dlc = 8, .data = {0, 0, 0, 0, 0, 0, 0, 0}};
    can_send(&b);
#endif
    while (!tx_done) wfi();
    printf("id %x done %llu\n", MY_ID, (unsigned long long)done_ns);
    return 0;
}
