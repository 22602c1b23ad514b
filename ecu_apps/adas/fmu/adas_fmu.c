/* adas: the LKA and ATC modules as a native FMI 2.0 co-simulation FMU — the model-in-the-loop stage of the
 * prototyping flow, swapped in for vp.fmu in a scenario (docs/adas-apps.md). Every step evaluates both
 * algorithms once on the current inputs, at the FMU's communication points. All state lives in variables, so
 * FMU state get/set is a copy. Value references follow the enums below (adas.xml.in lists them). */
#include "adas_apps/atc.h"
#include "adas_apps/lka.h"
#include "fmu_framework.h"

enum { /* Real value references */
    LANE_D_LEFT, LANE_D_RIGHT, LANE_WIDTH, ROAD_WIDTH, VEH_ROAD_ANGLE, SEG_REL_YAW, ENGINE_RPM, THROTTLE,
    LKA_ANGLE_GAIN, LKA_DISTANCE_GAIN, LKA_MAX_STEER, LKA_DEPARTURE_DIST, LKA_RELEASE_DIST,
    ATC_UPSHIFT_RPM, ATC_DOWNSHIFT_RPM, ATC_KICKDOWN_RPM, ATC_KICKDOWN_THROTTLE, ATC_START_THROTTLE, ATC_MIN_GEAR_TIME,
    STEER_ADAS, LKA_D_DIFF,
    ATC_LAST_SHIFT,
};
enum { LKA_MODE, LANE_SELECT, ATC_MAX_GEAR, GEAR_CMD, ATC_BRANCH, ATC_SHIFTS }; /* Integer value references */
enum { CLUTCH_RELEASED, ADAS_STEER_ACTIVE, LKA_INTERVENING };                  /* Boolean value references */

static const fw_variable reals[] = {
    [LANE_D_LEFT] = {.name = "lane_d_left", .causality = FW_INPUT, .real_start = -1},
    [LANE_D_RIGHT] = {.name = "lane_d_right", .causality = FW_INPUT, .real_start = -1},
    [LANE_WIDTH] = {.name = "lane_width", .causality = FW_INPUT, .real_start = -1},
    [ROAD_WIDTH] = {.name = "road_width", .causality = FW_INPUT, .real_start = -1},
    [VEH_ROAD_ANGLE] = {.name = "veh_road_angle", .causality = FW_INPUT},
    [SEG_REL_YAW] = {.name = "seg_rel_yaw", .causality = FW_INPUT},
    [ENGINE_RPM] = {.name = "engine_rpm", .causality = FW_INPUT},
    [THROTTLE] = {.name = "throttle", .causality = FW_INPUT},
    [LKA_ANGLE_GAIN] = {.name = "lka_angle_gain", .causality = FW_PARAMETER, .real_start = 1.0},
    [LKA_DISTANCE_GAIN] = {.name = "lka_distance_gain", .causality = FW_PARAMETER, .real_start = 1.0},
    [LKA_MAX_STEER] = {.name = "lka_max_steer", .causality = FW_PARAMETER, .real_start = 0.3},
    [LKA_DEPARTURE_DIST] = {.name = "lka_departure_dist", .causality = FW_PARAMETER, .real_start = 1.2},
    [LKA_RELEASE_DIST] = {.name = "lka_release_dist", .causality = FW_PARAMETER, .real_start = 1.6},
    [ATC_UPSHIFT_RPM] = {.name = "atc_upshift_rpm", .causality = FW_PARAMETER, .real_start = 3500},
    [ATC_DOWNSHIFT_RPM] = {.name = "atc_downshift_rpm", .causality = FW_PARAMETER, .real_start = 1500},
    [ATC_KICKDOWN_RPM] = {.name = "atc_kickdown_rpm", .causality = FW_PARAMETER, .real_start = 2200},
    [ATC_KICKDOWN_THROTTLE] = {.name = "atc_kickdown_throttle", .causality = FW_PARAMETER, .real_start = 0.9},
    [ATC_START_THROTTLE] = {.name = "atc_start_throttle", .causality = FW_PARAMETER, .real_start = 0.05},
    [ATC_MIN_GEAR_TIME] = {.name = "atc_min_gear_time", .causality = FW_PARAMETER, .real_start = 1.0},
    [STEER_ADAS] = {.name = "steer_adas", .causality = FW_OUTPUT},
    [LKA_D_DIFF] = {.name = "lka_d_diff", .causality = FW_OUTPUT},
    [ATC_LAST_SHIFT] = {.name = "atc_last_shift", .causality = FW_LOCAL},
};

static const fw_variable integers[] = {
    [LKA_MODE] = {.name = "lka_mode", .causality = FW_INPUT, .int_start = LKA_KEEP_CENTRE},
    [LANE_SELECT] = {.name = "lane_select", .causality = FW_INPUT, .int_start = LKA_LANE_ONGOING},
    [ATC_MAX_GEAR] = {.name = "atc_max_gear", .causality = FW_PARAMETER, .int_start = 6},
    [GEAR_CMD] = {.name = "gear_cmd", .causality = FW_OUTPUT},
    [ATC_BRANCH] = {.name = "atc_branch", .causality = FW_OUTPUT},
    [ATC_SHIFTS] = {.name = "atc_shifts", .causality = FW_OUTPUT},
};

static const fw_variable booleans[] = {
    [CLUTCH_RELEASED] = {.name = "clutch_released", .causality = FW_INPUT, .int_start = 1},
    [ADAS_STEER_ACTIVE] = {.name = "adas_steer_active", .causality = FW_OUTPUT},
    [LKA_INTERVENING] = {.name = "lka_intervening", .causality = FW_LOCAL},
};

static void lka_from(const fw_values* v, lka_params* p, lka_inputs* in)
{
    p->angle_gain = v->r[LKA_ANGLE_GAIN];
    p->distance_gain = v->r[LKA_DISTANCE_GAIN];
    p->max_steer = v->r[LKA_MAX_STEER];
    p->departure_dist = v->r[LKA_DEPARTURE_DIST];
    p->release_dist = v->r[LKA_RELEASE_DIST];
    in->lane_width = v->r[LANE_WIDTH];
    in->road_width = v->r[ROAD_WIDTH];
    in->d_left = v->r[LANE_D_LEFT];
    in->d_right = v->r[LANE_D_RIGHT];
    in->veh_road_angle = v->r[VEH_ROAD_ANGLE];
    in->seg_rel_yaw = v->r[SEG_REL_YAW];
    in->mode = v->i[LKA_MODE];
    in->lane_select = v->i[LANE_SELECT];
}

static void atc_from(const fw_values* v, atc_params* p, atc_state* s, atc_inputs* in)
{
    p->upshift_rpm = v->r[ATC_UPSHIFT_RPM];
    p->downshift_rpm = v->r[ATC_DOWNSHIFT_RPM];
    p->kickdown_rpm = v->r[ATC_KICKDOWN_RPM];
    p->kickdown_throttle = v->r[ATC_KICKDOWN_THROTTLE];
    p->start_throttle = v->r[ATC_START_THROTTLE];
    p->min_gear_time = v->r[ATC_MIN_GEAR_TIME];
    p->max_gear = v->i[ATC_MAX_GEAR];
    s->gear = v->i[GEAR_CMD];
    s->last_shift = v->r[ATC_LAST_SHIFT];
    s->branch = (atc_branch)v->i[ATC_BRANCH];
    s->shifts = (unsigned)v->i[ATC_SHIFTS];
    in->engine_rpm = v->r[ENGINE_RPM];
    in->clutch_released = v->b[CLUTCH_RELEASED] ? 1 : 0;
    in->throttle = v->r[THROTTLE];
}

/* Both algorithms on the inputs at time t. */
static void evaluate(fw_values* v, double t)
{
    lka_params lp;
    lka_inputs li;
    lka_state ls = {v->b[LKA_INTERVENING] ? 1 : 0};
    lka_from(v, &lp, &li);
    const lka_outputs lo = lka_step(&lp, &ls, &li);
    v->r[STEER_ADAS] = lo.steer;
    v->b[ADAS_STEER_ACTIVE] = lo.active ? fmi2True : fmi2False;
    v->r[LKA_D_DIFF] = lo.d_diff;
    v->b[LKA_INTERVENING] = ls.intervening ? fmi2True : fmi2False;

    atc_params ap;
    atc_state as;
    atc_inputs ai;
    atc_from(v, &ap, &as, &ai);
    v->i[GEAR_CMD] = atc_step(&ap, &as, &ai, t);
    v->r[ATC_LAST_SHIFT] = as.last_shift;
    v->i[ATC_BRANCH] = (fmi2Integer)as.branch;
    v->i[ATC_SHIFTS] = (fmi2Integer)as.shifts;
}

static void init(fw_instance* c, fw_values* v)
{
    (void)c;
    atc_state s;
    atc_init(&s, v->time);
    v->i[GEAR_CMD] = s.gear;
    v->r[ATC_LAST_SHIFT] = s.last_shift;
    v->i[ATC_BRANCH] = (fmi2Integer)s.branch;
    v->i[ATC_SHIFTS] = 0;
    v->b[LKA_INTERVENING] = fmi2False;
    v->r[STEER_ADAS] = 0;
    v->b[ADAS_STEER_ACTIVE] = fmi2False;
}

static fmi2Status step(fw_instance* c, fw_values* v, double t, double h)
{
    (void)c;
    /* The controller sees the inputs of communication point t and its commands hold over [t, t + h]. */
    (void)h;
    evaluate(v, t);
    return fmi2OK;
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
