/* A non-preemptive task keeps the CPU until Schedule() or its end; then the highest ready task runs. ChainTask
 * ends the caller and activates its successor (also itself). */
#include "../common/osek_test.h"

static unsigned chain_b_runs;

TASK(Non)
{
    log_event("N1");
    CHECK(ActivateTask(Mid) == E_OK);
    CHECK(ActivateTask(High) == E_OK); /* neither preempts a non-preemptive task */
    log_event("N2");
    CHECK(Schedule() == E_OK); /* High, then Mid run here */
    log_event("N3");
    CHECK(ActivateTask(ChainA) == E_OK);
    log_event("N4");
    TerminateTask(); /* ChainA runs after the end */
}

TASK(High)
{
    log_event("H");
    TerminateTask();
}

TASK(Mid)
{
    log_event("M");
    TerminateTask();
}

TASK(ChainA)
{
    log_event("A");
    ChainTask(ChainB);
    log_event("WRONG-after-chain");
}

TASK(ChainB)
{
    char text[8];
    snprintf(text, sizeof text, "B%u", ++chain_b_runs);
    log_event(text);
    if (chain_b_runs < 3) ChainTask(ChainB); /* chaining itself: a new activation */
    ChainTask(Done);
}

TASK(Done) { finish("nonpreempt", "N1 N2 H M N3 N4 A B1 B2 B3 "); }

int main(void) { StartOS(OSDEFAULTAPPMODE); }
