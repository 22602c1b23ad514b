/* Low holds Shared (ceiling = High's priority) and activates High and Mid: neither runs until it releases it,
 * then High runs first — Mid cannot run in between (no priority inversion). RES_SCHEDULER blocks every task. */
#include "../common/osek_test.h"

TASK(Low)
{
    log_event("L1");
    CHECK(GetResource(Shared) == E_OK);
    CHECK(ActivateTask(Mid) == E_OK);
    CHECK(ActivateTask(High) == E_OK);
    log_event("L2"); /* still here: raised to the ceiling */
    CHECK(GetResource(Inner) == E_OK); /* nested */
    CHECK(ReleaseResource(Shared) == E_OS_NOFUNC); /* not the last one taken */
    CHECK(ReleaseResource(Inner) == E_OK);
    CHECK(ReleaseResource(Shared) == E_OK); /* High, then Mid */
    log_event("L3");
    CHECK(GetResource(RES_SCHEDULER) == E_OK);
    CHECK(ActivateTask(High) == E_OK);
    log_event("L4");
    CHECK(ReleaseResource(RES_SCHEDULER) == E_OK);
    log_event("L5");
    CHECK(GetResource(Inner) == E_OK); /* ceiling = Mid: High still preempts */
    CHECK(ActivateTask(High) == E_OK);
    CHECK(ActivateTask(Mid) == E_OK);
    log_event("L6");
    CHECK(ReleaseResource(Inner) == E_OK);
    finish("resource", "L1 L2 H M L3 L4 H L5 H L6 M ");
}

TASK(Mid)
{
    log_event("M");
    TerminateTask();
}

TASK(High)
{
    CHECK(GetResource(Shared) == E_OK);
    log_event("H");
    CHECK(ReleaseResource(Shared) == E_OK);
    TerminateTask();
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
