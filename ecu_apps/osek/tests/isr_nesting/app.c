/* TimerLow raises SoftHigh (higher: nests at once) and SoftMid (lower than SoftHigh, higher than TimerLow) from
 * inside SoftHigh: SoftMid waits for SoftHigh's end, then nests into TimerLow. The task TimerLow activates runs
 * after the outermost ISR ends. SuspendOSInterrupts holds back category 2 but not category 1. */
#include "../common/osek_test.h"

static volatile int woken;

ISR(TimerLow)
{
    timer_clear_irq(2);
    log_event("Lin");
    CHECK(ActivateTask(Woken) == E_OK); /* runs after the outermost ISR */
    vic_soft_raise(20);
    log_event("Lout");
}

ISR(SoftHigh)
{
    vic_soft_clear(20);
    log_event("Hin");
    vic_soft_raise(21); /* lower priority: waits */
    log_event("Hout");
}

ISR(SoftMid)
{
    vic_soft_clear(21);
    log_event("M");
}

ISR(Fast)
{
    vic_soft_clear(22);
    log_event("C1");
}

TASK(Woken)
{
    log_event("T");
    woken = 1;
    TerminateTask();
}

TASK(Main)
{
    timer_start_oneshot(2, 50);
    while (!woken) {
    }
    log_event("|");
    SuspendOSInterrupts();
    SuspendOSInterrupts(); /* nested */
    vic_soft_raise(21);
    vic_soft_raise(22); /* category 1 still comes */
    log_event("S");
    ResumeOSInterrupts();
    log_event("S");
    ResumeOSInterrupts(); /* SoftMid now */
    log_event("R");
    SuspendAllInterrupts();
    vic_soft_raise(22);
    log_event("A");
    ResumeAllInterrupts();
    DisableAllInterrupts();
    vic_soft_raise(21);
    log_event("D");
    EnableAllInterrupts();
    finish("isr_nesting", "Lin Hin Hout M Lout T | C1 S S M R A C1 D M ");
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
