/* Nested interrupts by VIC priority. Trace-port codes: 0x1N enter/0x2N leave of the low-priority handler (timer 0,
 * VIC slot 1), 0x3N/0x4N of the high-priority one (timer 2, slot 0), N = occurrence.
 * Phase 1: the low handler runs long; the high timer fires inside it and must preempt it:
 *          1N, 3N, 4N, 2N.
 * Phase 2: the high handler runs long; the low timer fires inside it and must wait:
 *          3N, 4N, 1N, 2N. */
#include <stdio.h>

#include "bsp/bsp.h"

static volatile unsigned low_n, high_n, phase;
static volatile unsigned log_pos;
static volatile unsigned events[32];

static void record(unsigned code)
{
    sysctrl_trace(code);
    if (log_pos < 32) events[log_pos++] = code;
}

static void busy_us(unsigned us)
{
    const uint64_t end = sysctrl_time_ns() + 1000ull * us;
    while (sysctrl_time_ns() < end) {
    }
}

static void low_handler(void)
{
    timer_clear_irq(0);
    record(0x10 + low_n);
    if (phase == 1) {
        timer_start_oneshot(2, 50); /* the high-priority timer fires 50 µs into this handler */
        busy_us(200);
    }
    record(0x20 + low_n);
    ++low_n;
}

static void high_handler(void)
{
    timer_clear_irq(2);
    record(0x30 + high_n);
    if (phase == 2) {
        timer_start_oneshot(0, 50); /* the low-priority timer fires inside this handler */
        busy_us(200);
    }
    record(0x40 + high_n);
    ++high_n;
}

int main(void)
{
    vic_attach(timer_irq_source(2), 0, high_handler); /* slot 0: highest priority */
    vic_attach(timer_irq_source(0), 1, low_handler);
    irq_enable();

    phase = 1;
    timer_start_oneshot(0, 100);
    while (low_n < 1 || high_n < 1) wfi();

    phase = 2;
    timer_start_oneshot(2, 100);
    while (low_n < 2 || high_n < 2) wfi();

    for (unsigned i = 0; i < log_pos; ++i) printf("%02x%s", events[i], i + 1 < log_pos ? " " : "\n");
    return 0;
}
