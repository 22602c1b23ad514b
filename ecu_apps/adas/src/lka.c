/* Lane keeping assistant: paper Algorithm 1 plus the two operating modes (docs/adas-apps.md). */
#include "adas_apps/lka.h"

#define LKA_PI 3.14159265358979323846

void lka_default_params(lka_params* p)
{
    p->angle_gain = 1.0;
    p->distance_gain = 1.0;
    p->max_steer = 0.3;
    p->departure_dist = 1.2;
    p->release_dist = 1.6;
}

void lka_init(lka_state* s) { s->intervening = 0; }

double lka_normalize_angle(double a)
{
    while (a > LKA_PI) a -= 2.0 * LKA_PI;
    while (a < -LKA_PI) a += 2.0 * LKA_PI;
    return a;
}

int lka_steer_angle(const lka_params* p, const lka_inputs* in, double* steer, double* d_diff)
{
    if (in->lane_width <= 0 || in->road_width <= 0) return 0;
    const double d_opt = in->lane_width / 2.0;
    double diff;
    if (in->lane_select == LKA_LANE_INCOMING) {
        if (in->d_left < 0) return 0;
        diff = d_opt - in->d_left;
    } else {
        if (in->d_right < 0) return 0;
        diff = in->d_right - d_opt;
    }
    *d_diff = diff;
    *steer = lka_normalize_angle(p->angle_gain * (in->veh_road_angle + in->seg_rel_yaw) -
                                 p->distance_gain * diff / in->road_width);
    return 1;
}

static double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

lka_outputs lka_step(const lka_params* p, lka_state* s, const lka_inputs* in)
{
    lka_outputs out = {0.0, 0, 0.0};
    double steer = 0.0, diff = 0.0;
    const int valid = lka_steer_angle(p, in, &steer, &diff);
    if (in->mode == LKA_AVOID_DEPARTURE && valid) {
        /* The driver steers; the assistant takes over only near a line, until the car is well inside again. */
        const double nearest = in->d_left < in->d_right ? in->d_left : in->d_right;
        const int both_far = in->d_left > p->release_dist && in->d_right > p->release_dist;
        if (!s->intervening && nearest < p->departure_dist) s->intervening = 1;
        else if (s->intervening && both_far) s->intervening = 0;
    } else {
        s->intervening = 0;
    }
    if (!valid || in->mode == LKA_OFF || (in->mode == LKA_AVOID_DEPARTURE && !s->intervening) ||
        (in->mode != LKA_KEEP_CENTRE && in->mode != LKA_AVOID_DEPARTURE))
        return out; /* hands off: the driver's steering goes to the wheels */
    out.steer = clamp(steer, -p->max_steer, p->max_steer);
    out.active = 1;
    out.d_diff = diff;
    return out;
}
