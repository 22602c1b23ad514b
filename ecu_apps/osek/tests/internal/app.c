/* Internal resources (OSEK OS 2.2.3, 8.6): a task of the group Group runs at the group's ceiling from its start,
 * so the others (and X, of a priority below the ceiling) wait until it terminates, chains, calls Schedule or
 * waits; Out, above the ceiling, preempts. GetResource/ReleaseResource refuse an internal resource (E_OS_ID). */
#include "../common/osek_test.h"

static int phase = 1;

TASK(A)
{
    log_event("A1");
    CHECK(ActivateTask(B) == E_OK);
    CHECK(ActivateTask(X) == E_OK);
    CHECK(ActivateTask(C) == E_OK);
    log_event("A2"); /* none of them preempted */
    CHECK(ActivateTask(Out) == E_OK); /* above the ceiling: at once */
    log_event("A3");
    CHECK(GetResource(Group) == E_OS_ID);
    CHECK(ReleaseResource(Group) == E_OS_ID);
    CHECK(GetResource(Std) == E_OK);
    CHECK(ReleaseResource(Std) == E_OK); /* back to the group's ceiling, not to A's priority */
    log_event("A4");
    CHECK(Schedule() == E_OK); /* the internal resource is released: C, then (C waits) B, then X */
    log_event("A5");
    phase = 2;
    ChainTask(B); /* B runs with the group's resource again */
}

TASK(B)
{
    log_event("B");
    TaskStateType st;
    CHECK(GetTaskState(C, &st) == E_OK);
    if (st == WAITING) {
        CHECK(SetEvent(C, Ev) == E_OK); /* C is ready but in B's group: waits for B's end */
        log_event("B+");
    }
    if (phase == 2) {
        CHECK(ActivateTask(X) == E_OK);
        log_event("B2");
    }
    TerminateTask();
}

TASK(C)
{
    log_event("C1");
    CHECK(WaitEvent(Ev) == E_OK); /* releases the group's resource while waiting */
    log_event("C2");
    TerminateTask();
}

TASK(X)
{
    log_event("X");
    TerminateTask();
}

TASK(Out)
{
    log_event("O");
    TerminateTask();
}

TASK(Done) { finish("internal", "A1 A2 O A3 A4 C1 B B+ C2 X A5 B B2 X "); }

int main(void) { StartOS(OSDEFAULTAPPMODE); }
