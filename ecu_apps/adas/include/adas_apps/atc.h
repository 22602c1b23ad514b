/* Automatic transmission control (paper Fig. 7 and Sec. 4.2), portable C99: a finite-state machine over engine
 * speed, the clutch-release sensor and the driver's throttle that commands the gear. Called periodically (OSEK
 * alarm) or whenever new inputs arrive (CAN receive interrupt); it measures its own wait times from `now`.
 * docs/adas-apps.md has the flow chart as a table, the thresholds and their defaults. */
#ifndef ADAS_APPS_ATC_H
#define ADAS_APPS_ATC_H

#ifdef __cplusplus
extern "C" {
#endif

/* What the last atc_step() did (its branch of the flow chart). */
typedef enum {
    ATC_IDLE = 0,         /* standstill in neutral, no throttle */
    ATC_START = 1,        /* neutral -> first gear on throttle */
    ATC_WAIT_CLUTCH = 2,  /* a shift is in progress (clutch not released): wait */
    ATC_WAIT_TIME = 3,    /* minimum time in gear not over: wait */
    ATC_KICKDOWN = 4,     /* more power requested: one gear down */
    ATC_UPSHIFT = 5,      /* engine speed above the upper threshold */
    ATC_DOWNSHIFT = 6,    /* engine speed below the lower threshold */
    ATC_HOLD = 7          /* engine speed within the bounds (or no gear to go to) */
} atc_branch;

typedef struct {
    double upshift_rpm;     /* shift up above this engine speed, 1/min */
    double downshift_rpm;   /* shift down below this, 1/min */
    double kickdown_rpm;    /* kick down below this engine speed ... */
    double kickdown_throttle; /* ... when the throttle is at least this (0..1) */
    double start_throttle;  /* leave neutral into first gear when the throttle exceeds this */
    double min_gear_time;   /* seconds in a gear before the next shift (the paper's mandatory wait) */
    int max_gear;           /* highest forward gear */
} atc_params;

typedef struct {
    int gear;               /* commanded gear: 0 neutral (before the start), 1..max_gear */
    double last_shift;      /* time of the last command, s */
    atc_branch branch;      /* what the last step did */
    unsigned shifts;        /* commands issued so far */
} atc_state;

typedef struct {
    double engine_rpm;      /* 1/min */
    int clutch_released;    /* 1: no shift in progress */
    double throttle;        /* 0..1 */
} atc_inputs;

void atc_default_params(atc_params* p);
/* Starts in neutral; `now` is the current time in s. */
void atc_init(atc_state* s, double now);
/* One evaluation at time `now` (s, non-decreasing). Returns the gear to command. */
int atc_step(const atc_params* p, atc_state* s, const atc_inputs* in, double now);

#ifdef __cplusplus
}
#endif
#endif
