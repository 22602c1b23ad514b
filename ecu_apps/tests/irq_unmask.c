/* A pending interrupt that becomes deliverable while IRQs are masked (the end of a nested handler lowers the VIC
 * priority) is taken as soon as the exception return unmasks them, not at some later budget end. The low handler
 * (timer 2, slot 3) raises soft interrupt 20 (slot 0), whose handler raises 21 (slot 2, below 20, above the low
 * handler): 21 must run after 20 ends and before the low handler continues. Trace: 1 low in, 2 20 in, 3 20 out,
 * 4 21, 5 low out. */
#include <stdio.h>

#include "bsp/bsp.h"

static volatile unsigned done;

static void soft21(void)
{
    vic_soft_clear(21);
    sysctrl_trace(4);
}

static void soft20(void)
{
    vic_soft_clear(20);
    sysctrl_trace(2);
    vic_soft_raise(21);
    sysctrl_trace(3);
}

static void low(void)
{
    timer_clear_irq(2);
    sysctrl_trace(1);
    vic_soft_raise(20);
    sysctrl_trace(5);
    done = 1;
}

int main(void)
{
    vic_attach(20, 0, soft20);
    vic_attach(21, 2, soft21);
    vic_attach(timer_irq_source(2), 3, low);
    irq_enable();
    timer_start_oneshot(2, 50);
    while (!done) wfi();
    printf("irq_unmask: done\n");
    return 0;
}
