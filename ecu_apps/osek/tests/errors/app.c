/* Every wrong call returns its E_OS_* code and the ErrorHook sees the same code, the service id and the
 * parameters (OSErrorGetServiceId, OSError_<Service>_<Param>). */
#include "../common/osek_test.h"

static StatusType hook_status;
static OSServiceIdType hook_service;
static uint32_t hook_param;
static unsigned hook_calls;

void ErrorHook(StatusType error)
{
    ++hook_calls;
    hook_status = error;
    hook_service = OSErrorGetServiceId();
    switch (hook_service) {
    case OSServiceId_ActivateTask: hook_param = OSError_ActivateTask_TaskID(); break;
    case OSServiceId_SetEvent: hook_param = OSError_SetEvent_TaskID(); break;
    case OSServiceId_GetResource: hook_param = OSError_GetResource_ResID(); break;
    case OSServiceId_ReleaseResource: hook_param = OSError_ReleaseResource_ResID(); break;
    case OSServiceId_SetRelAlarm: hook_param = OSError_SetRelAlarm_increment(); break;
    case OSServiceId_CancelAlarm: hook_param = OSError_CancelAlarm_AlarmID(); break;
    default: hook_param = 0xFFFFFFFFu; break;
    }
}

static const char* name_of(StatusType s)
{
    static const char* const names[] = {"E_OK", "E_OS_ACCESS", "E_OS_CALLEVEL", "E_OS_ID", "E_OS_LIMIT",
                                        "E_OS_NOFUNC", "E_OS_RESOURCE", "E_OS_STATE", "E_OS_VALUE"};
    return s < 9 ? names[s] : "?";
}

/* Checks a call's result and what the hook saw, prints "<code> <service> ok". */
static void expect(const char* what, StatusType got, StatusType want, OSServiceIdType service, uint32_t param)
{
    const int ok = got == want && hook_status == want && hook_service == service && hook_param == param;
    printf("%s %s id=%u param=%lu %s\n", name_of(got), what, hook_service, (unsigned long)hook_param, ok ? "ok" : "WRONG");
    if (!ok) ++test_failures;
    hook_status = E_OK;
    hook_service = 0;
    hook_param = 0;
}

static volatile StatusType isr_result = 0xFF;

ISR(Soft)
{
    vic_soft_clear(20);
    isr_result = TerminateTask(); /* not in an ISR */
}

TASK(Holder)
{
    CHECK(GetResource(Mine) == E_OK);
    expect("TerminateTask", TerminateTask(), E_OS_RESOURCE, OSServiceId_TerminateTask, 0xFFFFFFFFu);
    expect("ChainTask", ChainTask(Other), E_OS_RESOURCE, OSServiceId_ChainTask, 0xFFFFFFFFu);
    CHECK(ReleaseResource(Mine) == E_OK);
    TerminateTask();
}

TASK(Ext) { TerminateTask(); }
TASK(Other) { TerminateTask(); }

TASK(Main)
{
    expect("ActivateTask", ActivateTask(42), E_OS_ID, OSServiceId_ActivateTask, 42);
    expect("ActivateTask", ActivateTask(Main), E_OS_LIMIT, OSServiceId_ActivateTask, Main);
    expect("GetResource", GetResource(NotMine), E_OS_ACCESS, OSServiceId_GetResource, NotMine);
    expect("GetResource", GetResource(7), E_OS_ID, OSServiceId_GetResource, 7);
    expect("ReleaseResource", ReleaseResource(Mine), E_OS_NOFUNC, OSServiceId_ReleaseResource, Mine);
    CHECK(GetResource(Mine) == E_OK);
    expect("GetResource", GetResource(Mine), E_OS_ACCESS, OSServiceId_GetResource, Mine); /* already taken */
    expect("Schedule", Schedule(), E_OS_RESOURCE, OSServiceId_Schedule, 0xFFFFFFFFu);
    CHECK(ReleaseResource(Mine) == E_OK);
    expect("WaitEvent", WaitEvent(Ev), E_OS_ACCESS, OSServiceId_WaitEvent, 0xFFFFFFFFu); /* a basic task */
    expect("ClearEvent", ClearEvent(Ev), E_OS_ACCESS, OSServiceId_ClearEvent, 0xFFFFFFFFu);
    expect("SetEvent", SetEvent(Main, Ev), E_OS_ACCESS, OSServiceId_SetEvent, Main);
    expect("SetEvent", SetEvent(Ext, Ev), E_OS_STATE, OSServiceId_SetEvent, Ext); /* suspended */
    EventMaskType ev;
    expect("GetEvent", GetEvent(Ext, &ev), E_OS_STATE, OSServiceId_GetEvent, 0xFFFFFFFFu);
    expect("CancelAlarm", CancelAlarm(Al), E_OS_NOFUNC, OSServiceId_CancelAlarm, Al);
    expect("SetRelAlarm", SetRelAlarm(Al, 0, 0), E_OS_VALUE, OSServiceId_SetRelAlarm, 0);
    expect("SetRelAlarm", SetRelAlarm(Al, 10, 2), E_OS_VALUE, OSServiceId_SetRelAlarm, 10); /* cycle < MINCYCLE */
    expect("SetRelAlarm", SetRelAlarm(Al, 101, 0), E_OS_VALUE, OSServiceId_SetRelAlarm, 101);
    CHECK(SetRelAlarm(Al, 50, 0) == E_OK);
    expect("SetRelAlarm", SetRelAlarm(Al, 10, 0), E_OS_STATE, OSServiceId_SetRelAlarm, 10);
    TickType t;
    expect("GetAlarm", GetAlarm(9, &t), E_OS_ID, OSServiceId_GetAlarm, 0xFFFFFFFFu);
    TaskStateType st;
    expect("GetTaskState", GetTaskState(INVALID_TASK, &st), E_OS_ID, OSServiceId_GetTaskState, 0xFFFFFFFFu);
    expect("ChainTask", ChainTask(99), E_OS_ID, OSServiceId_ChainTask, 0xFFFFFFFFu);
    CHECK(ActivateTask(Holder) == E_OK); /* its E_OS_RESOURCE checks run now */
    vic_soft_raise(20);
    while (isr_result == 0xFF) {
    }
    CHECK(isr_result == E_OS_CALLEVEL);
    CHECK(hook_status == E_OS_CALLEVEL && hook_service == OSServiceId_TerminateTask);
    hook_status = E_OK;
    printf("errors: %u hook calls\n", hook_calls);
    CHECK(hook_calls == 23); /* 20 in Main, 2 in Holder, 1 in the ISR */
    finish("errors", "");
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
