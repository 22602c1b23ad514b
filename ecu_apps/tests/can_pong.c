/* CAN ping-pong, pong side (with can_ping.c): on every RX interrupt for frame 0x100 answer with 0x200 carrying the
 * bytes inverted (~b). Prints, per request, its bus end time and the time the interrupt saw it; exits after
 * ROUNDS answers have gone out (TX-done interrupt). */
#include <stdio.h>

#include "bsp/bsp.h"

#define ROUNDS 5
static volatile unsigned answered, done;
static uint64_t req_end[ROUNDS], req_seen[ROUNDS];

static void on_can(void)
{
    const uint32_t st = can_irq_status();
    struct can_msg m;
    while (can_receive(&m)) {
        if (m.id != 0x100 || answered >= ROUNDS) continue;
        req_end[answered] = m.time_ns;
        req_seen[answered] = sysctrl_time_ns();
        struct can_msg a = {.id = 0x200, .dlc = m.dlc};
        for (unsigned i = 0; i < m.dlc; ++i) a.data[i] = (uint8_t)~m.data[i];
        can_send(&a);
        ++answered;
    }
    const uint32_t tx = st & (CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
    for (unsigned mb = 0; mb < CAN_MAILBOXES; ++mb)
        if (tx & CAN_INT_TX_DONE(mb)) ++done;
    can_clear_irq(tx);
}

int main(void)
{
    if (can_init(0) != 0) {
        puts("no CAN controller");
        return 1;
    }
    can_set_filter(0, 0x100, 0x7FF, 0); /* only the requests */
    vic_attach(IRQ_CAN0, 0, on_can);
    can_enable_irq(CAN_INT_RX_PENDING | CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
    irq_enable();
    while (done < ROUNDS) wfi();
    for (unsigned r = 0; r < ROUNDS; ++r)
        printf("request %u end %llu seen %llu\n", r, (unsigned long long)req_end[r], (unsigned long long)req_seen[r]);
    printf("tx %u rx %u filtered %u\n", (unsigned)can_tx_count(), (unsigned)can_rx_count(),
           (unsigned)REG32(CAN0_BASE + CAN_RX_FILTERED));
    return 0;
}
