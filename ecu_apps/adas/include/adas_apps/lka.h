/* Lane keeping assistant (paper Algorithm 1), portable C99: the same code runs in host unit tests, in the native
 * `adas` FMU (model in the loop) and as vECU firmware (bare metal and OSEK tasks). No allocation, no libm, no I/O.
 * docs/adas-apps.md describes the algorithm, its sign conventions and its parameters. */
#ifndef ADAS_APPS_LKA_H
#define ADAS_APPS_LKA_H

#ifdef __cplusplus
extern "C" {
#endif

/* Operating modes (the driver's lka_mode signal). */
enum { LKA_OFF = 0, LKA_KEEP_CENTRE = 1, LKA_AVOID_DEPARTURE = 2 };
/* Target lane (the driver's lane_select signal). */
enum { LKA_LANE_ONGOING = 0, LKA_LANE_INCOMING = 1 };

/* What the vehicle's lane sensors and the driver say (DESIGN §4; lengths in m, angles in rad, CCW positive). */
typedef struct {
    double lane_width;     /* w_lane; -1 when not both lines are seen */
    double road_width;     /* w_road; -1 when not both road edges are seen */
    double d_left;         /* measuring point to the nearest line on the left; -1 none */
    double d_right;        /* ... on the right; -1 none */
    double veh_road_angle; /* lane direction relative to the vehicle heading */
    double seg_rel_yaw;    /* line segment heading relative to the vehicle heading */
    int mode;              /* LKA_OFF, LKA_KEEP_CENTRE, LKA_AVOID_DEPARTURE */
    int lane_select;       /* LKA_LANE_ONGOING, LKA_LANE_INCOMING */
} lka_inputs;

/* Tuning. lka_default_params() gives the values docs/adas-apps.md lists. */
typedef struct {
    double angle_gain;        /* factor on (veh_road_angle + seg_rel_yaw); Algorithm 1: 1 */
    double distance_gain;     /* factor on d_diff / w_road; Algorithm 1: 1 */
    double max_steer;         /* |steer| limit, rad (road wheel) */
    double departure_dist;    /* avoid-departure mode: intervene when a line is nearer than this, m */
    double release_dist;      /* ... and hand back when both lines are farther than this again, m */
} lka_params;

/* What lka_step() keeps between calls. Zero-initialise (or lka_init()). */
typedef struct {
    int intervening; /* avoid-departure mode is steering */
} lka_state;

typedef struct {
    double steer; /* road-wheel angle, rad, left positive */
    int active;   /* 1: steer replaces the driver's steering (adas_steer_active) */
    double d_diff; /* the distance error used, m (for traces) */
} lka_outputs;

void lka_default_params(lka_params* p);
void lka_init(lka_state* s);

/* Algorithm 1 itself: d_opt = w_lane / 2; d_diff = d_right - d_opt (ongoing lane) or d_opt - d_left (incoming);
 * steer = angle_gain * (veh_road_angle + seg_rel_yaw) - distance_gain * d_diff / w_road, normalised to [-pi, pi].
 * Returns 0 and leaves *steer alone when the inputs it needs are invalid (-1 widths/distances, w_road <= 0). */
int lka_steer_angle(const lka_params* p, const lka_inputs* in, double* steer, double* d_diff);

/* One control period: the mode logic around lka_steer_angle() and the steering limit. */
lka_outputs lka_step(const lka_params* p, lka_state* s, const lka_inputs* in);

/* Normalises an angle to [-pi, pi] (Algorithm 1, lines 9-12). */
double lka_normalize_angle(double a);

#ifdef __cplusplus
}
#endif
#endif
