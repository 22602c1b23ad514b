/* ECC2 (OSEK OS 2.2.3, 3.2 and 4.x): an activation of an extended task that runs or waits is queued (up to
 * ACTIVATION, then E_OS_LIMIT) and starts when the current one terminates, with its events cleared; a queued
 * activation never resumes the waiting one. Extended tasks of one priority run in the order they became ready. */
#include "../common/osek_test.h"

static int jobs1, jobs2;

/* Logs `name` followed by the job number. */
static void log_job(const char* name, int job)
{
    char s[16];
    snprintf(s, sizeof s, "%s.%d", name, job);
    log_event(s);
}

TASK(E1)
{
    const int job = ++jobs1;
    EventMaskType ev = 0xFF;
    CHECK(GetEvent(E1, &ev) == E_OK);
    CHECK(ev == 0); /* each activation starts with no events */
    log_job("E1", job);
    if (job == 4) {
        CHECK(ActivateTask(E1) == E_OK); /* queued while running; must not end the wait below */
        log_event("self");
    }
    CHECK(WaitEvent(Go) == E_OK);
    log_job("e1", job);
    TerminateTask(); /* Go (and Other) stay set: the next activation must not see them */
}

TASK(E2)
{
    const int job = ++jobs2;
    EventMaskType ev = 0xFF;
    CHECK(GetEvent(E2, &ev) == E_OK);
    CHECK(ev == 0);
    log_job("E2", job);
    CHECK(WaitEvent(Go) == E_OK);
    log_job("e2", job);
    TerminateTask();
}

TASK(Main)
{
    TaskStateType st;
    /* Activations of a waiting extended task queue up to ACTIVATION = 3. */
    CHECK(ActivateTask(E1) == E_OK);
    CHECK(SetEvent(E1, Other) == E_OK); /* not waited for: E1 still waits */
    CHECK(ActivateTask(E1) == E_OK);
    CHECK(ActivateTask(E1) == E_OK);
    CHECK(GetTaskState(E1, &st) == E_OK && st == WAITING);
    log_event("m1");
    CHECK(ActivateTask(E1) == E_OS_LIMIT);
    CHECK(SetEvent(E1, Go) == E_OK); /* job 1 ends, job 2 starts at once and waits */
    log_event("m2");
    CHECK(SetEvent(E1, Go) == E_OK);
    CHECK(SetEvent(E1, Go) == E_OK);
    CHECK(GetTaskState(E1, &st) == E_OK && st == SUSPENDED);
    log_event("m3");

    /* An activation made while running, before WaitEvent. */
    CHECK(ActivateTask(E1) == E_OK);
    CHECK(GetTaskState(E1, &st) == E_OK && st == WAITING);
    log_event("m4");
    CHECK(SetEvent(E1, Go) == E_OK);
    CHECK(SetEvent(E1, Go) == E_OK);
    CHECK(GetTaskState(E1, &st) == E_OK && st == SUSPENDED);

    /* Two extended tasks of one priority: released E1 before E2, so E1 runs first; E2's second activation,
     * made while it is ready, comes after both. */
    CHECK(ActivateTask(E2) == E_OK);
    CHECK(ActivateTask(E1) == E_OK);
    CHECK(GetResource(RES_SCHEDULER) == E_OK);
    CHECK(SetEvent(E1, Go) == E_OK);
    CHECK(SetEvent(E2, Go) == E_OK);
    CHECK(ActivateTask(E2) == E_OK);
    CHECK(ActivateTask(E2) == E_OS_LIMIT);
    log_event("m5");
    CHECK(ReleaseResource(RES_SCHEDULER) == E_OK);
    log_event("m6");
    CHECK(SetEvent(E2, Go) == E_OK);
    CHECK(GetTaskState(E2, &st) == E_OK && st == SUSPENDED);
    finish("ecc2", "E1.1 m1 e1.1 E1.2 m2 e1.2 E1.3 e1.3 m3 E1.4 self m4 e1.4 E1.5 e1.5 E2.1 E1.6 m5 e1.6 e2.1 E2.2 m6 e2.2 ");
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
