/* Tick runs every 1 ms (TickAlarm, autostart), Slow every 3 ms from an absolute start; the firmware measures
 * the periods against the VP's simulated time; the test also checks them in the trace. */
#include "../common/osek_test.h"

#define TICKS 20
static uint64_t tick_at[TICKS];
static volatile unsigned ticks, slow_runs, callbacks, soft_runs;
static uint64_t slow_at[4];

ALARMCALLBACK(on_alarm) { ++callbacks; }

TASK(Tick)
{
    if (ticks < TICKS) tick_at[ticks] = sysctrl_time_ns();
    ++ticks;
    TerminateTask();
}

TASK(Slow)
{
    if (slow_runs < 4) slow_at[slow_runs] = sysctrl_time_ns();
    if (++slow_runs == 4) CHECK(CancelAlarm(SlowAlarm) == E_OK);
    TerminateTask();
}

TASK(SoftTask)
{
    ++soft_runs;
    TerminateTask();
}

TASK(Main)
{
    AlarmBaseType base;
    TickType left = 0;
    CHECK(GetAlarmBase(TickAlarm, &base) == E_OK);
    CHECK(base.maxallowedvalue == 0xFFFFFFFFu && base.ticksperbase == 1 && base.mincycle == 1);
    CHECK(OSMAXALLOWEDVALUE == 0xFFFFFFFFu && OSTICKDURATION == 1000000ull);
    CHECK(GetAlarm(SlowAlarm, &left) == E_OS_NOFUNC);
    CHECK(SetAbsAlarm(SlowAlarm, 5, 3) == E_OK); /* counter values 5, 8, 11, 14 */
    CHECK(SetAbsAlarm(SlowAlarm, 5, 3) == E_OS_STATE);
    CHECK(SetRelAlarm(CbAlarm, 2, 0) == E_OK);
    CHECK(GetAlarm(CbAlarm, &left) == E_OK && left == 2);
    /* the software counter wraps after 9; cycle 2 */
    CHECK(SetRelAlarm(SoftAlarm, 3, 2) == E_OK);
    for (int i = 0; i < 12; ++i) CHECK(IncrementCounter(Soft) == E_OK); /* expires at 3, 5, 7, 9, 11 → 5 runs */
    CHECK(soft_runs == 5);
    CHECK(IncrementCounter(SystemCounter) == E_OS_ID); /* a hardware counter */
    CHECK(CancelAlarm(SoftAlarm) == E_OK);
    while (ticks < TICKS) {
    } /* preempted by Tick every 1 ms */
    CHECK(CancelAlarm(TickAlarm) == E_OK);
    CHECK(CancelAlarm(TickAlarm) == E_OS_NOFUNC);
    for (int i = 1; i < TICKS; ++i) {
        const int64_t d = (int64_t)(tick_at[i] - tick_at[i - 1]);
        if (d < 998000 || d > 1002000) { /* ±2 µs: the tick's kernel work grows with the alarms expiring in it */
            printf("WRONG tick %d after %lld ns\n", i, (long long)d);
            ++test_failures;
        }
    }
    CHECK(slow_runs == 4 && callbacks == 1);
    for (int i = 1; i < 4; ++i) {
        const int64_t d = (int64_t)(slow_at[i] - slow_at[i - 1]);
        if (d < 2998000 || d > 3002000) {
            printf("WRONG slow %d after %lld ns\n", i, (long long)d);
            ++test_failures;
        }
    }
    printf("alarms: %u ticks, tick 1 after %llu ns\n", ticks, (unsigned long long)(tick_at[1] - tick_at[0]));
    finish("alarms", "");
}

int main(void) { StartOS(OSDEFAULTAPPMODE); }
