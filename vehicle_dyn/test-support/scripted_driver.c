/* scripted_driver: a simple lane-following driver for scenarios and tests until the real driver model exists
 * (docs/vehicle.md "Scripted driver"). Each step it reads the vehicle's lane sensors and speed and writes
 *   steer_driver  pure pursuit to the lane centre at the camera's preview point:
 *                 y = (lane_d_left − lane_d_right)/2 + preview·tan(veh_road_angle)  (lane centre, left positive)
 *                 δ = atan(2·wheelbase·y / (x² + y²)),  x = wheelbase + preview (distance from the rear axle)
 *                 holding the last angle while no line is seen;
 *   throttle/brake  a PI speed controller to target_speed, capped by the speed_limit input when it is > 0 and by a
 *                 simple gap keeper behind a leader (leader_gap >= 0): v ≤ leader_speed + 0.3·(gap − min_gap −
 *                 time_gap·speed); and by √(2·b·d) before the end of the route (route_left − route_end_margin = d,
 *                 b = 1.5 m/s²: a comfortable stop there, held);
 *   gear_cmd      1 from N when it should move, then up at shift_up_rpm and down at shift_down_rpm, only when the
 *                 clutch is released and at least min_gear_time has passed since the last command.
 * All state lives in variables (locals), so FMU state get/set is a copy. */
#include <math.h>

#include "fmu_framework.h"

enum { /* Real value references */
    SPEED, LANE_D_LEFT, LANE_D_RIGHT, VEH_ROAD_ANGLE, ENGINE_RPM, SPEED_LIMIT, LEADER_GAP, LEADER_SPEED,
    TARGET_SPEED, TIME_GAP, MIN_GAP, WHEELBASE, PREVIEW, LANE_WIDTH, MAX_STEER, KP, KI, SHIFT_UP_RPM, SHIFT_DOWN_RPM, MIN_GEAR_TIME,
    START_TIME,
    THROTTLE, BRAKE, STEER_DRIVER,
    INTEGRAL, NEXT_SHIFT_TIME, LATERAL_ERROR,
    ROUTE_LEFT, ROUTE_END_MARGIN, /* appended later: the value references above stay */
};
enum { GEAR, MAX_GEAR, GEAR_CMD };            /* Integer value references */
enum { CLUTCH_RELEASED, ROAD_ANGLE_VALID };   /* Boolean value references */

static const fw_variable reals[] = {
    [SPEED] = {.name = "speed", .causality = FW_INPUT},
    [LANE_D_LEFT] = {.name = "lane_d_left", .causality = FW_INPUT, .real_start = -1},
    [LANE_D_RIGHT] = {.name = "lane_d_right", .causality = FW_INPUT, .real_start = -1},
    [VEH_ROAD_ANGLE] = {.name = "veh_road_angle", .causality = FW_INPUT},
    [ENGINE_RPM] = {.name = "engine_rpm", .causality = FW_INPUT},
    [SPEED_LIMIT] = {.name = "speed_limit", .causality = FW_INPUT, .real_start = 0},
    [LEADER_GAP] = {.name = "leader_gap", .causality = FW_INPUT, .real_start = -1},
    [LEADER_SPEED] = {.name = "leader_speed", .causality = FW_INPUT, .real_start = 0},
    [TARGET_SPEED] = {.name = "target_speed", .causality = FW_PARAMETER, .real_start = 20},
    [TIME_GAP] = {.name = "time_gap", .causality = FW_PARAMETER, .real_start = 1.8},
    [MIN_GAP] = {.name = "min_gap", .causality = FW_PARAMETER, .real_start = 5},
    [WHEELBASE] = {.name = "wheelbase", .causality = FW_PARAMETER, .real_start = 2.65},
    [PREVIEW] = {.name = "preview", .causality = FW_PARAMETER, .real_start = 10},
    [LANE_WIDTH] = {.name = "lane_width", .causality = FW_PARAMETER, .real_start = 3.5},
    [MAX_STEER] = {.name = "max_steer", .causality = FW_PARAMETER, .real_start = 0.5},
    [KP] = {.name = "kp", .causality = FW_PARAMETER, .real_start = 0.25},
    [KI] = {.name = "ki", .causality = FW_PARAMETER, .real_start = 0.05},
    [SHIFT_UP_RPM] = {.name = "shift_up_rpm", .causality = FW_PARAMETER, .real_start = 4500},
    [SHIFT_DOWN_RPM] = {.name = "shift_down_rpm", .causality = FW_PARAMETER, .real_start = 1600},
    [MIN_GEAR_TIME] = {.name = "min_gear_time", .causality = FW_PARAMETER, .real_start = 1.0},
    [START_TIME] = {.name = "start_time", .causality = FW_PARAMETER, .real_start = 0},
    [THROTTLE] = {.name = "throttle", .causality = FW_OUTPUT},
    [BRAKE] = {.name = "brake", .causality = FW_OUTPUT},
    [STEER_DRIVER] = {.name = "steer_driver", .causality = FW_OUTPUT},
    [INTEGRAL] = {.name = "speed_error_integral", .causality = FW_LOCAL},
    [NEXT_SHIFT_TIME] = {.name = "next_shift_time", .causality = FW_LOCAL},
    [LATERAL_ERROR] = {.name = "lateral_error", .causality = FW_OUTPUT},
    [ROUTE_LEFT] = {.name = "route_left", .causality = FW_INPUT, .real_start = -1},
    [ROUTE_END_MARGIN] = {.name = "route_end_margin", .causality = FW_PARAMETER, .real_start = 5},
};

static const fw_variable integers[] = {
    [GEAR] = {.name = "gear", .causality = FW_INPUT},
    [MAX_GEAR] = {.name = "max_gear", .causality = FW_PARAMETER, .int_start = 6},
    [GEAR_CMD] = {.name = "gear_cmd", .causality = FW_OUTPUT},
};

static const fw_variable booleans[] = {
    [CLUTCH_RELEASED] = {.name = "clutch_released", .causality = FW_INPUT, .int_start = 1},
    [ROAD_ANGLE_VALID] = {.name = "road_angle_valid", .causality = FW_INPUT},
};

static double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

static void steer(fw_values* v)
{
    const double dl = v->r[LANE_D_LEFT], dr = v->r[LANE_D_RIGHT], w = v->r[LANE_WIDTH];
    double centre; /* lane centre relative to the measuring point, left positive */
    if (dl >= 0 && dr >= 0) centre = 0.5 * (dl - dr);
    else if (dr >= 0) centre = dr - 0.5 * w;
    else if (dl >= 0) centre = 0.5 * w - dl;
    else return; /* nothing seen: hold the wheel */
    const double angle = v->b[ROAD_ANGLE_VALID] ? v->r[VEH_ROAD_ANGLE] : 0.0;
    const double y = centre + v->r[PREVIEW] * tan(angle);
    const double x = v->r[WHEELBASE] + v->r[PREVIEW];
    v->r[LATERAL_ERROR] = -centre;
    v->r[STEER_DRIVER] = clamp(atan(2.0 * v->r[WHEELBASE] * y / (x * x + y * y)), -v->r[MAX_STEER], v->r[MAX_STEER]);
}

static void drive(fw_values* v, double t, double h)
{
    double target = t < v->r[START_TIME] ? 0.0 : v->r[TARGET_SPEED];
    if (v->r[SPEED_LIMIT] > 0 && v->r[SPEED_LIMIT] < target) target = v->r[SPEED_LIMIT];
    if (v->r[LEADER_GAP] >= 0) {
        const double wanted = v->r[MIN_GAP] + v->r[TIME_GAP] * v->r[SPEED];
        const double follow = v->r[LEADER_SPEED] + 0.3 * (v->r[LEADER_GAP] - wanted);
        if (follow < target) target = follow > 0 ? follow : 0;
    }
    if (v->r[ROUTE_LEFT] >= 0) {
        /* the end of the route: the speed from which 1.5 m/s² stops the car route_end_margin before it */
        const double d = v->r[ROUTE_LEFT] - v->r[ROUTE_END_MARGIN];
        const double stop = d > 0.5 ? sqrt(2.0 * 1.5 * d) : 0.0; /* the last half metre: stop */
        if (stop < target) target = stop;
    }
    const double e = target - v->r[SPEED];
    const double p = v->r[KP] * e;
    /* anti-windup: integrate only while the proportional part alone does not saturate the pedals */
    if (p < 1.0 && p > -1.0) v->r[INTEGRAL] = clamp(v->r[INTEGRAL] + e * h, -40.0, 40.0);
    const double u = p + v->r[KI] * v->r[INTEGRAL];
    v->r[THROTTLE] = clamp(u, 0.0, 1.0);
    v->r[BRAKE] = u < -0.1 ? clamp(-0.5 * u, 0.0, 1.0) : 0.0;
    if (target <= 0 && v->r[SPEED] < 0.5) { /* hold the car at rest */
        v->r[THROTTLE] = 0;
        v->r[BRAKE] = 0.3;
        v->r[INTEGRAL] = 0;
    }
}

static void shift(fw_values* v, double t)
{
    const int gear = v->i[GEAR];
    if (!v->b[CLUTCH_RELEASED]) return; /* a shift is under way */
    if (v->i[GEAR_CMD] != gear) {
        /* commanded but not engaged: the vehicle rejected it (gear_status); give up after a second */
        if (t >= v->r[NEXT_SHIFT_TIME]) v->i[GEAR_CMD] = gear;
        return;
    }
    if (t < v->r[NEXT_SHIFT_TIME]) return;
    int cmd = gear;
    if (gear == 0) {
        if (v->r[THROTTLE] > 0) cmd = 1;
    } else if (gear > 0 && v->r[ENGINE_RPM] > v->r[SHIFT_UP_RPM] && gear < v->i[MAX_GEAR]) {
        cmd = gear + 1;
    } else if (gear > 1 && v->r[ENGINE_RPM] < v->r[SHIFT_DOWN_RPM]) {
        cmd = gear - 1;
    }
    if (cmd != gear) {
        v->i[GEAR_CMD] = cmd;
        v->r[NEXT_SHIFT_TIME] = t + v->r[MIN_GEAR_TIME]; /* the earliest time of the next command */
    }
}

static fmi2Status step(fw_instance* c, fw_values* v, double t, double h)
{
    (void)c;
    steer(v);
    drive(v, t, h);
    shift(v, t);
    return fmi2OK;
}

static void init(fw_instance* c, fw_values* v)
{
    (void)c;
    v->i[GEAR_CMD] = v->i[GEAR];
}

const fw_model fw_this_model = {
    .reals = reals,
    .n_reals = sizeof reals / sizeof reals[0],
    .integers = integers,
    .n_integers = sizeof integers / sizeof integers[0],
    .booleans = booleans,
    .n_booleans = sizeof booleans / sizeof booleans[0],
    .init = init,
    .step = step,
};
