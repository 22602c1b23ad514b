/* The SP804 counter read right after a wake-up by its interrupt (tests/vp/test_firmware.cpp, issue 20 item 11).
 * Timer 0 runs periodic with LOAD ticks. Each sample reads TimerValue and the low cycle counter in one translation
 * block (one asm statement), so both carry the same simulated time:
 *   start     right after the timer was started;
 *   wfi  <k>  main, IRQs masked in the CPU, at once after WFI returned (woken by the timer's line), round k;
 *   busy <k>  the same round after BUSY loop iterations of 2 instructions;
 *   isr  <k>  the first access of the timer's interrupt handler (IRQs enabled, main in WFI).
 * Prints "<what> <k> value <v> cycles <c>". */
#include <stdio.h>

#include "bsp/bsp.h"

#define LOAD 100000u
#define BUSY 1000u
#define ROUNDS 3u

struct sample {
    uint32_t value, cycles;
};

static struct sample sample_now(void)
{
    struct sample s;
    __asm__ volatile("ldr %0, [%2]\n\tldr %1, [%3]"
                     : "=&r"(s.value), "=&r"(s.cycles)
                     : "r"(TIMER01_BASE + 0x04u), "r"(SYSCTRL_BASE + SYSCTRL_CYCLE_LO)
                     : "memory");
    return s;
}

static void busy(unsigned n) { __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n) : : "cc"); }

static volatile struct sample at_isr[ROUNDS];
static volatile unsigned isr_rounds;

static void on_timer(void)
{
    const struct sample s = sample_now();
    timer_clear_irq(0);
    if (isr_rounds < ROUNDS) at_isr[isr_rounds] = s;
    ++isr_rounds;
}

static void print(const char* what, unsigned k, struct sample s)
{
    printf("%s %u value %lu cycles %lu\n", what, k, (unsigned long)s.value, (unsigned long)s.cycles);
}

int main(void)
{
    /* The VIC passes the line on (the WFI wake-up needs it), the CPU keeps IRQs masked for the first part. */
    vic_attach(timer_irq_source(0), 0, on_timer);
    timer_start_periodic(0, LOAD);
    print("start", 0, sample_now());
    struct sample woke[ROUNDS], after[ROUNDS];
    for (unsigned k = 0; k < ROUNDS; ++k) {
        wfi();
        woke[k] = sample_now();
        busy(BUSY);
        after[k] = sample_now();
        timer_clear_irq(0);
    }
    irq_enable();
    while (isr_rounds < ROUNDS) wfi();
    timer_stop(0);
    for (unsigned k = 0; k < ROUNDS; ++k) {
        print("wfi", k, woke[k]);
        print("busy", k, after[k]);
    }
    for (unsigned k = 0; k < ROUNDS; ++k) print("isr", k, (struct sample){at_isr[k].value, at_isr[k].cycles});
    return 0;
}
