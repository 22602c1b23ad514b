/* Timer IRQs at the right simulated times: timer 0 interrupts every 1000 ticks (1 ms). The handler records the
 * simulated time on the trace port and in an array; after 10 interrupts main prints the times and exits. */
#include <inttypes.h>
#include <stdio.h>

#include "bsp/bsp.h"

#define TICKS 10
static volatile unsigned ticks;
static volatile uint64_t at_ns[TICKS];

static void on_timer(void)
{
    timer_clear_irq(0);
    if (ticks < TICKS) at_ns[ticks] = sysctrl_time_ns();
    sysctrl_trace(0x100u + ticks);
    ++ticks;
}

int main(void)
{
    vic_attach(timer_irq_source(0), 0, on_timer);
    const uint64_t start = sysctrl_time_ns();
    timer_start_periodic(0, 1000); /* 1 ms */
    irq_enable();
    while (ticks < TICKS) wfi();
    timer_stop(0);
    printf("started at %llu ns\n", (unsigned long long)start);
    for (unsigned i = 0; i < TICKS; ++i) printf("tick %u at %llu ns\n", i, (unsigned long long)at_ns[i]);
    return 0;
}
