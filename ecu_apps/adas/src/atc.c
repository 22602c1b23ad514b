/* Automatic transmission control: the flow chart of paper Fig. 7 (docs/adas-apps.md). */
#include "adas_apps/atc.h"

void atc_default_params(atc_params* p)
{
    p->upshift_rpm = 3500.0;
    p->downshift_rpm = 1500.0;
    p->kickdown_rpm = 2200.0;
    p->kickdown_throttle = 0.9;
    p->start_throttle = 0.05;
    p->min_gear_time = 1.0;
    p->max_gear = 6;
}

void atc_init(atc_state* s, double now)
{
    s->gear = 0;
    s->last_shift = now;
    s->branch = ATC_IDLE;
    s->shifts = 0;
}

static int command(atc_state* s, int gear, atc_branch why, double now)
{
    s->gear = gear;
    s->last_shift = now;
    s->branch = why;
    ++s->shifts;
    return gear;
}

int atc_step(const atc_params* p, atc_state* s, const atc_inputs* in, double now)
{
    /* 1. Start: from neutral at standstill into first gear once the driver asks for power. */
    if (s->gear <= 0) {
        if (in->throttle > p->start_throttle) return command(s, 1, ATC_START, now);
        s->branch = ATC_IDLE;
        return s->gear;
    }
    /* 2. A shift under way: wait until the clutch is released again. */
    if (!in->clutch_released) {
        s->branch = ATC_WAIT_CLUTCH;
        return s->gear;
    }
    /* The mandatory time in gear between two shifts (the error the paper found in SCA was breaking it). */
    if (now - s->last_shift < p->min_gear_time) {
        s->branch = ATC_WAIT_TIME;
        return s->gear;
    }
    /* 3. More power requested (overtaking): one gear down. */
    if (in->throttle >= p->kickdown_throttle && in->engine_rpm < p->kickdown_rpm && s->gear > 1)
        return command(s, s->gear - 1, ATC_KICKDOWN, now);
    /* 4. Engine speed against the thresholds; never below first gear (no unrequested neutral). */
    if (in->engine_rpm > p->upshift_rpm && s->gear < p->max_gear) return command(s, s->gear + 1, ATC_UPSHIFT, now);
    if (in->engine_rpm < p->downshift_rpm && s->gear > 1) return command(s, s->gear - 1, ATC_DOWNSHIFT, now);
    s->branch = ATC_HOLD;
    return s->gear;
}
