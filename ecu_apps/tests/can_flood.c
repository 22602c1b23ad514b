/* A babbling CAN node (tests/vp/test_vp_faults.cpp): sends frame 0x001 (the highest priority a standard frame can
 * have after 0x000, 8 bytes: a counter) back to back for ever, refilling whichever mailbox is free, so it wins every
 * arbitration and the bus never idles. Every PRINT_EVERY frames it prints how many it has sent. */
#include <stdio.h>

#include "bsp/bsp.h"

#ifndef PRINT_EVERY
#define PRINT_EVERY 1000u
#endif

int main(void)
{
    if (can_init(0) != 0) {
        puts("no CAN controller");
        return 1;
    }
    for (uint32_t n = 0;; ++n) {
        struct can_msg m = {.id = 0x001, .dlc = 8, .data = {(uint8_t)n, (uint8_t)(n >> 8), (uint8_t)(n >> 16)}};
        while (can_send(&m) < 0) {
        }
        if (n % PRINT_EVERY == 0) printf("can_flood: %u frames queued\n", (unsigned)n);
    }
}
