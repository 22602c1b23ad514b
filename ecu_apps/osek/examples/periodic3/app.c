/* Three periodic tasks and a CAN receive ISR (app.oil). The work is a known number of loop iterations (10
 * instructions each: 100 ns at 100 MHz) so that the trace shows known execution times; `frames` counts the frames
 * the ISR took from the CAN controller (sent every 2 ms by sender.c on a second vECU, platform.json). Runs until
 * the VP stops it (vp-run --time 10s). */
#include <stdio.h>

#include "bsp/bsp.h"
#include "os.h"

static volatile uint32_t fast_jobs, medium_jobs, slow_jobs, frames;

/* Busy for `us` microseconds: 10 iterations of 10 instructions each. A long loop body keeps the VP's cost per
 * translated block low (a 2-instruction loop would be dominated by it). */
static void burn_us(uint32_t us)
{
    uint32_t n = 10u * us, scratch = 0;
    __asm__ volatile("1: add %1, %1, #1\n\tadd %1, %1, #1\n\tadd %1, %1, #1\n\tadd %1, %1, #1\n\t"
                     "add %1, %1, #1\n\tadd %1, %1, #1\n\tadd %1, %1, #1\n\tadd %1, %1, #1\n\t"
                     "subs %0, %0, #1\n\tbne 1b"
                     : "+r"(n), "+r"(scratch)::"cc");
}

void StartupHook(void)
{
    printf("periodic3: three tasks at 1 ms, CAN receive ISR\n");
    if (can_init(0) != 0) ShutdownOS(E_OS_STATE); /* no CAN controller */
    can_enable_irq(CAN_INT_RX_PENDING);
}

/* The receive ISR (category 2, VIC source 24): empties the receive FIFO, which acknowledges the interrupt. */
ISR(CanRx)
{
    struct can_msg m;
    while (can_receive(&m)) ++frames;
    burn_us(5);
}

TASK(Fast)
{
    burn_us(20);
    ++fast_jobs;
    TerminateTask();
}

TASK(Medium)
{
    burn_us(50);
    ++medium_jobs;
    TerminateTask();
}

TASK(Slow)
{
    burn_us(300);
    if (++slow_jobs % 1000 == 0) printf("periodic3: %lu s, %lu frames\n", (unsigned long)(slow_jobs / 1000), (unsigned long)frames);
    TerminateTask();
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
