// driver.fmu: the FMI 2.0 co-simulation interface of the driver model (docs/driver.md). Three modes (parameter
// `mode`): model (the driver model drives), record (as model, and every output of every step goes to the drive
// log), replay (the outputs come from a drive log, row by row, checked against the time and step).
// Every failure is logged through the FMI logger and answered with fmi2Error, so adas-cosim prints it and stops.
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "adas/core/error.h"
#include "adas/driver/drive_log.h"
#include "adas/driver/driver_model.h"
#include "adas/driver/manoeuvre.h"
#include "adas/fmi/fmi2.h"

namespace {

using namespace adas::driver;

// Value references: indices into the tables below; driver.xml.in lists the same order.
enum real_vr {
    SPEED, SPEED_LIMIT, LEADER_GAP, LEADER_SPEED, TLS_DIST, LANE_D_LEFT, LANE_D_RIGHT, LANE_WIDTH, VEH_ROAD_ANGLE,
    ENGINE_RPM, YAW, EXT_THROTTLE, EXT_BRAKE, EXT_STEER,
    THROTTLE, BRAKE, STEER_DRIVER,
    SPEED_FACTOR, DEFAULT_SPEED, TIME_HEADWAY, MIN_GAP, MAX_ACCEL, COMFORT_DECEL, ACCEL_EXPONENT, STOP_MARGIN,
    THROTTLE_ACCEL, BRAKE_DECEL, SPEED_KP, WHEELBASE, PREVIEW, STEER_GAIN, HEADING_GAIN, MAX_STEER,
    LANE_WIDTH_DEFAULT, REACTION_DELAY, DRIFT_AMPLITUDE, DRIFT_PERIOD, NOISE_STD, NOISE_TIME, SHIFT_UP_RPM,
    SHIFT_DOWN_RPM, MIN_GEAR_TIME, ANGLE_GATE,
    TARGET_SPEED, ACCEL_CMD, LATERAL_ERROR, DISTANCE,
    // added later, appended so that the value references above stay: an input and a parameter
    ROUTE_LEFT, ROUTE_END_MARGIN,
    // route mode (docs/driver.md "Route mode"): inputs, parameters, locals
    X, Y, YIELD_DIST,
    FRONT_AXLE_OFFSET, MAX_LATERAL_ACCEL, LOOK_AHEAD_BASE, LOOK_AHEAD_TIME, LOOK_AHEAD_MIN, LOOK_AHEAD_MAX,
    LANE_CHANGE_TIME, LANE_CHANGE_MIN_LENGTH, LANE_CHANGE_MARGIN, LKA_OFF_BEFORE_TURN, LKA_ON_AFTER,
    PATH_OFFSET, ROUTE_LENGTH, ROUTE_PROGRESS, CURVE_SPEED,
    MAX_SPEED, LKA_OVERRIDE_OFFSET, LKA_OVERRIDE_LENGTH, // route mode parameters, appended
    N_REALS
};
enum integer_vr {
    TLS_STATE, GEAR, LANE_INDEX, EXT_LKA_MODE, EXT_LANE_SELECT, EXT_GEAR_CMD,
    LKA_MODE, LANE_SELECT, GEAR_CMD,
    SEED, MAX_GEAR, LKA_MODE_DEFAULT,
    TURNS_DONE, // route mode, a local
    N_INTEGERS
};
enum boolean_vr {
    ROAD_ANGLE_VALID, CLUTCH_RELEASED, AUTO_SHIFT, HEADING_HOLD, STOPPING_FOR_LIGHT, STOPPING_FOR_ROUTE_END,
    ROUTE_DONE, LANE_CHANGING, // route mode, locals
    N_BOOLEANS
};
enum string_vr { MODE, SOURCE, MANOEUVRES, DRIVE_LOG, SCENARIO, NET, ROUTE, VCLASS, N_STRINGS };

enum class causality { parameter, input, output, local };

/// Which causality each value reference has: what may be set when.
causality real_causality(unsigned vr)
{
    if (vr >= MAX_SPEED) return causality::parameter;
    if (vr >= PATH_OFFSET) return causality::local;
    if (vr >= FRONT_AXLE_OFFSET) return causality::parameter;
    if (vr >= X) return causality::input;
    if (vr == ROUTE_LEFT) return causality::input;
    if (vr == ROUTE_END_MARGIN) return causality::parameter;
    if (vr <= EXT_STEER) return causality::input;
    if (vr <= STEER_DRIVER) return causality::output;
    if (vr <= ANGLE_GATE) return causality::parameter;
    return causality::local;
}
causality integer_causality(unsigned vr)
{
    if (vr == TURNS_DONE) return causality::local;
    if (vr <= EXT_GEAR_CMD) return causality::input;
    if (vr <= GEAR_CMD) return causality::output;
    return causality::parameter;
}
causality boolean_causality(unsigned vr)
{
    if (vr <= CLUTCH_RELEASED) return causality::input;
    if (vr == AUTO_SHIFT || vr == HEADING_HOLD) return causality::parameter;
    return causality::local;
}

// Start values of inputs, outputs and locals; the parameters start at driver_params' defaults (reset_values), which
// driver.xml.in repeats (test_driver_fmu checks that they agree).
constexpr double real_start[N_REALS] = {0, 0, -1, 0, -1, -1, -1, -1, 0, 0, 0, 0, 0, 0}; // the inputs; the rest 0
constexpr int integer_start[N_INTEGERS] = {0, 0, -1, 1, 0, 0, 1, 0, 0};
constexpr bool boolean_start[N_BOOLEANS] = {false, true};
const char* const string_start[N_STRINGS] = {"model", "model", "", "", "", "", "", "passenger"};

/// The Real parameters and the model parameter each one sets; their start values are the model's defaults.
struct real_parameter {
    real_vr vr;
    double driver_params::*member;
};
constexpr real_parameter real_parameters[] = {
    {SPEED_FACTOR, &driver_params::speed_factor}, {DEFAULT_SPEED, &driver_params::default_speed},
    {TIME_HEADWAY, &driver_params::time_headway}, {MIN_GAP, &driver_params::min_gap},
    {MAX_ACCEL, &driver_params::max_accel}, {COMFORT_DECEL, &driver_params::comfort_decel},
    {ACCEL_EXPONENT, &driver_params::accel_exponent}, {STOP_MARGIN, &driver_params::stop_margin},
    {THROTTLE_ACCEL, &driver_params::throttle_accel}, {BRAKE_DECEL, &driver_params::brake_decel},
    {SPEED_KP, &driver_params::speed_kp}, {WHEELBASE, &driver_params::wheelbase}, {PREVIEW, &driver_params::preview},
    {STEER_GAIN, &driver_params::steer_gain}, {HEADING_GAIN, &driver_params::heading_gain},
    {MAX_STEER, &driver_params::max_steer}, {LANE_WIDTH_DEFAULT, &driver_params::lane_width},
    {REACTION_DELAY, &driver_params::reaction_delay}, {DRIFT_AMPLITUDE, &driver_params::drift_amplitude},
    {DRIFT_PERIOD, &driver_params::drift_period}, {NOISE_STD, &driver_params::noise_std},
    {NOISE_TIME, &driver_params::noise_time}, {SHIFT_UP_RPM, &driver_params::shift_up_rpm},
    {SHIFT_DOWN_RPM, &driver_params::shift_down_rpm}, {MIN_GEAR_TIME, &driver_params::min_gear_time},
    {ANGLE_GATE, &driver_params::angle_gate}, {ROUTE_END_MARGIN, &driver_params::route_end_margin},
    {FRONT_AXLE_OFFSET, &driver_params::front_axle_offset}, {MAX_LATERAL_ACCEL, &driver_params::max_lateral_accel},
    {LOOK_AHEAD_BASE, &driver_params::look_ahead_base}, {LOOK_AHEAD_TIME, &driver_params::look_ahead_time},
    {LOOK_AHEAD_MIN, &driver_params::look_ahead_min}, {LOOK_AHEAD_MAX, &driver_params::look_ahead_max},
    {LANE_CHANGE_TIME, &driver_params::lane_change_time}, {LANE_CHANGE_MIN_LENGTH, &driver_params::lane_change_min_length},
    {LANE_CHANGE_MARGIN, &driver_params::lane_change_margin}, {LKA_OFF_BEFORE_TURN, &driver_params::lka_off_before_turn},
    {LKA_ON_AFTER, &driver_params::lka_on_after}, {MAX_SPEED, &driver_params::max_speed},
    {LKA_OVERRIDE_OFFSET, &driver_params::lka_override_offset}, {LKA_OVERRIDE_LENGTH, &driver_params::lka_override_length},
};

// The co-simulation state machine (FMI 2.0 §4.2.4), as bits so a function lists where it may be called.
enum state : unsigned {
    INSTANTIATED = 1, INIT = 2, STEP_COMPLETE = 4, TERMINATED = 8, ERROR = 16,
};
constexpr unsigned AFTER_INIT = STEP_COMPLETE | TERMINATED | ERROR;

struct instance {
    std::string name;
    fmi2CallbackFunctions cb{};
    bool logging = false;
    unsigned st = INSTANTIATED;
    double r[N_REALS];
    int i[N_INTEGERS];
    bool b[N_BOOLEANS];
    std::string s[N_STRINGS];
    adas::sim_time now{};
    // prepared at the end of initialisation
    bool prepared = false;
    enum class mode_kind { model, record, replay } mode = mode_kind::model;
    bool external = false;
    std::optional<driver_model> model;
    std::unique_ptr<drive_log_writer> writer;
    drive_log replay;
    std::size_t next_row = 0;
    adas::sim_duration step{}; ///< record: the step of the log

    void reset_values()
    {
        for (unsigned k = 0; k < N_REALS; ++k) r[k] = real_start[k];
        r[ROUTE_LEFT] = -1; // unknown: no end of the route
        r[YIELD_DIST] = -1; // none
        for (unsigned k = 0; k < N_INTEGERS; ++k) i[k] = integer_start[k];
        for (unsigned k = 0; k < N_BOOLEANS; ++k) b[k] = boolean_start[k];
        for (unsigned k = 0; k < N_STRINGS; ++k) s[k] = string_start[k];
        const driver_params defaults;
        for (const auto& rp : real_parameters) r[rp.vr] = defaults.*rp.member;
        i[SEED] = static_cast<int>(defaults.seed);
        i[MAX_GEAR] = defaults.max_gear;
        i[LKA_MODE_DEFAULT] = defaults.lka_mode;
        b[AUTO_SHIFT] = defaults.auto_shift;
        b[HEADING_HOLD] = defaults.heading_hold;
        now = {};
        prepared = false;
        model.reset();
        writer.reset();
        replay = {};
        next_row = 0;
    }

    void log(fmi2Status status, const char* category, const std::string& text) const
    {
        if (!cb.logger || (status == fmi2OK && !logging)) return;
        std::string escaped; // the logger's message is a printf format
        for (char c : text) {
            if (c == '%') escaped += '%';
            escaped += c;
        }
        cb.logger(cb.componentEnvironment, name.c_str(), status, category, escaped.c_str());
    }
    fmi2Status fail(const std::string& text)
    {
        log(fmi2Error, "logStatusError", text);
        st = ERROR;
        return fmi2Error;
    }
};

bool allowed(instance* c, const char* function, unsigned states)
{
    if (!c) return false;
    if (c->st & states) return true;
    c->log(fmi2Error, "logStatusError", std::string(function) + " is not allowed in this state (FMI 2.0 call sequence)");
    return false;
}

driver_params params_of(const instance& c)
{
    driver_params p;
    for (const auto& rp : real_parameters) p.*rp.member = c.r[rp.vr];
    p.seed = static_cast<std::uint32_t>(c.i[SEED]);
    p.max_gear = c.i[MAX_GEAR];
    p.lka_mode = c.i[LKA_MODE_DEFAULT];
    p.auto_shift = c.b[AUTO_SHIFT];
    p.heading_hold = c.b[HEADING_HOLD];
    p.net = c.s[NET];
    p.route = c.s[ROUTE];
    p.vclass = c.s[VCLASS];
    for (double v : {p.max_accel, p.comfort_decel, p.throttle_accel, p.brake_decel, p.wheelbase})
        if (!(v > 0)) throw adas::error("max_accel, comfort_decel, throttle_accel, brake_decel and wheelbase must be positive");
    if (p.lka_mode < 0 || p.lka_mode > 2) throw adas::error("lka_mode_default must be 0, 1 or 2");
    return p;
}

void publish(instance& c, const drive_sample& s)
{
    c.r[THROTTLE] = s.throttle;
    c.r[BRAKE] = s.brake;
    c.r[STEER_DRIVER] = s.steer_driver;
    c.i[LKA_MODE] = s.lka_mode;
    c.i[LANE_SELECT] = s.lane_select;
    c.i[GEAR_CMD] = s.gear_cmd;
}

drive_sample external_sample(const instance& c, adas::sim_time t)
{
    drive_sample s;
    s.time = t;
    s.throttle = c.r[EXT_THROTTLE];
    s.brake = c.r[EXT_BRAKE];
    s.steer_driver = c.r[EXT_STEER];
    s.lka_mode = c.i[EXT_LKA_MODE];
    s.lane_select = c.i[EXT_LANE_SELECT];
    s.gear_cmd = c.i[EXT_GEAR_CMD];
    return s;
}

std::string seconds(adas::sim_time t)
{
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g s", adas::to_seconds(t));
    return buf;
}

std::string row_location(const drive_log& log, std::size_t row)
{
    return log.file + ":" + std::to_string(log.first_row_line + static_cast<int>(row)) + ": row " + std::to_string(row);
}

/// Reads the parameters once: opens the drive log (to write or to read) and sets the initial outputs.
void prepare(instance& c)
{
    if (c.prepared) return;
    const std::string& mode = c.s[MODE];
    if (mode == "model") c.mode = instance::mode_kind::model;
    else if (mode == "record") c.mode = instance::mode_kind::record;
    else if (mode == "replay") c.mode = instance::mode_kind::replay;
    else throw adas::error("parameter mode is '" + mode + "': use model, record or replay");
    if (c.s[SOURCE] != "model" && c.s[SOURCE] != "external")
        throw adas::error("parameter source is '" + c.s[SOURCE] + "': use model or external");
    c.external = c.s[SOURCE] == "external";
    if (c.mode != instance::mode_kind::model && c.s[DRIVE_LOG].empty())
        throw adas::error("mode " + mode + " needs the parameter drive_log (the drive log's path; adas-cosim run "
                          "--record-drive FILE or --replay FILE sets both)");

    if (c.mode == instance::mode_kind::replay) {
        c.replay = load_drive_log(c.s[DRIVE_LOG]);
        const drive_sample& first = c.replay.rows.front();
        if (first.time != c.now)
            throw adas::error(row_location(c.replay, 0) + ": the drive log starts at " + seconds(first.time) +
                              " but this run starts at " + seconds(c.now) + " (replay with the recording's start time)");
        c.next_row = 1;
        publish(c, first);
    } else {
        std::vector<manoeuvre> script;
        if (!c.s[MANOEUVRES].empty()) script = load_manoeuvres(c.s[MANOEUVRES]);
        if (c.s[NET].empty() != c.s[ROUTE].empty())
            c.log(fmi2Warning, "logStatusWarning",
                  std::string("parameter ") + (c.s[NET].empty() ? "route" : "net") + " is set but " +
                      (c.s[NET].empty() ? "net" : "route") + " is empty: route mode needs both (the driver follows the "
                      "lane lines)");
        c.model.emplace(params_of(c), std::move(script)); // route mode: reads the net and checks the route
        c.r[ROUTE_LENGTH] = c.model->diagnostics().route_length;
        if (c.mode == instance::mode_kind::record) {
            // Fail now, not at the first step, if the log cannot be written (the header needs the step: later).
            std::FILE* f = std::fopen(c.s[DRIVE_LOG].c_str(), "w");
            if (!f)
                throw adas::error("cannot create drive log " + c.s[DRIVE_LOG] + ": " + std::strerror(errno) +
                                  " (check the driver's drive_log parameter and that its directory exists)");
            std::fclose(f);
        }
        publish(c, c.external ? external_sample(c, c.now) : c.model->initial_outputs(c.now));
    }
    c.prepared = true;
}

drive_sample current_outputs(const instance& c, adas::sim_time t)
{
    drive_sample s;
    s.time = t;
    s.throttle = c.r[THROTTLE];
    s.brake = c.r[BRAKE];
    s.steer_driver = c.r[STEER_DRIVER];
    s.lka_mode = c.i[LKA_MODE];
    s.lane_select = c.i[LANE_SELECT];
    s.gear_cmd = c.i[GEAR_CMD];
    return s;
}

void do_step(instance& c, adas::sim_time t, adas::sim_duration h)
{
    if (t != c.now)
        throw adas::error("fmi2DoStep at " + seconds(t) + " but the driver is at " + seconds(c.now) +
                          " (steps must follow each other without gaps)");
    const adas::sim_time t_end = t + h;
    drive_sample out;
    if (c.mode == instance::mode_kind::replay) {
        const drive_log& log = c.replay;
        if (h != log.header.step)
            throw adas::error(log.file + ": the drive was recorded with a step of " + std::to_string(log.header.step.count()) +
                              " ns, but the driver is stepped with " + std::to_string(h.count()) +
                              " ns: replay with the recording's base step and the driver's stepMultiple");
        if (c.next_row >= log.rows.size())
            throw adas::error(log.file + ": the drive log ends at " + seconds(log.rows.back().time) + " (row " +
                              std::to_string(log.rows.size() - 1) + "), before this step to " + seconds(t_end) +
                              ": stop the replay earlier (--stop " + std::to_string(adas::to_seconds(log.rows.back().time)) +
                              ") or record a longer drive");
        out = log.rows[c.next_row];
        if (out.time != t_end)
            throw adas::error(row_location(log, c.next_row) + ": time " + std::to_string(out.time.time_since_epoch().count()) +
                              " ns, but this step ends at " + std::to_string(t_end.time_since_epoch().count()) + " ns");
        ++c.next_row;
    } else {
        driver_inputs in;
        in.speed = c.r[SPEED];
        in.speed_limit = c.r[SPEED_LIMIT];
        in.leader_gap = c.r[LEADER_GAP];
        in.leader_speed = c.r[LEADER_SPEED];
        in.tls_state = c.i[TLS_STATE];
        in.tls_dist = c.r[TLS_DIST];
        in.route_left = c.r[ROUTE_LEFT];
        in.lane_d_left = c.r[LANE_D_LEFT];
        in.lane_d_right = c.r[LANE_D_RIGHT];
        in.lane_width = c.r[LANE_WIDTH];
        in.veh_road_angle = c.r[VEH_ROAD_ANGLE];
        in.road_angle_valid = c.b[ROAD_ANGLE_VALID];
        in.lane_index = c.i[LANE_INDEX];
        in.engine_rpm = c.r[ENGINE_RPM];
        in.yaw = c.r[YAW];
        in.gear = c.i[GEAR];
        in.clutch_released = c.b[CLUTCH_RELEASED];
        in.x = c.r[X];
        in.y = c.r[Y];
        in.yield_dist = c.r[YIELD_DIST];
        out = c.model->step(t, h, in); // the model runs even for external outputs: its diagnostics stay live
        if (c.external) out = external_sample(c, t_end);
        const auto& d = c.model->diagnostics();
        c.r[TARGET_SPEED] = d.target_speed;
        c.r[ACCEL_CMD] = d.accel_cmd;
        c.r[LATERAL_ERROR] = d.lateral_error;
        c.r[DISTANCE] = d.distance;
        c.b[STOPPING_FOR_LIGHT] = d.stopping_for_light;
        c.b[STOPPING_FOR_ROUTE_END] = d.stopping_for_route_end;
        c.r[PATH_OFFSET] = d.path_offset;
        c.r[ROUTE_LENGTH] = d.route_length;
        c.r[ROUTE_PROGRESS] = d.route_progress;
        c.r[CURVE_SPEED] = d.curve_speed;
        c.b[ROUTE_DONE] = d.route_done;
        c.b[LANE_CHANGING] = d.lane_changing;
        c.i[TURNS_DONE] = d.turns_done;
        for (const auto& note : c.model->take_notes()) c.log(fmi2Warning, "logStatusWarning", note);
        if (c.mode == instance::mode_kind::record) {
            if (!c.writer) {
                // The header needs the step, known at the first step: the initial row is written with it.
                drive_log_header hd;
                hd.step = h;
                hd.scenario = c.s[SCENARIO].empty() ? "unnamed" : c.s[SCENARIO];
                hd.seed = static_cast<std::uint32_t>(c.i[SEED]);
                hd.fmu_version = std::string(FMU_MODEL_IDENTIFIER) + " " + DRIVER_VERSION + " " + FMU_GUID;
                c.writer = std::make_unique<drive_log_writer>(c.s[DRIVE_LOG], hd);
                c.step = h;
                c.writer->write(current_outputs(c, t));
            }
            if (h != c.step)
                throw adas::error("the driver is stepped with " + std::to_string(h.count()) + " ns after " +
                                  std::to_string(c.step.count()) + " ns: a drive log needs a constant step");
            c.writer->write(out);
        }
    }
    publish(c, out);
    c.now = t_end;
}

template <class F>
fmi2Status guarded(instance* c, F&& f)
{
    try {
        return f();
    } catch (const std::exception& e) {
        return c->fail(e.what());
    }
}

template <class T>
fmi2Status get_values(instance* c, const char* fn, const fmi2ValueReference vr[], size_t n, T out[], const auto& table,
                      unsigned count)
{
    if (!allowed(c, fn, INIT | AFTER_INIT)) return fmi2Error;
    return guarded(c, [&] {
        if (c->st == INIT) prepare(*c);
        for (size_t k = 0; k < n; ++k) {
            if (vr[k] >= count) return c->fail(std::string(fn) + ": no variable has value reference " + std::to_string(vr[k]));
            out[k] = static_cast<T>(table[vr[k]]);
        }
        return fmi2OK;
    });
}

template <class T, class V>
fmi2Status set_values(instance* c, const char* fn, const fmi2ValueReference vr[], size_t n, const V in[], T table[],
                      unsigned count, causality (*caus)(unsigned))
{
    if (!allowed(c, fn, INSTANTIATED | INIT | STEP_COMPLETE)) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] >= count) return c->fail(std::string(fn) + ": no variable has value reference " + std::to_string(vr[k]));
        const causality cs = caus(vr[k]);
        if (cs == causality::output || cs == causality::local)
            return c->fail(std::string(fn) + ": value reference " + std::to_string(vr[k]) + " is not an input or parameter");
        if (cs == causality::parameter && c->st == STEP_COMPLETE)
            return c->fail(std::string(fn) + ": parameters are fixed after initialisation (value reference " +
                           std::to_string(vr[k]) + ")");
        if (cs == causality::parameter) c->prepared = false; // read them again at the end of initialisation
        table[vr[k]] = static_cast<T>(in[k]);
    }
    return fmi2OK;
}

} // namespace

extern "C" {

ADAS_FMI2_EXPORT const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
ADAS_FMI2_EXPORT const char* fmi2GetVersion(void) { return fmi2Version; }

ADAS_FMI2_EXPORT fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean on, size_t, const fmi2String[])
{
    auto* c = static_cast<instance*>(comp);
    if (!c) return fmi2Error;
    c->logging = on != fmi2False;
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Component fmi2Instantiate(fmi2String name, fmi2Type type, fmi2String guid, fmi2String,
                                               const fmi2CallbackFunctions* functions, fmi2Boolean, fmi2Boolean logging)
{
    auto early = [&](const char* msg) {
        if (functions && functions->logger)
            functions->logger(functions->componentEnvironment, name ? name : "driver", fmi2Error, "logStatusError", msg);
        return nullptr;
    };
    if (!functions) return nullptr;
    if (!name || !*name) return early("fmi2Instantiate: instanceName must not be empty");
    if (type != fmi2CoSimulation) return early("fmi2Instantiate: driver supports co-simulation only");
    if (!guid || std::strcmp(guid, FMU_GUID) != 0)
        return early("fmi2Instantiate: the GUID does not match this driver binary's " FMU_GUID " (rebuild the FMU)");
    try {
        auto* c = new instance;
        c->name = name;
        c->cb = *functions;
        c->logging = logging != fmi2False;
        c->reset_values();
        return c;
    } catch (const std::exception&) {
        return early("fmi2Instantiate: out of memory");
    }
}

ADAS_FMI2_EXPORT void fmi2FreeInstance(fmi2Component comp) { delete static_cast<instance*>(comp); }

ADAS_FMI2_EXPORT fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean, fmi2Real, fmi2Real start, fmi2Boolean,
                                                fmi2Real)
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2SetupExperiment", INSTANTIATED)) return fmi2Error;
    c->now = adas::at_seconds(start);
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2EnterInitializationMode", INSTANTIATED)) return fmi2Error;
    c->st = INIT;
    // Route mode reads its net and checks its route here, so that a missing file or a wrong edge fails now
    // (prepared again at the end of initialisation if a parameter changes meanwhile).
    if (!c->s[NET].empty() && !c->s[ROUTE].empty() && c->s[MODE] != "replay")
        return guarded(c, [&] {
            prepare(*c);
            return fmi2OK;
        });
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2ExitInitializationMode", INIT)) return fmi2Error;
    return guarded(c, [&] {
        prepare(*c);
        if (c->mode == instance::mode_kind::model || c->mode == instance::mode_kind::record)
            publish(*c, c->external ? external_sample(*c, c->now) : c->model->initial_outputs(c->now));
        c->st = STEP_COMPLETE;
        return fmi2OK;
    });
}

ADAS_FMI2_EXPORT fmi2Status fmi2Terminate(fmi2Component comp)
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2Terminate", STEP_COMPLETE | ERROR)) return fmi2Error;
    c->writer.reset(); // closes the drive log
    c->st = TERMINATED;
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Status fmi2Reset(fmi2Component comp)
{
    auto* c = static_cast<instance*>(comp);
    if (!c) return fmi2Error;
    c->reset_values();
    c->st = INSTANTIATED;
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    auto* c = static_cast<instance*>(comp);
    return get_values(c, "fmi2GetReal", vr, n, v, c ? c->r : nullptr, N_REALS);
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    auto* c = static_cast<instance*>(comp);
    return get_values(c, "fmi2GetInteger", vr, n, v, c ? c->i : nullptr, N_INTEGERS);
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    auto* c = static_cast<instance*>(comp);
    return get_values(c, "fmi2GetBoolean", vr, n, v, c ? c->b : nullptr, N_BOOLEANS);
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2GetString", INIT | AFTER_INIT)) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] >= N_STRINGS) return c->fail("fmi2GetString: no variable has value reference " + std::to_string(vr[k]));
        v[k] = c->s[vr[k]].c_str();
    }
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    auto* c = static_cast<instance*>(comp);
    return set_values(c, "fmi2SetReal", vr, n, v, c ? c->r : nullptr, N_REALS, real_causality);
}
ADAS_FMI2_EXPORT fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    auto* c = static_cast<instance*>(comp);
    return set_values(c, "fmi2SetInteger", vr, n, v, c ? c->i : nullptr, N_INTEGERS, integer_causality);
}
ADAS_FMI2_EXPORT fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    auto* c = static_cast<instance*>(comp);
    return set_values(c, "fmi2SetBoolean", vr, n, v, c ? c->b : nullptr, N_BOOLEANS, boolean_causality);
}
ADAS_FMI2_EXPORT fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2SetString", INSTANTIATED | INIT)) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] >= N_STRINGS) return c->fail("fmi2SetString: no variable has value reference " + std::to_string(vr[k]));
        c->s[vr[k]] = v[k] ? v[k] : "";
        c->prepared = false; // a parameter changed during initialisation: read them again
    }
    return fmi2OK;
}

ADAS_FMI2_EXPORT fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real t, fmi2Real h, fmi2Boolean)
{
    auto* c = static_cast<instance*>(comp);
    if (!allowed(c, "fmi2DoStep", STEP_COMPLETE)) return fmi2Error;
    return guarded(c, [&] {
        do_step(*c, adas::at_seconds(t), adas::from_seconds(h));
        return fmi2OK;
    });
}

ADAS_FMI2_EXPORT fmi2Status fmi2CancelStep(fmi2Component comp)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2CancelStep: steps are synchronous") : fmi2Error;
}

ADAS_FMI2_EXPORT fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind kind, fmi2Status* value)
{
    auto* c = static_cast<instance*>(comp);
    if (!c || !value) return fmi2Error;
    if (kind != fmi2DoStepStatus) return c->fail("fmi2GetStatus: only fmi2DoStepStatus is answered");
    *value = fmi2OK;
    return fmi2OK;
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind, fmi2Real*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2GetRealStatus is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind, fmi2Integer*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2GetIntegerStatus is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind kind, fmi2Boolean* value)
{
    auto* c = static_cast<instance*>(comp);
    if (!c || !value) return fmi2Error;
    if (kind == fmi2Terminated) {
        *value = fmi2False;
        return fmi2OK;
    }
    return c->fail("fmi2GetBooleanStatus: only fmi2Terminated is answered");
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind, fmi2String*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2GetStringStatus is not supported") : fmi2Error;
}

// FMU state and derivatives: not supported (canGetAndSetFMUstate="false"; the drive log is the way to repeat a drive).
ADAS_FMI2_EXPORT fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2GetFMUstate is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2SetFMUstate is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2FreeFMUstate is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2SerializedFMUstateSize(fmi2Component comp, fmi2FMUstate, size_t*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2SerializedFMUstateSize is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2SerializeFMUstate(fmi2Component comp, fmi2FMUstate, fmi2Byte[], size_t)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2SerializeFMUstate is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2DeSerializeFMUstate(fmi2Component comp, const fmi2Byte[], size_t, fmi2FMUstate*)
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2DeSerializeFMUstate is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetDirectionalDerivative(fmi2Component comp, const fmi2ValueReference[], size_t,
                                                         const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[])
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2GetDirectionalDerivative is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2SetRealInputDerivatives(fmi2Component comp, const fmi2ValueReference[], size_t,
                                                        const fmi2Integer[], const fmi2Real[])
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2SetRealInputDerivatives is not supported") : fmi2Error;
}
ADAS_FMI2_EXPORT fmi2Status fmi2GetRealOutputDerivatives(fmi2Component comp, const fmi2ValueReference[], size_t,
                                                         const fmi2Integer[], fmi2Real[])
{
    auto* c = static_cast<instance*>(comp);
    return c ? c->fail("fmi2GetRealOutputDerivatives is not supported") : fmi2Error;
}

} // extern "C"
