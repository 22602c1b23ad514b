/* A mostly idle ECU: a 10 ms periodic timer, main sleeps in WFI between ticks; exits after 100 ticks (1 s of
 * simulated time). On the VP the idle time is skipped, so this runs far faster than real time. */
#include <stdio.h>

#include "bsp/bsp.h"

static volatile unsigned ticks;
static void on_tick(void)
{
    timer_clear_irq(1);
    ++ticks;
}

int main(void)
{
    timer_start_periodic_irq(1, 10000, 0, on_tick); /* 10 ms */
    irq_enable();
    while (ticks < 100) wfi();
    printf("wfi_idle: %u ticks\n", ticks);
    return 0;
}
