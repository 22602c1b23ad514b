/* Started in the Service mode: only InService autostarts. Every dispatch runs PreTaskHook (with the new task's
 * id) and PostTaskHook; ShutdownOS(0x42) runs the ShutdownHook and ends the vECU with exit code 0x42. */
#include "../common/osek_test.h"

static unsigned pre, post;
static int startup_ran;

void StartupHook(void)
{
    startup_ran = GetActiveApplicationMode() == Service;
    log_event("startup");
}

void PreTaskHook(void)
{
    TaskType id;
    GetTaskID(&id);
    ++pre;
    log_event(id == InService ? "pre:I" : id == Second ? "pre:S" : "pre:?");
}

void PostTaskHook(void)
{
    ++post;
    log_event("post");
}

void ShutdownHook(StatusType error)
{
    printf("shutdown hook %u, log %s\n", error, test_log);
    const int ok = startup_ran && pre == 3 && post == 2 && test_failures == 0 &&
                   strcmp(test_log, "startup pre:I I1 post pre:S S post pre:I I2 ") == 0;
    printf("shutdown: %s\n", ok ? "passed" : "WRONG");
}

TASK(Normal)
{
    log_event("WRONG-normal-runs");
    TerminateTask();
}

TASK(InService)
{
    log_event("I1");
    CHECK(GetActiveApplicationMode() == Service);
    ActivateTask(Second);
    log_event("I2");
    ShutdownOS(0x42);
}

TASK(Second)
{
    log_event("S");
    TerminateTask();
}

int main(void) { StartOS(Service); }
