/* Waiter (high) waits; Setter (low) sets its events: the waiter preempts at once. An alarm sets an event after
 * 5 ticks of 100 µs. */
#include "../common/osek_test.h"

TASK(Waiter)
{
    EventMaskType ev = 0;
    CHECK(EvA == 0x1u && EvB == 0x10u && EvTick == 0x2u); /* AUTO takes the lowest free bits */
    log_event("W1");
    CHECK(WaitEvent(EvA | EvB) == E_OK);
    CHECK(GetEvent(Waiter, &ev) == E_OK && ev == EvA);
    CHECK(ClearEvent(EvA) == E_OK);
    log_event("W2");
    CHECK(WaitEvent(EvB) == E_OK);
    log_event("W3");
    CHECK(WaitEvent(EvB) == E_OK); /* still set: returns at once */
    CHECK(ClearEvent(EvB) == E_OK);
    CHECK(GetEvent(Waiter, &ev) == E_OK && ev == 0);
    const uint64_t t0 = sysctrl_time_ns();
    CHECK(SetRelAlarm(Wake, 5, 0) == E_OK);
    CHECK(WaitEvent(EvTick) == E_OK);
    const uint64_t waited = sysctrl_time_ns() - t0;
    CHECK(waited > 400000 && waited <= 500000 + 20000); /* 5 ticks of 100 µs, the first one partial */
    log_event("W4");
    finish("events", "W1 S1 W2 S2 W3 S3 W4 ");
}

TASK(Setter)
{
    TaskStateType st;
    CHECK(GetTaskState(Waiter, &st) == E_OK && st == WAITING);
    log_event("S1");
    CHECK(SetEvent(Waiter, EvA) == E_OK); /* preempts */
    log_event("S2");
    CHECK(SetEvent(Waiter, EvB) == E_OK); /* preempts again; the waiter then waits for the alarm */
    log_event("S3");
    TerminateTask();
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
