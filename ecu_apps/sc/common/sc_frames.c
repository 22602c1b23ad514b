/* adas.dbc codec (sc_frames.h): one generic Intel-order signal writer/reader and one line per signal. */
#include "sc_frames.h"

/* A signal as adas.dbc defines it (all are Intel order, at most 16 bits). */
typedef struct {
    unsigned start, length;
    int is_signed;
    double factor, offset, minimum, maximum;
} sc_signal;

/* The raw value of `physical`, as adas::vp::dbc::signal::raw_of: clamp, round half away from zero, saturate. */
static uint32_t raw_of(const sc_signal* s, double physical)
{
    if (physical != physical) return 0; /* NaN */
    if (s->minimum < s->maximum) {
        if (physical < s->minimum) physical = s->minimum;
        if (physical > s->maximum) physical = s->maximum;
    }
    const double x = (physical - s->offset) / s->factor;
    const uint32_t mask = (1u << s->length) - 1u;
    if (s->is_signed) {
        const double half = (double)(1u << (s->length - 1));
        int32_t v;
        if (x <= -half - 0.5) v = -(int32_t)(1u << (s->length - 1));
        else if (x >= half - 0.5) v = (int32_t)(1u << (s->length - 1)) - 1;
        else v = x >= 0 ? (int32_t)(x + 0.5) : -(int32_t)(-x + 0.5);
        return (uint32_t)v & mask;
    }
    if (x <= 0) return 0;
    if (x >= (double)mask + 0.5) return mask;
    return (uint32_t)(x + 0.5);
}

static double physical_of(const sc_signal* s, uint32_t raw)
{
    const uint32_t mask = (1u << s->length) - 1u;
    raw &= mask;
    double v;
    if (s->is_signed && (raw >> (s->length - 1)) & 1u) v = (double)((int32_t)raw - (int32_t)(1u << s->length));
    else v = (double)raw;
    return v * s->factor + s->offset;
}

static void put(const sc_signal* s, double physical, uint8_t data[8])
{
    const uint32_t raw = raw_of(s, physical);
    for (unsigned i = 0; i < s->length; ++i) {
        const unsigned bit = s->start + i;
        if ((raw >> i) & 1u) data[bit / 8] |= (uint8_t)(1u << (bit % 8));
        else data[bit / 8] &= (uint8_t)~(1u << (bit % 8));
    }
}

static double get(const sc_signal* s, const uint8_t data[8])
{
    uint32_t raw = 0;
    for (unsigned i = 0; i < s->length; ++i) {
        const unsigned bit = s->start + i;
        raw |= (uint32_t)((data[bit / 8] >> (bit % 8)) & 1u) << i;
    }
    return physical_of(s, raw);
}

static void clear(uint8_t data[8])
{
    for (unsigned i = 0; i < 8; ++i) data[i] = 0;
}

/* Integer signals hold integers: the physical value read back is exact. */
static int get_int(const sc_signal* s, const uint8_t data[8]) { return (int)get(s, data); }

/* The signals of adas.dbc (start bit, length, signed, factor, offset, minimum, maximum). */
static const sc_signal steer_adas = {0, 16, 1, 0.0001, 0, -1, 1};
static const sc_signal adas_steer_active = {16, 1, 0, 1, 0, 0, 1};
static const sc_signal gear_cmd = {0, 8, 1, 1, 0, -1, 6};
static const sc_signal fwd_lka_mode = {0, 8, 0, 1, 0, 0, 2};
static const sc_signal fwd_lane_select = {8, 8, 0, 1, 0, 0, 1};
static const sc_signal lane_d_left = {0, 16, 0, 0.001, -1, -1, 64.535};
static const sc_signal lane_d_right = {16, 16, 0, 0.001, -1, -1, 64.535};
static const sc_signal lane_width = {32, 16, 0, 0.001, -1, -1, 64.535};
static const sc_signal road_width = {48, 16, 0, 0.001, -1, -1, 64.535};
static const sc_signal veh_road_angle = {0, 16, 1, 0.0001, 0, -3.2768, 3.2767};
static const sc_signal seg_rel_yaw = {16, 16, 1, 0.0001, 0, -3.2768, 3.2767};
static const sc_signal lka_mode = {0, 8, 0, 1, 0, 0, 2};
static const sc_signal lane_select = {8, 8, 0, 1, 0, 0, 1};
static const sc_signal throttle = {16, 16, 0, 0.0001, 0, 0, 1};
static const sc_signal engine_rpm = {0, 16, 0, 0.25, 0, 0, 16383.75};
static const sc_signal clutch_released = {16, 1, 0, 1, 0, 0, 1};

unsigned sc_pack_lka_steering(const sc_lka_steering* m, uint8_t data[8])
{
    clear(data);
    put(&steer_adas, m->steer_adas, data);
    put(&adas_steer_active, m->adas_steer_active, data);
    return SC_DLC_LKA_STEERING;
}

void sc_unpack_lka_steering(const uint8_t data[8], sc_lka_steering* m)
{
    m->steer_adas = get(&steer_adas, data);
    m->adas_steer_active = get_int(&adas_steer_active, data);
}

unsigned sc_pack_atc_gear(const sc_atc_gear* m, uint8_t data[8])
{
    clear(data);
    put(&gear_cmd, m->gear_cmd, data);
    return SC_DLC_ATC_GEAR;
}

void sc_unpack_atc_gear(const uint8_t data[8], sc_atc_gear* m) { m->gear_cmd = get_int(&gear_cmd, data); }

unsigned sc_pack_atc_status(const sc_atc_status* m, uint8_t data[8])
{
    clear(data);
    put(&fwd_lka_mode, m->fwd_lka_mode, data);
    put(&fwd_lane_select, m->fwd_lane_select, data);
    return SC_DLC_ATC_STATUS;
}

void sc_unpack_atc_status(const uint8_t data[8], sc_atc_status* m)
{
    m->fwd_lka_mode = get_int(&fwd_lka_mode, data);
    m->fwd_lane_select = get_int(&fwd_lane_select, data);
}

unsigned sc_pack_rbs_lane_geometry(const sc_rbs_lane_geometry* m, uint8_t data[8])
{
    clear(data);
    put(&lane_d_left, m->lane_d_left, data);
    put(&lane_d_right, m->lane_d_right, data);
    put(&lane_width, m->lane_width, data);
    put(&road_width, m->road_width, data);
    return SC_DLC_RBS_LANE_GEOMETRY;
}

void sc_unpack_rbs_lane_geometry(const uint8_t data[8], sc_rbs_lane_geometry* m)
{
    m->lane_d_left = get(&lane_d_left, data);
    m->lane_d_right = get(&lane_d_right, data);
    m->lane_width = get(&lane_width, data);
    m->road_width = get(&road_width, data);
}

unsigned sc_pack_rbs_lane_angles(const sc_rbs_lane_angles* m, uint8_t data[8])
{
    clear(data);
    put(&veh_road_angle, m->veh_road_angle, data);
    put(&seg_rel_yaw, m->seg_rel_yaw, data);
    return SC_DLC_RBS_LANE_ANGLES;
}

void sc_unpack_rbs_lane_angles(const uint8_t data[8], sc_rbs_lane_angles* m)
{
    m->veh_road_angle = get(&veh_road_angle, data);
    m->seg_rel_yaw = get(&seg_rel_yaw, data);
}

unsigned sc_pack_rbs_driver(const sc_rbs_driver* m, uint8_t data[8])
{
    clear(data);
    put(&lka_mode, m->lka_mode, data);
    put(&lane_select, m->lane_select, data);
    put(&throttle, m->throttle, data);
    return SC_DLC_RBS_DRIVER;
}

void sc_unpack_rbs_driver(const uint8_t data[8], sc_rbs_driver* m)
{
    m->lka_mode = get_int(&lka_mode, data);
    m->lane_select = get_int(&lane_select, data);
    m->throttle = get(&throttle, data);
}

unsigned sc_pack_rbs_powertrain(const sc_rbs_powertrain* m, uint8_t data[8])
{
    clear(data);
    put(&engine_rpm, m->engine_rpm, data);
    put(&clutch_released, m->clutch_released, data);
    return SC_DLC_RBS_POWERTRAIN;
}

void sc_unpack_rbs_powertrain(const uint8_t data[8], sc_rbs_powertrain* m)
{
    m->engine_rpm = get(&engine_rpm, data);
    m->clutch_released = get_int(&clutch_released, data);
}
