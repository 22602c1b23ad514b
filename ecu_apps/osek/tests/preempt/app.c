/* Higher priorities preempt at once; equal and lower ones wait; three queued activations of Multi run in order
 * after Low; a fourth is E_OS_LIMIT. */
#include "../common/osek_test.h"

static unsigned multi_runs;

TASK(Low)
{
    TaskType id = INVALID_TASK;
    TaskStateType st = SUSPENDED;
    CHECK(GetTaskID(&id) == E_OK && id == Low);
    CHECK(GetTaskState(Low, &st) == E_OK && st == RUNNING);
    CHECK(GetTaskState(Mid, &st) == E_OK && st == SUSPENDED);
    log_event("L1");
    CHECK(ActivateTask(Mid) == E_OK); /* preempts */
    log_event("L2");
    for (int i = 0; i < 3; ++i) CHECK(ActivateTask(Multi) == E_OK); /* equal priority: queued */
    CHECK(ActivateTask(Multi) == E_OS_LIMIT);
    CHECK(GetTaskState(Multi, &st) == E_OK && st == READY);
    log_event("L3");
    TerminateTask();
}

TASK(Mid)
{
    TaskStateType st;
    log_event("M1");
    CHECK(GetTaskState(Low, &st) == E_OK && st == READY); /* preempted */
    CHECK(ActivateTask(High) == E_OK);
    log_event("M2");
    TerminateTask();
}

TASK(High)
{
    TaskType id;
    CHECK(GetTaskID(&id) == E_OK && id == High);
    log_event("H");
    CHECK(ActivateTask(Low) == E_OS_LIMIT); /* Low is not suspended and has ACTIVATION = 1 */
    TerminateTask();
}

TASK(Multi)
{
    char text[8];
    snprintf(text, sizeof text, "X%u", ++multi_runs);
    log_event(text);
    if (multi_runs == 3) finish("preempt", "L1 M1 H M2 L2 L3 X1 X2 X3 ");
    TerminateTask();
}

int main(void)
{
    StartOS(OSDEFAULTAPPMODE);
}
