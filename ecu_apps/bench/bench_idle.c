/* Mostly idle ECU for the "idle regime" benchmark: a 1 ms periodic timer whose handler does a little work (a
 * 10 ms task every 10th tick); main sleeps in WFI. Runs until the benchmark's time limit (never exits). */
#include <stdint.h>

#include "bsp/bsp.h"

static volatile uint32_t ticks, work;

static void on_tick(void)
{
    timer_clear_irq(0);
    ++ticks;
    uint32_t w = work;
    for (int i = 0; i < (ticks % 10 == 0 ? 2000 : 100); ++i) w = w * 33u + (uint32_t)i;
    work = w;
}

int main(void)
{
    timer_start_periodic_irq(0, 1000, 0, on_tick);
    irq_enable();
    for (;;) wfi();
}
