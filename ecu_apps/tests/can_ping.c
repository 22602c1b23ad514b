/* CAN ping-pong, ping side (with can_pong.c on a second vECU): ROUNDS times, send frame 0x100 with 8 bytes
 * (round number, then 1..7) and sleep until the answer 0x200 arrives (RX interrupt). Prints, per round, the time
 * the request was queued, the reply's bus end time, the time the RX interrupt saw it and the reply's bytes. */
#include <stdio.h>

#include "bsp/bsp.h"

#define ROUNDS 5
static volatile int got;
static struct can_msg reply;
static volatile uint64_t seen_ns;

static void on_can(void)
{
    struct can_msg m;
    while (can_receive(&m)) {
        if (m.id != 0x200) continue;
        reply = m;
        seen_ns = sysctrl_time_ns();
        got = 1;
    }
    can_clear_irq(CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
}

int main(void)
{
    if (can_init(0) != 0) {
        puts("no CAN controller");
        return 1;
    }
    vic_attach(IRQ_CAN0, 0, on_can);
    can_enable_irq(CAN_INT_RX_PENDING);
    irq_enable();
    for (unsigned r = 0; r < ROUNDS; ++r) {
        struct can_msg m = {.id = 0x100, .dlc = 8, .data = {(uint8_t)r, 1, 2, 3, 4, 5, 6, 7}};
        got = 0;
        const uint64_t sent = sysctrl_time_ns();
        if (can_send(&m) < 0) {
            puts("no free mailbox");
            return 2;
        }
        while (!got) wfi();
        printf("round %u sent %llu reply_end %llu seen %llu data", r, (unsigned long long)sent,
               (unsigned long long)reply.time_ns, (unsigned long long)seen_ns);
        for (unsigned i = 0; i < reply.dlc; ++i) printf(" %02x", reply.data[i]);
        printf("\n");
    }
    printf("tx %u rx %u\n", (unsigned)can_tx_count(), (unsigned)can_rx_count());
    return 0;
}
