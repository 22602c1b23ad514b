/* Resources in category-2 ISRs (OSEK OS 2.2.3, 8.x/13.4): GetResource/ReleaseResource work in the ISRs OIL
 * assigns them to; while a resource is occupied, by a task or an ISR, every ISR up to the highest one that uses
 * it is masked (the interrupt-level ceiling) and no task preempts. The VIC soft interrupts make the ISRs. */
#include "../common/osek_test.h"

static volatile int phase;
static unsigned hook_calls;
static StatusType hook_status;
static OSServiceIdType hook_service;
static uint32_t hook_param;

void ErrorHook(StatusType error)
{
    ++hook_calls;
    hook_status = error;
    hook_service = OSErrorGetServiceId();
    hook_param = hook_service == OSServiceId_ISREnd ? OSError_ISREnd_ISRID() : OSError_GetResource_ResID();
}

/* A call that must fail with `want`, seen by the ErrorHook with the same code and resource. */
#define CHECK_FAILS(call, want, res)                                                                                \
    do {                                                                                                            \
        hook_status = E_OK;                                                                                         \
        CHECK((call) == (want));                                                                                    \
        CHECK(hook_status == (want) && hook_param == (res));                                                        \
    } while (0)

ISR(Low)
{
    vic_soft_clear(20);
    if (phase == 1 || phase == 4) {
        CHECK(GetResource(Dev) == E_OK);
        log_event("L");
        CHECK(ReleaseResource(Dev) == E_OK);
    } else if (phase == 2) {
        log_event("Lin");
        CHECK(GetResource(Pair) == E_OK);
        vic_soft_raise(21); /* Mid uses Pair: masked */
        vic_soft_raise(22); /* High is above Pair's ceiling: nests at once */
        log_event("Lp");
        CHECK(ReleaseResource(Pair) == E_OK); /* Mid nests now */
        CHECK(GetResource(Dev) == E_OK);
        vic_soft_raise(22); /* High uses Dev: masked */
        CHECK(ActivateTask(Urgent) == E_OK); /* runs after the outermost ISR */
        log_event("Ld");
        CHECK(ReleaseResource(Dev) == E_OK);
        log_event("Lout");
    } else if (phase == 3) {
        CHECK_FAILS(GetResource(TaskOnly), E_OS_ACCESS, TaskOnly);        /* not assigned to this ISR */
        CHECK_FAILS(GetResource(RES_SCHEDULER), E_OS_ACCESS, RES_SCHEDULER);
        CHECK_FAILS(ReleaseResource(Dev), E_OS_NOFUNC, Dev);              /* not occupied */
        CHECK_FAILS(ReleaseResource(TaskOnly), E_OS_ACCESS, TaskOnly);    /* ceiling below this ISR */
        CHECK(GetResource(Dev) == E_OK);
        CHECK_FAILS(GetResource(Dev), E_OS_ACCESS, Dev);                  /* occupied */
        CHECK(GetResource(Pair) == E_OK);
        CHECK_FAILS(ReleaseResource(Dev), E_OS_NOFUNC, Dev);              /* Pair was taken last */
        hook_status = E_OK;
        log_event("Lx"); /* returns with Dev and Pair occupied: the kernel frees them, E_OS_RESOURCE */
    }
}

ISR(Mid)
{
    vic_soft_clear(21);
    CHECK(GetResource(Pair) == E_OK);
    log_event("M");
    CHECK(ReleaseResource(Pair) == E_OK);
}

ISR(High)
{
    vic_soft_clear(22);
    CHECK(GetResource(Dev) == E_OK);
    log_event("H");
    CHECK(ReleaseResource(Dev) == E_OK);
}

ISR(Top)
{
    vic_soft_clear(23);
    if (phase == 3) CHECK_FAILS(GetResource(Dev), E_OS_ACCESS, Dev); /* not assigned to Top */
    log_event("T");
}

TASK(Urgent)
{
    log_event("U");
    TerminateTask();
}

TASK(Main)
{
    /* A task holds Dev: Low, Mid (below the ceiling though it does not use Dev) and High wait, Top does not; a
     * higher task waits too. At the release the ISRs come first, by priority, then the task. */
    phase = 1;
    CHECK(GetResource(Dev) == E_OK);
    vic_soft_raise(20);
    vic_soft_raise(21);
    vic_soft_raise(22);
    vic_soft_raise(23);
    CHECK(ActivateTask(Urgent) == E_OK);
    log_event("m1");
    CHECK(ReleaseResource(Dev) == E_OK);
    log_event("m2");

    /* An ISR holds resources: each masks only up to its own ceiling. */
    phase = 2;
    vic_soft_raise(20);
    log_event("m3");

    /* The error codes in an ISR; an ISR that returns with resources occupied. */
    phase = 3;
    const unsigned calls = hook_calls;
    vic_soft_raise(20);
    CHECK(hook_status == E_OS_RESOURCE && hook_service == OSServiceId_ISREnd);
    printf("isr_resource: ISREnd isr=%lu\n", (unsigned long)hook_param); /* the host test knows Low's id */
    vic_soft_raise(23);
    CHECK(hook_calls == calls + 8); /* 6 in Low, its ISREnd, 1 in Top */
    /* Both are free again and nothing stays masked. */
    CHECK(GetResource(Dev) == E_OK);
    CHECK(ReleaseResource(Dev) == E_OK);
    vic_soft_raise(21);
    vic_soft_raise(22);
    log_event("m4");
    CHECK_FAILS(GetResource(Pair), E_OS_ACCESS, Pair); /* ISRs' only */

    /* SuspendOSInterrupts inside a resource does not unmask the resource's ISRs at ResumeOSInterrupts. */
    phase = 4;
    CHECK(GetResource(Dev) == E_OK);
    SuspendOSInterrupts();
    ResumeOSInterrupts();
    vic_soft_raise(20);
    log_event("m5");
    CHECK(ReleaseResource(Dev) == E_OK);
    finish("isr_resource", "T m1 H M L U m2 Lin H Lp M Ld H Lout U m3 Lx T M H m4 m5 L ");
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
