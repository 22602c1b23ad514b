/* The static configuration tables the kernel runs on, written by oil-gen into os_cfg.c (docs/osek.md). Not part
 * of the application API: applications include os.h. Priorities here are the kernel's internal levels
 * 0 … levels-1 (higher runs first), into which oil-gen maps the OIL PRIORITY values and resource ceilings. */
#ifndef OSEK_CONFIG_H
#define OSEK_CONFIG_H

#include <stdint.h>

/* What happens when an alarm expires. */
enum osek_alarm_action { OSEK_ACTION_ACTIVATETASK = 0, OSEK_ACTION_SETEVENT = 1, OSEK_ACTION_CALLBACK = 2 };

/* A task: its body, priorities, activations, stack and the resources it may occupy. */
struct osek_task_cfg {
    void (*entry)(void);
    uint8_t base_prio;       /* level of PRIORITY: where it queues when activated */
    uint8_t run_prio;        /* level it runs at: base_prio, its internal resource's ceiling, or the top task level (NON) */
    uint8_t max_act;         /* ACTIVATION */
    uint8_t extended;        /* has events: may wait */
    uint32_t* stack_base;    /* lowest word of its own stack */
    uint32_t stack_words;    /* STACKSIZE / 4 */
    uint32_t resources;      /* bit r: may occupy resource r (RES_SCHEDULER always) */
    uint32_t autostart;      /* bit m: activated by StartOS in application mode m */
};

/* A task's run-time state (state: SUSPENDED, READY, RUNNING, WAITING of os.h). */
struct osek_task_dyn {
    uint8_t state;
    uint8_t cur_prio;     /* current level: run_prio raised by occupied resources */
    uint8_t act;          /* activations (the running one included) */
    uint8_t has_ctx;      /* started: `sp` holds a saved context */
    int8_t last_res;      /* the most recently occupied resource, -1 none */
    uint8_t deferred;     /* activations that wait for the end of the current (waiting) one (ECC2) */
    uint32_t* sp;         /* saved stack pointer while preempted or waiting */
    uint32_t events_set;  /* extended tasks */
    uint32_t events_wait;
};

/* A resource: its ceiling level and, if category-2 ISRs use it, its interrupt-level ceiling. */
struct osek_resource_cfg {
    uint8_t ceiling;     /* task level: the highest of its tasks; the top task level if an ISR uses it */
    int8_t isr_ceiling;  /* ISR level of the highest ISR that uses it, -1: tasks only */
    uint32_t isr_mask;   /* VIC sources masked while it is occupied: every ISR of level <= isr_ceiling */
};

/* A resource's owner while an ISR holds it: OSEK_OWNER_ISR + the ISR's index. */
#define OSEK_OWNER_ISR 0x100

/* A resource's run-time state. */
struct osek_resource_dyn {
    int16_t owner;      /* task index, OSEK_OWNER_ISR + ISR index, -1 free */
    uint8_t prev_prio;  /* the owning task's level before it took the resource */
    int8_t prev_res;    /* the owner's previously occupied resource (the LIFO chain) */
    uint32_t prev_mask; /* the resources' VIC mask before it was taken */
};

/* A counter: its alarm base and, for a hardware counter, the SP804 timer driving it. */
struct osek_counter_cfg {
    uint32_t maxallowedvalue, ticksperbase, mincycle;
    int8_t timer;          /* SP804 timer 0…3, -1: a software counter (IncrementCounter) */
    uint32_t tick_us;      /* timer period in TIMCLK ticks (µs) */
};

/* An alarm: its counter, action and autostart. */
struct osek_alarm_cfg {
    uint8_t counter;
    uint8_t action;           /* enum osek_alarm_action */
    uint32_t task;            /* ACTIVATETASK / SETEVENT */
    uint32_t event;           /* SETEVENT */
    void (*callback)(void);   /* ALARMCALLBACK */
    uint32_t autostart;       /* bit m: started by StartOS in mode m */
    uint32_t alarmtime, cycletime;
    uint8_t autostart_absolute; /* AUTOSTART with SetAbsAlarm semantics (ALARMTIME is a counter value) */
};

/* An alarm's run-time state. */
struct osek_alarm_dyn {
    uint8_t active;
    uint32_t expiry;
    uint32_t cycle;
};

/* An interrupt service routine: its VIC source and slot, category, body; the system counters' timer interrupts
 * are category-2 ISRs with counter >= 0 and no body. */
struct osek_isr_cfg {
    uint8_t category;     /* 1 or 2 */
    uint8_t source;       /* VIC source 0…31 */
    uint8_t vic_slot;     /* vectored slot 0…15 (0 = highest priority) */
    int8_t counter;       /* a counter's timer interrupt: the counter, else -1 */
    uint8_t level;        /* ISR level: rank of its PRIORITY among all ISRs' (0 lowest), for resource ceilings */
    uint32_t resources;   /* bit r: may occupy resource r (OIL ISR RESOURCE) */
    void (*body)(void);
    void (*vector)(void); /* the generated entry the VIC slot points to */
};

/* A ready queue of one priority level (a ring of task indices). */
struct osek_queue {
    uint8_t* slots;
    uint16_t head, count;
};

/* The whole configuration. */
struct osek_config {
    const struct osek_task_cfg* tasks;
    struct osek_task_dyn* task_dyn;
    uint32_t ntasks;
    const struct osek_resource_cfg* resources;
    struct osek_resource_dyn* resource_dyn;
    uint32_t nresources;
    const struct osek_counter_cfg* counters;
    uint32_t* counter_value;
    uint32_t ncounters;
    const struct osek_alarm_cfg* alarms;
    struct osek_alarm_dyn* alarm_dyn;
    uint32_t nalarms;
    const struct osek_isr_cfg* isrs;
    uint32_t nisrs;
    struct osek_queue* queues; /* one per level */
    uint32_t nlevels;          /* ≤ 32 */
    uint32_t queue_len;        /* slots per level */
    uint32_t isr2_sources;     /* VIC sources of category-2 ISRs (SuspendOSInterrupts masks them) */
    uint32_t nappmodes;
    uint8_t extended;          /* STATUS = EXTENDED */
    uint8_t trace;             /* TRACE = TRUE */
    void (*error_hook)(unsigned char);
    void (*pre_task_hook)(void);
    void (*post_task_hook)(void);
    void (*startup_hook)(void);
    void (*shutdown_hook)(unsigned char);
};

/* Written by oil-gen (os_cfg.c). */
extern const struct osek_config osek_cfg;

/* Entered by the generated ISR vectors (os_cfg.c). */
void osek_isr2_run(uint32_t isr);
void osek_isr1_run(uint32_t isr);

#endif
