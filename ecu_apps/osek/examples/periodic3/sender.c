/* periodic3's frame source on a second vECU (bare metal): every 2 ms a timer interrupt queues frame 0x300 with a
 * 32-bit sequence number, so the OSEK vECU's CanRx ISR has real CAN traffic to serve. */
#include "bsp/bsp.h"

static uint32_t sequence;

static void on_tick(void)
{
    timer_clear_irq(0);
    struct can_msg m = {.id = 0x300, .dlc = 4};
    m.data[0] = (uint8_t)sequence;
    m.data[1] = (uint8_t)(sequence >> 8);
    m.data[2] = (uint8_t)(sequence >> 16);
    m.data[3] = (uint8_t)(sequence >> 24);
    if (can_send(&m) >= 0) ++sequence;
    can_clear_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
}

int main(void)
{
    if (can_init(0) != 0) return 2;
    timer_start_periodic_irq(0, 2000, 0, on_tick); /* 1 MHz TIMCLK: 2 ms */
    irq_enable();
    for (;;) wfi();
}
