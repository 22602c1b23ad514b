/* The OSEK/VDX OS 2.2.3 API of the vECU kernel (docs/osek.md). Applications include this header; the object
 * names (tasks, events, resources, alarms, application modes) come from the generated os_cfg.h, which it
 * includes. Conformance classes BCC1, BCC2, ECC1, ECC2; full- and non-preemptive tasks, internal resources,
 * resources in category-2 ISRs. */
#ifndef OSEK_OS_H
#define OSEK_OS_H

#include <stdint.h>

/* ---- types -------------------------------------------------------------------------------------------------- */
/* The result of a system service: E_OK or an E_OS_* code (spec 2.2.3, chapter 13.1). */
typedef unsigned char StatusType;
/* A task's index in the generated table (the task's name from os_cfg.h). */
typedef uint32_t TaskType;
typedef TaskType* TaskRefType;
/* SUSPENDED, READY, RUNNING or WAITING. */
typedef unsigned char TaskStateType;
typedef TaskStateType* TaskStateRefType;
/* A set of events of an extended task (one bit each). */
typedef uint32_t EventMaskType;
typedef EventMaskType* EventMaskRefType;
/* A resource's index (RES_SCHEDULER included). */
typedef uint32_t ResourceType;
/* Counter ticks. */
typedef uint32_t TickType;
typedef TickType* TickRefType;
/* An alarm's index. */
typedef uint32_t AlarmType;
/* The static characteristics of an alarm's counter. */
typedef struct {
    TickType maxallowedvalue; /* the counter wraps after this value */
    TickType ticksperbase;    /* ticks needed to reach a counter-specific unit */
    TickType mincycle;        /* the smallest cycle of a cyclic alarm */
} AlarmBaseType;
typedef AlarmBaseType* AlarmBaseRefType;
/* An application mode (OSDEFAULTAPPMODE or an APPMODE of the OIL file). */
typedef uint32_t AppModeType;
/* The service that raised an error (OSErrorGetServiceId). */
typedef unsigned char OSServiceIdType;
/* The interrupt-disabling services need no type; ISRs are identified by ISRType. */
typedef uint32_t ISRType;

/* ---- status codes ------------------------------------------------------------------------------------------- */
#define E_OK ((StatusType)0)
#define E_OS_ACCESS ((StatusType)1)
#define E_OS_CALLEVEL ((StatusType)2)
#define E_OS_ID ((StatusType)3)
#define E_OS_LIMIT ((StatusType)4)
#define E_OS_NOFUNC ((StatusType)5)
#define E_OS_RESOURCE ((StatusType)6)
#define E_OS_STATE ((StatusType)7)
#define E_OS_VALUE ((StatusType)8)

/* ---- task states and constants ------------------------------------------------------------------------------ */
#define SUSPENDED ((TaskStateType)0)
#define READY ((TaskStateType)1)
#define RUNNING ((TaskStateType)2)
#define WAITING ((TaskStateType)3)
#define INVALID_TASK ((TaskType)0xFFFFFFFFu)
#define INVALID_ISR ((ISRType)0xFFFFFFFFu)
#define OSDEFAULTAPPMODE ((AppModeType)0)

/* ---- service ids (OSErrorGetServiceId) ---------------------------------------------------------------------- */
#define OSServiceId_ActivateTask ((OSServiceIdType)1)
#define OSServiceId_TerminateTask ((OSServiceIdType)2)
#define OSServiceId_ChainTask ((OSServiceIdType)3)
#define OSServiceId_Schedule ((OSServiceIdType)4)
#define OSServiceId_GetTaskID ((OSServiceIdType)5)
#define OSServiceId_GetTaskState ((OSServiceIdType)6)
#define OSServiceId_GetResource ((OSServiceIdType)7)
#define OSServiceId_ReleaseResource ((OSServiceIdType)8)
#define OSServiceId_SetEvent ((OSServiceIdType)9)
#define OSServiceId_ClearEvent ((OSServiceIdType)10)
#define OSServiceId_GetEvent ((OSServiceIdType)11)
#define OSServiceId_WaitEvent ((OSServiceIdType)12)
#define OSServiceId_GetAlarmBase ((OSServiceIdType)13)
#define OSServiceId_GetAlarm ((OSServiceIdType)14)
#define OSServiceId_SetRelAlarm ((OSServiceIdType)15)
#define OSServiceId_SetAbsAlarm ((OSServiceIdType)16)
#define OSServiceId_CancelAlarm ((OSServiceIdType)17)
#define OSServiceId_GetActiveApplicationMode ((OSServiceIdType)18)
#define OSServiceId_StartOS ((OSServiceIdType)19)
#define OSServiceId_ShutdownOS ((OSServiceIdType)20)
#define OSServiceId_IncrementCounter ((OSServiceIdType)21)
/* Ours: a category-2 ISR returned with resources occupied (E_OS_RESOURCE; the kernel freed them). Parameter:
 * the ISR's id (its index in os_cfg-names.json). */
#define OSServiceId_ISREnd ((OSServiceIdType)22)

/* ---- object declarations ------------------------------------------------------------------------------------ */
/* Task bodies: TASK(Name) { ... TerminateTask(); } */
#define TASK(name) void OSEK_TASK_##name(void)
#define DeclareTask(name) extern void OSEK_TASK_##name(void)
/* ISR bodies (category 1 and 2): ISR(Name) { ... } */
#define ISR(name) void OSEK_ISR_##name(void)
#define DeclareIsr(name) extern void OSEK_ISR_##name(void)
/* Alarm callbacks (ACTION = ALARMCALLBACK): run at interrupt level, only Suspend/Resume* services allowed. */
#define ALARMCALLBACK(name) void OSEK_ALARMCB_##name(void)
/* The declarations of the spec; the names themselves are macros of os_cfg.h. */
#define DeclareResource(name) extern int osek_declare_unused_
#define DeclareEvent(name) extern int osek_declare_unused_
#define DeclareAlarm(name) extern int osek_declare_unused_

/* ---- task management ---------------------------------------------------------------------------------------- */
/* Makes `id` ready (another activation if it is not suspended: E_OS_LIMIT beyond ACTIVATION). */
StatusType ActivateTask(TaskType id);
/* Ends the calling task; returns only on error (E_OS_RESOURCE, E_OS_CALLEVEL). */
StatusType TerminateTask(void);
/* Ends the calling task and activates `id` (which may be the caller). */
StatusType ChainTask(TaskType id);
/* Lets higher-priority ready tasks run (a non-preemptive task's rescheduling point). */
StatusType Schedule(void);
/* The running task, or INVALID_TASK. */
StatusType GetTaskID(TaskRefType id);
StatusType GetTaskState(TaskType id, TaskStateRefType state);

/* ---- interrupt handling ------------------------------------------------------------------------------------- */
/* Masks all interrupts (no nesting, no services until EnableAllInterrupts). */
void DisableAllInterrupts(void);
void EnableAllInterrupts(void);
/* Nestable: masks all interrupts until the matching ResumeAllInterrupts. */
void SuspendAllInterrupts(void);
void ResumeAllInterrupts(void);
/* Nestable: masks category-2 interrupts (and the system counter); category-1 ISRs still run. */
void SuspendOSInterrupts(void);
void ResumeOSInterrupts(void);

/* ---- resources ---------------------------------------------------------------------------------------------- */
/* Raises the caller to the resource's ceiling priority (OSEK priority ceiling protocol); a resource that
 * category-2 ISRs use also masks those ISRs and every lower one while it is occupied (tasks and ISRs). */
StatusType GetResource(ResourceType id);
/* Releases the most recently occupied resource (LIFO). */
StatusType ReleaseResource(ResourceType id);

/* ---- events ------------------------------------------------------------------------------------------------- */
StatusType SetEvent(TaskType id, EventMaskType mask);
StatusType ClearEvent(EventMaskType mask);
StatusType GetEvent(TaskType id, EventMaskRefType events);
/* Waits until one of `mask` is set (returns at once if one is). */
StatusType WaitEvent(EventMaskType mask);

/* ---- counters and alarms ------------------------------------------------------------------------------------ */
StatusType GetAlarmBase(AlarmType id, AlarmBaseRefType info);
/* Ticks until the alarm expires; E_OS_NOFUNC if it is not in use. */
StatusType GetAlarm(AlarmType id, TickRefType tick);
/* Expires `increment` ticks from now, then every `cycle` ticks (0: once). */
StatusType SetRelAlarm(AlarmType id, TickType increment, TickType cycle);
/* Expires when the counter reaches `start`, then every `cycle` ticks (0: once). */
StatusType SetAbsAlarm(AlarmType id, TickType start, TickType cycle);
StatusType CancelAlarm(AlarmType id);
/* Advances a software counter (one without TIMER) by one tick (AUTOSAR's service; allowed in tasks and ISR2). */
StatusType IncrementCounter(uint32_t counter);

/* ---- operating system execution control --------------------------------------------------------------------- */
AppModeType GetActiveApplicationMode(void);
/* Starts the OS in `mode`: StartupHook, autostart tasks and alarms, the counter timers; never returns. The caller
 * (main) becomes the idle loop (WFI). */
void StartOS(AppModeType mode) __attribute__((noreturn));
/* ShutdownHook(error), then ends the vECU with exit code `error` (E_OK: 0). */
void ShutdownOS(StatusType error) __attribute__((noreturn));

/* ---- hooks (defined by the application when the OIL OS object enables them) --------------------------------- */
void ErrorHook(StatusType error);
void PreTaskHook(void);
void PostTaskHook(void);
void StartupHook(void);
void ShutdownHook(StatusType error);

/* ---- error hook parameter access ---------------------------------------------------------------------------- */
/* The service that failed, valid in ErrorHook. */
OSServiceIdType OSErrorGetServiceId(void);
/* The failed service's parameters (the first, second and third argument as passed). */
uint32_t osek_error_param(unsigned index);
#define OSError_ActivateTask_TaskID() ((TaskType)osek_error_param(0))
#define OSError_ChainTask_TaskID() ((TaskType)osek_error_param(0))
#define OSError_GetTaskState_TaskID() ((TaskType)osek_error_param(0))
#define OSError_GetTaskState_State() ((TaskStateRefType)osek_error_param(1))
#define OSError_GetTaskID_TaskID() ((TaskRefType)osek_error_param(0))
#define OSError_GetResource_ResID() ((ResourceType)osek_error_param(0))
#define OSError_ReleaseResource_ResID() ((ResourceType)osek_error_param(0))
#define OSError_ISREnd_ISRID() ((ISRType)osek_error_param(0))
#define OSError_SetEvent_TaskID() ((TaskType)osek_error_param(0))
#define OSError_SetEvent_Mask() ((EventMaskType)osek_error_param(1))
#define OSError_ClearEvent_Mask() ((EventMaskType)osek_error_param(0))
#define OSError_GetEvent_TaskID() ((TaskType)osek_error_param(0))
#define OSError_GetEvent_Event() ((EventMaskRefType)osek_error_param(1))
#define OSError_WaitEvent_Mask() ((EventMaskType)osek_error_param(0))
#define OSError_GetAlarmBase_AlarmID() ((AlarmType)osek_error_param(0))
#define OSError_GetAlarmBase_Info() ((AlarmBaseRefType)osek_error_param(1))
#define OSError_GetAlarm_AlarmID() ((AlarmType)osek_error_param(0))
#define OSError_GetAlarm_Tick() ((TickRefType)osek_error_param(1))
#define OSError_SetRelAlarm_AlarmID() ((AlarmType)osek_error_param(0))
#define OSError_SetRelAlarm_increment() ((TickType)osek_error_param(1))
#define OSError_SetRelAlarm_cycle() ((TickType)osek_error_param(2))
#define OSError_SetAbsAlarm_AlarmID() ((AlarmType)osek_error_param(0))
#define OSError_SetAbsAlarm_start() ((TickType)osek_error_param(1))
#define OSError_SetAbsAlarm_cycle() ((TickType)osek_error_param(2))
#define OSError_CancelAlarm_AlarmID() ((AlarmType)osek_error_param(0))

/* ---- task trace (docs/osek.md, "Tracing") --------------------------------------------------------------------- */
/* Trace-port record kinds: value = kind << 24 | id. */
#define OSEK_TRACE_TASK_RUN 1u       /* task starts or resumes running */
#define OSEK_TRACE_TASK_PREEMPT 2u   /* running task is preempted (stays ready) */
#define OSEK_TRACE_ISR_ENTER 3u      /* ISR (category 2, or the system counter's, id = ISR index) entered */
#define OSEK_TRACE_ISR_EXIT 4u       /* ISR left */
#define OSEK_TRACE_TASK_ACTIVATE 5u  /* task activated (also: released from waiting) */
#define OSEK_TRACE_TASK_WAIT 6u      /* running task waits for an event */
#define OSEK_TRACE_TASK_TERMINATE 7u /* running task terminated (TerminateTask or ChainTask) */
#define OSEK_TRACE_TASK_RELEASE 8u   /* waiting task released by an event (ready again) */

/* The application's object names (generated by oil-gen); the kernel library itself is configuration-free. */
#ifndef OSEK_KERNEL
#include "os_cfg.h"
#endif

#endif
