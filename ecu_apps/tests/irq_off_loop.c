/* A hung ECU (tests/vp/test_vp_faults.cpp): a 1 ms periodic timer interrupt counts ticks; after 5 ticks main masks
 * interrupts and never returns. MODE 1 spins in a busy loop (the vECU burns its whole budget: simulated time still
 * advances, 1 instruction = 1 cycle); MODE 2 sleeps in WFI with interrupts masked (the pending timer interrupt wakes
 * the core, which finds nothing to do and sleeps again). Either way no tick is counted after the mask, and the VP
 * must run on to its time limit instead of hanging. */
#include <stdio.h>

#include "bsp/bsp.h"

#ifndef MODE
#define MODE 1
#endif

static volatile unsigned ticks;
static void on_tick(void)
{
    timer_clear_irq(1);
    ++ticks;
}

int main(void)
{
    timer_start_periodic_irq(1, 1000, 0, on_tick); /* 1 ms */
    irq_enable();
    while (ticks < 5) wfi();
    printf("irq_off_loop: %u ticks, masking interrupts for good (mode %d)\n", ticks, MODE);
    irq_disable();
    for (;;) {
#if MODE == 2
        wfi();
#endif
        if (ticks != 5) printf("irq_off_loop: a tick with interrupts masked\n");
    }
}
