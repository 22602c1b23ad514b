/* The OSEK/VDX kernel: scheduler, task services, resources, events, interrupts, hooks (docs/osek.md).
 *
 * Everything runs in SYS mode; a service is a plain function call that masks IRQs for its critical section.
 * Every task has its own stack; interrupts run on the stack of the code they interrupt (the BSP's IRQ entry),
 * so a task switch on the outermost ISR's exit (bsp_irq_exit) leaves the preempted task's interrupt frame on its
 * own stack. The idle loop (WFI) runs on main()'s stack as a pseudo task below every level. */
#include "bsp/bsp.h"
#include "os.h"
#include "osek/config.h"

/* The context switch (os_switch.S). `save` NULL: the old context is abandoned (the task terminated). */
void osek_switch(uint32_t** save, uint32_t* load);
void osek_start(uint32_t** save, uint32_t* stack_top);

#define CFG osek_cfg
#define T(i) (CFG.task_dyn[i])
#define TC(i) (CFG.tasks[i])

static TaskType running = INVALID_TASK; /* INVALID_TASK: the idle loop */
static uint32_t* idle_sp;
static uint32_t ready_bits;               /* bit l: level l's queue is not empty */
static AppModeType app_mode;
static volatile uint32_t isr_nest;        /* category-2 ISRs in progress */
static int32_t cur_isr = -1;              /* the innermost category-2 ISR in progress, -1 none */
static int8_t isr_last_res = -1;          /* its most recently occupied resource (ISRs nest, so one chain) */
static uint32_t res_mask;                 /* VIC sources masked by occupied resources' interrupt ceilings */
static uint32_t in_hook;                  /* a hook or alarm callback runs */
static int started;
static OSServiceIdType err_service;
static uint32_t err_params[3];
static uint32_t all_nest, all_cpsr, os_nest, disable_cpsr;

enum { HOOK_ERROR = 1, HOOK_TASK = 2, HOOK_OTHER = 4 };

/* ---- trace -------------------------------------------------------------------------------------------------- */
static inline void trace(uint32_t kind, uint32_t id)
{
    if (CFG.trace) sysctrl_trace(kind << 24 | (id & 0xFFFFFFu));
}

/* ---- ready queues: a ring per level and a bitmap over the levels (O(1) highest) ---------------------------- */
static void queue_back(uint32_t level, TaskType t)
{
    struct osek_queue* q = &CFG.queues[level];
    q->slots[(q->head + q->count) % CFG.queue_len] = (uint8_t)t;
    ++q->count;
    ready_bits |= 1u << level;
}

static void queue_front(uint32_t level, TaskType t)
{
    struct osek_queue* q = &CFG.queues[level];
    q->head = (uint16_t)((q->head + CFG.queue_len - 1) % CFG.queue_len);
    q->slots[q->head] = (uint8_t)t;
    ++q->count;
    ready_bits |= 1u << level;
}

static TaskType queue_pop(uint32_t level)
{
    struct osek_queue* q = &CFG.queues[level];
    const TaskType t = q->slots[q->head];
    q->head = (uint16_t)((q->head + 1) % CFG.queue_len);
    if (--q->count == 0) ready_bits &= ~(1u << level);
    return t;
}

static inline int top_level(void) { return ready_bits ? 31 - __builtin_clz(ready_bits) : -1; }

/* The highest level with a task that can run. An extended task that was activated again while running (ECC2)
 * and then began to wait has that activation's entry in a queue; it is set aside (`deferred`) until the current
 * activation ends. */
static int top_runnable(void)
{
    for (;;) {
        const int top = top_level();
        if (top < 0) return top;
        const struct osek_queue* q = &CFG.queues[top];
        const TaskType t = q->slots[q->head];
        if (T(t).state != WAITING) return top;
        queue_pop((uint32_t)top);
        ++T(t).deferred;
    }
}

/* ---- errors ------------------------------------------------------------------------------------------------- */
static StatusType fail(OSServiceIdType service, StatusType status, uint32_t p0, uint32_t p1, uint32_t p2)
{
    if (CFG.error_hook && !(in_hook & HOOK_ERROR)) {
        const uint32_t s = irq_save();
        err_service = service;
        err_params[0] = p0;
        err_params[1] = p1;
        err_params[2] = p2;
        in_hook |= HOOK_ERROR;
        CFG.error_hook(status);
        in_hook &= ~(uint32_t)HOOK_ERROR;
        irq_restore(s);
    }
    return status;
}

OSServiceIdType OSErrorGetServiceId(void) { return err_service; }
uint32_t osek_error_param(unsigned index) { return index < 3 ? err_params[index] : 0; }

/* Extended status: the checks the spec makes optional. Checks that protect the kernel's own data (a service
 * that needs a running task called from an ISR or the idle loop) are made in both modes. */
#define EXT (CFG.extended)

/* ---- dispatcher --------------------------------------------------------------------------------------------- */
/* Runs the highest-priority ready task if it must run instead of the current one. IRQs masked, task level. */
static void dispatch(void)
{
    const int top = top_runnable();
    const TaskType old = running;
    uint32_t** save;
    if (old == INVALID_TASK) {
        if (top < 0) return;
        save = &idle_sp;
    } else {
        struct osek_task_dyn* o = &T(old);
        if (o->state == RUNNING) {
            if (top <= (int)o->cur_prio) return;
            o->state = READY;
            queue_front(o->cur_prio, old); /* a preempted task is the oldest of its level */
            trace(OSEK_TRACE_TASK_PREEMPT, old);
        }
        if (CFG.post_task_hook) {
            in_hook |= HOOK_TASK;
            CFG.post_task_hook();
            in_hook &= ~(uint32_t)HOOK_TASK;
        }
        save = o->has_ctx ? &o->sp : 0;
    }
    if (top < 0) {
        running = INVALID_TASK;
        osek_switch(save, idle_sp);
        return;
    }
    const TaskType next = queue_pop((uint32_t)top);
    struct osek_task_dyn* n = &T(next);
    const int fresh = !n->has_ctx;
    n->state = RUNNING;
    running = next;
    if (fresh) {
        n->cur_prio = TC(next).run_prio;
        n->has_ctx = 1;
    }
    if (CFG.pre_task_hook) {
        in_hook |= HOOK_TASK;
        CFG.pre_task_hook();
        in_hook &= ~(uint32_t)HOOK_TASK;
    }
    trace(OSEK_TRACE_TASK_RUN, next);
    if (fresh) osek_start(save, TC(next).stack_base + TC(next).stack_words);
    else if (next != old) osek_switch(save, n->sp);
}

/* Dispatches unless an ISR, a hook or StartOS is in progress (then the outermost ISR exit or StartOS does). */
static void reschedule(void)
{
    if (started && isr_nest == 0 && !in_hook) dispatch();
}

/* The first code of every task activation (os_switch.S jumps here on the task's fresh stack). */
void osek_task_entry(void)
{
    irq_enable();
    TC(running).entry();
    /* A task that returns without TerminateTask ends as if it had called it. */
    TerminateTask();
    for (;;) {
    }
}

/* The BSP's IRQ entry calls this after every handler's end of interrupt, IRQs masked. */
void bsp_irq_exit(void)
{
    if (started && isr_nest == 0) dispatch();
}

/* ---- task management ---------------------------------------------------------------------------------------- */
/* One more activation of `t`. IRQs masked. */
static StatusType activate(TaskType t)
{
    struct osek_task_dyn* d = &T(t);
    if (d->act >= TC(t).max_act) return E_OS_LIMIT;
    ++d->act;
    if (d->state == SUSPENDED) {
        d->state = READY;
        d->has_ctx = 0;
        d->events_set = 0;
        d->events_wait = 0;
    }
    if (d->state == WAITING) ++d->deferred; /* queued when the waiting activation ends */
    else queue_back(TC(t).base_prio, t);
    trace(OSEK_TRACE_TASK_ACTIVATE, t);
    return E_OK;
}

/* The running task's activation ends. IRQs masked. */
static void terminate_running(void)
{
    struct osek_task_dyn* d = &T(running);
    trace(OSEK_TRACE_TASK_TERMINATE, running);
    --d->act;
    d->state = d->act ? READY : SUSPENDED;
    d->has_ctx = 0;
    if (d->act) {
        /* The next activation starts with no events (ECC2); one set aside while this one waited is queued now. */
        d->events_set = 0;
        d->events_wait = 0;
        if (d->deferred) {
            --d->deferred;
            queue_back(TC(running).base_prio, running);
        }
    }
}

StatusType ActivateTask(TaskType id)
{
    if (id >= CFG.ntasks) return fail(OSServiceId_ActivateTask, E_OS_ID, id, 0, 0);
    const uint32_t s = irq_save();
    const StatusType st = activate(id);
    if (st == E_OK) reschedule();
    irq_restore(s);
    return st == E_OK ? E_OK : fail(OSServiceId_ActivateTask, st, id, 0, 0);
}

/* The checks TerminateTask and ChainTask share: task level, no resources occupied. */
static StatusType check_terminate(void)
{
    if (isr_nest || in_hook || running == INVALID_TASK) return E_OS_CALLEVEL;
    if (T(running).last_res >= 0) return E_OS_RESOURCE;
    return E_OK;
}

StatusType TerminateTask(void)
{
    const StatusType st = check_terminate();
    if (st != E_OK) return fail(OSServiceId_TerminateTask, st, 0, 0, 0);
    irq_disable();
    terminate_running();
    dispatch();
    for (;;) {
    }
}

StatusType ChainTask(TaskType id)
{
    StatusType st = id >= CFG.ntasks ? E_OS_ID : check_terminate();
    if (st == E_OK && id != running && T(id).act >= TC(id).max_act) st = E_OS_LIMIT;
    if (st != E_OK) return fail(OSServiceId_ChainTask, st, id, 0, 0);
    irq_disable();
    terminate_running();
    activate(id);
    dispatch();
    for (;;) {
    }
}

StatusType Schedule(void)
{
    if (isr_nest || in_hook || running == INVALID_TASK) return fail(OSServiceId_Schedule, E_OS_CALLEVEL, 0, 0, 0);
    if (T(running).last_res >= 0) return fail(OSServiceId_Schedule, E_OS_RESOURCE, 0, 0, 0);
    const uint32_t s = irq_save();
    const TaskType self = running;
    T(self).cur_prio = TC(self).base_prio; /* the internal resource (non-preemptive) is released meanwhile */
    dispatch();
    T(self).cur_prio = TC(self).run_prio;
    irq_restore(s);
    return E_OK;
}

StatusType GetTaskID(TaskRefType id)
{
    *id = running;
    return E_OK;
}

StatusType GetTaskState(TaskType id, TaskStateRefType state)
{
    if (id >= CFG.ntasks) return fail(OSServiceId_GetTaskState, E_OS_ID, id, (uint32_t)(uintptr_t)state, 0);
    *state = T(id).state;
    return E_OK;
}

/* ---- resources ---------------------------------------------------------------------------------------------- */
#define VIC_INTENABLE (VIC_BASE + 0x010)
#define VIC_INTENCLEAR (VIC_BASE + 0x014)

/* The VIC sources the kernel masks: SuspendOSInterrupts' and the occupied resources' interrupt ceilings. */
static uint32_t os_masked(void) { return (os_nest ? CFG.isr2_sources : 0u) | res_mask; }

/* Brings the VIC's enables from the mask `before` to the current os_masked(). IRQs masked. */
static void vic_update(uint32_t before)
{
    const uint32_t now = os_masked();
    if (now & ~before) REG32(VIC_INTENCLEAR) = now & ~before;
    if (before & ~now) REG32(VIC_INTENABLE) = before & ~now;
}

/* Occupies resource `id` for `owner`; masks the ISRs of its interrupt ceiling. IRQs masked. */
static void occupy(ResourceType id, int16_t owner, int8_t* last_res)
{
    struct osek_resource_dyn* r = &CFG.resource_dyn[id];
    r->owner = owner;
    r->prev_res = *last_res;
    *last_res = (int8_t)id;
    r->prev_mask = res_mask;
    if (CFG.resources[id].isr_mask & ~res_mask) {
        const uint32_t before = os_masked();
        res_mask |= CFG.resources[id].isr_mask;
        vic_update(before);
    }
}

/* Frees resource `id`, the last one in `last_res`'s chain; returns whether ISRs were unmasked. IRQs masked. */
static int vacate(ResourceType id, int8_t* last_res)
{
    struct osek_resource_dyn* r = &CFG.resource_dyn[id];
    r->owner = -1;
    *last_res = r->prev_res;
    if (r->prev_mask == res_mask) return 0;
    const uint32_t before = os_masked();
    res_mask = r->prev_mask;
    vic_update(before);
    return 1;
}

/* GetResource in a category-2 ISR: allowed for the resources OIL assigns to it (interrupt-level ceiling). */
static StatusType isr_get_resource(ResourceType id)
{
    const uint32_t s = irq_save();
    if (EXT && (CFG.resource_dyn[id].owner >= 0 || !(CFG.isrs[cur_isr].resources & (1u << id)))) {
        irq_restore(s);
        return fail(OSServiceId_GetResource, E_OS_ACCESS, id, 0, 0);
    }
    occupy(id, (int16_t)(OSEK_OWNER_ISR + cur_isr), &isr_last_res);
    irq_restore(s);
    return E_OK;
}

static StatusType isr_release_resource(ResourceType id)
{
    const uint32_t s = irq_save();
    StatusType st = E_OK;
    if (EXT && CFG.resources[id].isr_ceiling < (int)CFG.isrs[cur_isr].level) st = E_OS_ACCESS;
    else if (CFG.resource_dyn[id].owner != OSEK_OWNER_ISR + cur_isr || isr_last_res != (int8_t)id) st = E_OS_NOFUNC;
    else vacate(id, &isr_last_res); /* the dispatch, if any, comes at the outermost ISR's exit */
    irq_restore(s);
    return st == E_OK ? E_OK : fail(OSServiceId_ReleaseResource, st, id, 0, 0);
}

StatusType GetResource(ResourceType id)
{
    if (id >= CFG.nresources) return fail(OSServiceId_GetResource, E_OS_ID, id, 0, 0);
    if (isr_nest) return isr_get_resource(id);
    if (running == INVALID_TASK) return fail(OSServiceId_GetResource, E_OS_CALLEVEL, id, 0, 0);
    const uint32_t s = irq_save();
    struct osek_resource_dyn* r = &CFG.resource_dyn[id];
    struct osek_task_dyn* d = &T(running);
    if (EXT && (r->owner >= 0 || !(TC(running).resources & (1u << id)) || CFG.resources[id].ceiling < TC(running).base_prio)) {
        irq_restore(s);
        return fail(OSServiceId_GetResource, E_OS_ACCESS, id, 0, 0);
    }
    r->prev_prio = d->cur_prio;
    occupy(id, (int16_t)running, &d->last_res);
    if (CFG.resources[id].ceiling > d->cur_prio) d->cur_prio = CFG.resources[id].ceiling;
    irq_restore(s);
    return E_OK;
}

StatusType ReleaseResource(ResourceType id)
{
    if (id >= CFG.nresources) return fail(OSServiceId_ReleaseResource, E_OS_ID, id, 0, 0);
    if (isr_nest) return isr_release_resource(id);
    if (running == INVALID_TASK) return fail(OSServiceId_ReleaseResource, E_OS_CALLEVEL, id, 0, 0);
    uint32_t s = irq_save();
    struct osek_resource_dyn* r = &CFG.resource_dyn[id];
    struct osek_task_dyn* d = &T(running);
    if (EXT && CFG.resources[id].ceiling < TC(running).base_prio) {
        irq_restore(s);
        return fail(OSServiceId_ReleaseResource, E_OS_ACCESS, id, 0, 0);
    }
    if (r->owner != (int16_t)running || d->last_res != (int8_t)id) {
        irq_restore(s);
        return fail(OSServiceId_ReleaseResource, E_OS_NOFUNC, id, 0, 0);
    }
    d->cur_prio = r->prev_prio;
    if (vacate(id, &d->last_res)) {
        /* ISRs that were held back come before any task: let them in before rescheduling. */
        irq_restore(s);
        s = irq_save();
    }
    reschedule();
    irq_restore(s);
    return E_OK;
}

/* ---- events ------------------------------------------------------------------------------------------------- */
StatusType SetEvent(TaskType id, EventMaskType mask)
{
    if (id >= CFG.ntasks) return fail(OSServiceId_SetEvent, E_OS_ID, id, mask, 0);
    if (EXT && !TC(id).extended) return fail(OSServiceId_SetEvent, E_OS_ACCESS, id, mask, 0);
    const uint32_t s = irq_save();
    struct osek_task_dyn* d = &T(id);
    if (d->state == SUSPENDED) {
        irq_restore(s);
        return fail(OSServiceId_SetEvent, E_OS_STATE, id, mask, 0);
    }
    d->events_set |= mask;
    if (d->state == WAITING && (d->events_set & d->events_wait)) {
        d->state = READY;
        queue_back(TC(id).base_prio, id);
        trace(OSEK_TRACE_TASK_RELEASE, id);
        reschedule();
    }
    irq_restore(s);
    return E_OK;
}

StatusType ClearEvent(EventMaskType mask)
{
    if (isr_nest || running == INVALID_TASK) return fail(OSServiceId_ClearEvent, E_OS_CALLEVEL, mask, 0, 0);
    if (EXT && !TC(running).extended) return fail(OSServiceId_ClearEvent, E_OS_ACCESS, mask, 0, 0);
    const uint32_t s = irq_save();
    T(running).events_set &= ~mask;
    irq_restore(s);
    return E_OK;
}

StatusType GetEvent(TaskType id, EventMaskRefType events)
{
    if (id >= CFG.ntasks) return fail(OSServiceId_GetEvent, E_OS_ID, id, (uint32_t)(uintptr_t)events, 0);
    if (EXT && !TC(id).extended) return fail(OSServiceId_GetEvent, E_OS_ACCESS, id, (uint32_t)(uintptr_t)events, 0);
    if (EXT && T(id).state == SUSPENDED) return fail(OSServiceId_GetEvent, E_OS_STATE, id, (uint32_t)(uintptr_t)events, 0);
    *events = T(id).events_set;
    return E_OK;
}

StatusType WaitEvent(EventMaskType mask)
{
    if (isr_nest || in_hook || running == INVALID_TASK) return fail(OSServiceId_WaitEvent, E_OS_CALLEVEL, mask, 0, 0);
    if (EXT && !TC(running).extended) return fail(OSServiceId_WaitEvent, E_OS_ACCESS, mask, 0, 0);
    if (EXT && T(running).last_res >= 0) return fail(OSServiceId_WaitEvent, E_OS_RESOURCE, mask, 0, 0);
    const uint32_t s = irq_save();
    struct osek_task_dyn* d = &T(running);
    if (!(d->events_set & mask)) {
        d->events_wait = mask;
        d->state = WAITING;
        d->cur_prio = TC(running).run_prio;
        trace(OSEK_TRACE_TASK_WAIT, running);
        dispatch();
    }
    irq_restore(s);
    return E_OK;
}

/* ---- counters and alarms ------------------------------------------------------------------------------------ */
static uint32_t counter_add(uint32_t counter, uint32_t a, uint32_t b)
{
    const uint64_t sum = (uint64_t)a + b;
    const uint64_t modulus = (uint64_t)CFG.counters[counter].maxallowedvalue + 1u;
    return (uint32_t)(sum >= modulus ? sum - modulus : sum);
}

/* An alarm expired: its action. IRQs masked. */
static void alarm_action(const struct osek_alarm_cfg* a)
{
    StatusType st;
    switch (a->action) {
    case OSEK_ACTION_ACTIVATETASK:
        st = activate(a->task);
        if (st != E_OK) fail(OSServiceId_ActivateTask, st, a->task, 0, 0);
        break;
    case OSEK_ACTION_SETEVENT: {
        struct osek_task_dyn* d = &T(a->task);
        if (d->state == SUSPENDED) {
            fail(OSServiceId_SetEvent, E_OS_STATE, a->task, a->event, 0);
            break;
        }
        d->events_set |= a->event;
        if (d->state == WAITING && (d->events_set & d->events_wait)) {
            d->state = READY;
            queue_back(TC(a->task).base_prio, a->task);
            trace(OSEK_TRACE_TASK_RELEASE, a->task);
        }
        break;
    }
    default:
        in_hook |= HOOK_OTHER;
        a->callback();
        in_hook &= ~(uint32_t)HOOK_OTHER;
        break;
    }
}

/* One tick of `counter`: expired alarms act, cyclic ones are re-armed. IRQs masked. */
static void counter_tick(uint32_t counter)
{
    uint32_t* value = &CFG.counter_value[counter];
    *value = counter_add(counter, *value, 1);
    for (uint32_t i = 0; i < CFG.nalarms; ++i) {
        struct osek_alarm_dyn* d = &CFG.alarm_dyn[i];
        const struct osek_alarm_cfg* a = &CFG.alarms[i];
        if (!d->active || a->counter != counter || d->expiry != *value) continue;
        if (d->cycle) d->expiry = counter_add(counter, d->expiry, d->cycle);
        else d->active = 0;
        alarm_action(a);
    }
}

StatusType IncrementCounter(uint32_t counter)
{
    if (counter >= CFG.ncounters || CFG.counters[counter].timer >= 0)
        return fail(OSServiceId_IncrementCounter, E_OS_ID, counter, 0, 0);
    const uint32_t s = irq_save();
    counter_tick(counter);
    reschedule();
    irq_restore(s);
    return E_OK;
}

StatusType GetAlarmBase(AlarmType id, AlarmBaseRefType info)
{
    if (id >= CFG.nalarms) return fail(OSServiceId_GetAlarmBase, E_OS_ID, id, (uint32_t)(uintptr_t)info, 0);
    const struct osek_counter_cfg* c = &CFG.counters[CFG.alarms[id].counter];
    info->maxallowedvalue = c->maxallowedvalue;
    info->ticksperbase = c->ticksperbase;
    info->mincycle = c->mincycle;
    return E_OK;
}

StatusType GetAlarm(AlarmType id, TickRefType tick)
{
    if (id >= CFG.nalarms) return fail(OSServiceId_GetAlarm, E_OS_ID, id, (uint32_t)(uintptr_t)tick, 0);
    const uint32_t s = irq_save();
    const struct osek_alarm_dyn* d = &CFG.alarm_dyn[id];
    if (!d->active) {
        irq_restore(s);
        return fail(OSServiceId_GetAlarm, E_OS_NOFUNC, id, (uint32_t)(uintptr_t)tick, 0);
    }
    const uint32_t c = CFG.alarms[id].counter;
    const uint32_t now = CFG.counter_value[c];
    *tick = d->expiry >= now ? d->expiry - now : d->expiry + (CFG.counters[c].maxallowedvalue - now) + 1u;
    irq_restore(s);
    return E_OK;
}

/* Checks a cycle against the counter's limits. */
static int cycle_ok(uint32_t counter, TickType cycle)
{
    const struct osek_counter_cfg* c = &CFG.counters[counter];
    return cycle == 0 || (cycle >= c->mincycle && cycle <= c->maxallowedvalue);
}

/* Arms alarm `id` to expire at counter value `expiry`. */
static StatusType arm(OSServiceIdType service, AlarmType id, TickType expiry, TickType cycle, uint32_t p1)
{
    const uint32_t s = irq_save();
    struct osek_alarm_dyn* d = &CFG.alarm_dyn[id];
    if (d->active) {
        irq_restore(s);
        return fail(service, E_OS_STATE, id, p1, cycle);
    }
    d->active = 1;
    d->expiry = expiry;
    d->cycle = cycle;
    irq_restore(s);
    return E_OK;
}

StatusType SetRelAlarm(AlarmType id, TickType increment, TickType cycle)
{
    if (id >= CFG.nalarms) return fail(OSServiceId_SetRelAlarm, E_OS_ID, id, increment, cycle);
    const uint32_t c = CFG.alarms[id].counter;
    if (EXT && (increment == 0 || increment > CFG.counters[c].maxallowedvalue || !cycle_ok(c, cycle)))
        return fail(OSServiceId_SetRelAlarm, E_OS_VALUE, id, increment, cycle);
    const uint32_t s = irq_save();
    const StatusType st = arm(OSServiceId_SetRelAlarm, id, counter_add(c, CFG.counter_value[c], increment), cycle, increment);
    irq_restore(s);
    return st;
}

StatusType SetAbsAlarm(AlarmType id, TickType start, TickType cycle)
{
    if (id >= CFG.nalarms) return fail(OSServiceId_SetAbsAlarm, E_OS_ID, id, start, cycle);
    const uint32_t c = CFG.alarms[id].counter;
    if (EXT && (start > CFG.counters[c].maxallowedvalue || !cycle_ok(c, cycle)))
        return fail(OSServiceId_SetAbsAlarm, E_OS_VALUE, id, start, cycle);
    return arm(OSServiceId_SetAbsAlarm, id, start, cycle, start);
}

StatusType CancelAlarm(AlarmType id)
{
    if (id >= CFG.nalarms) return fail(OSServiceId_CancelAlarm, E_OS_ID, id, 0, 0);
    const uint32_t s = irq_save();
    struct osek_alarm_dyn* d = &CFG.alarm_dyn[id];
    if (!d->active) {
        irq_restore(s);
        return fail(OSServiceId_CancelAlarm, E_OS_NOFUNC, id, 0, 0);
    }
    d->active = 0;
    irq_restore(s);
    return E_OK;
}

/* ---- interrupts --------------------------------------------------------------------------------------------- */

void osek_isr2_run(uint32_t isr)
{
    const struct osek_isr_cfg* c = &CFG.isrs[isr];
    irq_disable();
    ++isr_nest;
    const int32_t outer_isr = cur_isr;
    const int8_t outer_res = isr_last_res;
    cur_isr = (int32_t)isr;
    isr_last_res = -1;
    trace(OSEK_TRACE_ISR_ENTER, isr);
    if (c->counter >= 0) {
        /* A counter's timer: the tick runs with IRQs masked (it touches the kernel's tables). */
        timer_clear_irq((unsigned)CFG.counters[c->counter].timer);
        counter_tick((uint32_t)c->counter);
    } else {
        irq_enable(); /* higher VIC priorities may nest */
        c->body();
        irq_disable();
        if (isr_last_res >= 0) {
            /* The ISR returned with resources occupied: free them (the kernel's masks must not leak). */
            while (isr_last_res >= 0) vacate((ResourceType)isr_last_res, &isr_last_res);
            fail(OSServiceId_ISREnd, E_OS_RESOURCE, isr, 0, 0);
        }
    }
    cur_isr = outer_isr;
    isr_last_res = outer_res;
    trace(OSEK_TRACE_ISR_EXIT, isr);
    --isr_nest;
    /* IRQs stay masked: the BSP's entry ends the interrupt and calls bsp_irq_exit (the dispatch). */
}

void osek_isr1_run(uint32_t isr)
{
    trace(OSEK_TRACE_ISR_ENTER, isr);
    CFG.isrs[isr].body();
    trace(OSEK_TRACE_ISR_EXIT, isr);
}

void DisableAllInterrupts(void) { disable_cpsr = irq_save(); }
void EnableAllInterrupts(void) { irq_restore(disable_cpsr); }

void SuspendAllInterrupts(void)
{
    const uint32_t s = irq_save();
    if (all_nest++ == 0) all_cpsr = s;
}

void ResumeAllInterrupts(void)
{
    if (all_nest == 0) return;
    if (--all_nest == 0) irq_restore(all_cpsr);
}

void SuspendOSInterrupts(void)
{
    const uint32_t s = irq_save();
    const uint32_t before = os_masked();
    ++os_nest;
    vic_update(before);
    irq_restore(s);
}

void ResumeOSInterrupts(void)
{
    const uint32_t s = irq_save();
    const uint32_t before = os_masked();
    if (os_nest) --os_nest;
    vic_update(before);
    irq_restore(s);
}

/* ---- OS control --------------------------------------------------------------------------------------------- */
AppModeType GetActiveApplicationMode(void) { return app_mode; }

void StartOS(AppModeType mode)
{
    irq_disable();
    app_mode = mode < CFG.nappmodes ? mode : OSDEFAULTAPPMODE;
    const uint32_t mbit = 1u << app_mode;
    for (uint32_t i = 0; i < CFG.ntasks; ++i) {
        T(i).state = SUSPENDED;
        T(i).last_res = -1;
        T(i).deferred = 0;
    }
    for (uint32_t i = 0; i < CFG.nresources; ++i) CFG.resource_dyn[i].owner = -1;
    for (uint32_t i = 0; i < CFG.nisrs; ++i) {
        const struct osek_isr_cfg* c = &CFG.isrs[i];
        vic_attach(c->source, c->vic_slot, c->vector);
    }
    for (uint32_t i = 0; i < CFG.ntasks; ++i)
        if (TC(i).autostart & mbit) activate(i);
    for (uint32_t i = 0; i < CFG.nalarms; ++i) {
        const struct osek_alarm_cfg* a = &CFG.alarms[i];
        if (!(a->autostart & mbit)) continue;
        struct osek_alarm_dyn* d = &CFG.alarm_dyn[i];
        d->active = 1;
        d->expiry = a->autostart_absolute ? a->alarmtime : counter_add(a->counter, CFG.counter_value[a->counter], a->alarmtime);
        d->cycle = a->cycletime;
    }
    if (CFG.startup_hook) {
        in_hook |= HOOK_OTHER;
        CFG.startup_hook();
        in_hook &= ~(uint32_t)HOOK_OTHER;
    }
    for (uint32_t i = 0; i < CFG.ncounters; ++i)
        if (CFG.counters[i].timer >= 0) timer_start_periodic((unsigned)CFG.counters[i].timer, CFG.counters[i].tick_us);
    started = 1;
    dispatch();
    /* The idle loop: sleep until an interrupt (on the VP, simulated time skips to the next event). */
    for (;;) {
        irq_enable();
        wfi();
    }
}

void ShutdownOS(StatusType error)
{
    irq_disable();
    if (CFG.shutdown_hook) {
        in_hook |= HOOK_OTHER;
        CFG.shutdown_hook(error);
    }
    sysctrl_exit(error);
}
