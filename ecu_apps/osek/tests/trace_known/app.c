/* Long burns 1.5 ms (75 000 iterations of a 2-instruction loop at 100 MHz = 10 ns per instruction), Short 200 µs
 * (10 000 iterations). Long starts at 1, 11, 21, … ms, Short at 2, 4, 6, … ms with the higher priority: it
 * preempts every job of Long once, so Long's response time is about 1.7 ms while its net execution time stays
 * 1.5 ms. After 100 ms Stop shuts down. tests/osek/test_osek_firmware.cpp runs scripts/task_trace.py on the
 * trace and expects these numbers. */
#include "../common/osek_test.h"

/* 2 instructions per iteration (subs, bne): `n` iterations take 2n cycles. */
static void burn(uint32_t n)
{
    __asm__ volatile("1: subs %0, %0, #1\n\tbne 1b" : "+r"(n)::"cc");
}

TASK(Long)
{
    burn(75000);
    TerminateTask();
}

TASK(Short)
{
    burn(10000);
    TerminateTask();
}

TASK(Stop)
{
    printf("trace_known: passed\n");
    ShutdownOS(E_OK);
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
