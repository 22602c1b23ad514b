// scripted_ego: a native FMI 2.0 co-simulation FMU around ego_script (docs/traffic.md, "Scripted ego"). It drives
// x, y, yaw, speed along the ego path of a network so that the traffic FMU can be run without the ODE vehicle.
// Self-contained FMI glue (the test-FMU framework keeps all state in variables; this FMU also holds a path).
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <exception>
#include <memory>
#include <optional>
#include <string>

#include "adas/fmi/fmi2.h"
#include "ego_script.h"

namespace {

using adas::traffic::ego_path;
using adas::traffic::ego_script;
using adas::traffic::ego_script_inputs;
using adas::traffic::ego_script_params;

// Value references (modelDescription: scripted_ego.xml.in).
enum real_vr : unsigned {
    R_X, R_Y, R_YAW, R_SPEED, R_S,                            // outputs
    R_LEADER_GAP, R_LEADER_SPEED, R_TLS_DIST,                 // inputs
    R_SPEED_FACTOR, R_ACCEL, R_DECEL, R_START_S, R_START_SPEED, R_STOP_TIME, R_STOP_DURATION, R_TIME_GAP, // parameters
    N_REALS
};
enum integer_vr : unsigned { I_TLS_STATE, N_INTEGERS };
enum boolean_vr : unsigned { B_DONE, B_OBEY_TLS, B_FOLLOW_LEADER, N_BOOLEANS };
enum string_vr : unsigned { S_PATH, N_STRINGS };

enum class mode { instantiated, initialization, stepping, terminated, error };

struct instance {
    std::string name;
    fmi2CallbackFunctions cb{};
    bool logging = false;
    std::string resource_dir;
    mode m = mode::instantiated;
    double time = 0;

    double reals[N_REALS] = {0, 0, 0, 0, 0, -1, 0, -1, 1.0, 1.5, 3.0, 0, 0, -1, 0, 1.2};
    fmi2Integer integers[N_INTEGERS] = {0};
    fmi2Boolean booleans[N_BOOLEANS] = {fmi2False, fmi2True, fmi2True};
    std::string path = "city";

    std::string loaded_path; ///< the path parameter the loaded ego_path came from
    std::optional<ego_path> path_data;
    std::unique_ptr<ego_script> script;

    void log(fmi2Status s, const char* category, const char* fmt, ...) __attribute__((format(printf, 4, 5)))
    {
        if (!cb.logger || (s == fmi2OK && !logging)) return;
        char text[1024];
        va_list args;
        va_start(args, fmt);
        std::vsnprintf(text, sizeof text, fmt, args);
        va_end(args);
        std::string safe; // the logger's message is itself a format string
        for (const char* p = text; *p; ++p) {
            if (*p == '%') safe += '%';
            safe += *p;
        }
        cb.logger(cb.componentEnvironment, name.c_str(), s, category, safe.c_str());
    }

    /// Where the `path` parameter points: a built-in name is resources/<name>.ego_path.csv.
    std::string path_file() const
    {
        if (path.find('/') == std::string::npos && path.find(".csv") == std::string::npos)
            return resource_dir + "/" + path + ".ego_path.csv";
        return path;
    }

    /// (Re)builds the script from the current parameters; the outputs then show its start pose.
    void build()
    {
        if (!path_data || loaded_path != path) {
            path_data = ego_path::load(path_file());
            loaded_path = path;
        }
        ego_script_params p;
        p.speed_factor = reals[R_SPEED_FACTOR];
        p.accel = reals[R_ACCEL];
        p.decel = reals[R_DECEL];
        p.start_s = reals[R_START_S];
        p.start_speed = reals[R_START_SPEED];
        p.stop_time = reals[R_STOP_TIME];
        p.stop_duration = reals[R_STOP_DURATION];
        p.time_gap = reals[R_TIME_GAP];
        p.obey_tls = booleans[B_OBEY_TLS];
        p.follow_leader = booleans[B_FOLLOW_LEADER];
        script = std::make_unique<ego_script>(*path_data, p);
        publish();
    }

    void publish()
    {
        reals[R_X] = script->x();
        reals[R_Y] = script->y();
        reals[R_YAW] = script->yaw();
        reals[R_SPEED] = script->speed();
        reals[R_S] = script->s();
        booleans[B_DONE] = script->done();
    }

    /// Runs f, turning exceptions into a logged fmi2Error.
    template <class F>
    fmi2Status guarded(const char* function, F&& f)
    {
        try {
            f();
            return fmi2OK;
        } catch (const std::exception& e) {
            log(fmi2Error, "logStatusError", "%s: %s", function, e.what());
            return fmi2Error;
        }
    }
};

std::string decode_file_uri(const char* uri)
{
    if (!uri) return {};
    std::string u = uri;
    if (u.rfind("file://", 0) == 0) u = u.substr(7);
    else if (u.rfind("file:", 0) == 0) u = u.substr(5);
    std::string out;
    for (std::size_t i = 0; i < u.size(); ++i) {
        if (u[i] == '%' && i + 2 < u.size()) {
            out += static_cast<char>(std::stoi(u.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += u[i];
        }
    }
    while (out.size() > 1 && out.back() == '/') out.pop_back();
    return out;
}

instance* as_instance(fmi2Component c) { return static_cast<instance*>(c); }

bool bad_state(instance* c, const char* function, std::initializer_list<mode> allowed)
{
    if (!c) return true;
    for (mode m : allowed)
        if (c->m == m) return false;
    c->log(fmi2Error, "logStatusError", "%s: not allowed in this state", function);
    return true;
}

/// During initialisation the outputs follow the parameters, so the master can propagate the start pose.
void refresh_for_get(instance* c)
{
    if (c->m == mode::initialization) c->build();
}

template <class T>
fmi2Status get(instance* c, const char* function, const fmi2ValueReference vr[], std::size_t n, T out[], const T* table,
               unsigned size)
{
    if (bad_state(c, function, {mode::initialization, mode::stepping, mode::terminated, mode::error})) return fmi2Error;
    return c->guarded(function, [&] {
        refresh_for_get(c);
        for (std::size_t i = 0; i < n; ++i) {
            if (vr[i] >= size) throw std::runtime_error("unknown value reference " + std::to_string(vr[i]));
            out[i] = table[vr[i]];
        }
    });
}

template <class T>
fmi2Status set(instance* c, const char* function, const fmi2ValueReference vr[], std::size_t n, const T in[], T* table,
               unsigned size)
{
    if (bad_state(c, function, {mode::instantiated, mode::initialization, mode::stepping})) return fmi2Error;
    return c->guarded(function, [&] {
        for (std::size_t i = 0; i < n; ++i) {
            if (vr[i] >= size) throw std::runtime_error("unknown value reference " + std::to_string(vr[i]));
            table[vr[i]] = in[i];
        }
    });
}

} // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t, const fmi2String[])
{
    if (!c) return fmi2Error;
    as_instance(c)->logging = loggingOn;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions, fmi2Boolean,
                              fmi2Boolean loggingOn)
{
    if (!functions || !instanceName || fmuType != fmi2CoSimulation) return nullptr;
    auto* c = new (std::nothrow) instance;
    if (!c) return nullptr;
    c->name = instanceName;
    c->cb = *functions;
    c->logging = loggingOn;
    if (!fmuGUID || std::strcmp(fmuGUID, FMU_GUID) != 0) {
        c->log(fmi2Error, "logStatusError", "fmi2Instantiate: wrong GUID %s, expected %s", fmuGUID ? fmuGUID : "(null)",
               FMU_GUID);
        delete c;
        return nullptr;
    }
    c->resource_dir = decode_file_uri(fmuResourceLocation);
    return c;
}

void fmi2FreeInstance(fmi2Component c) { delete as_instance(c); }

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean, fmi2Real, fmi2Real startTime, fmi2Boolean, fmi2Real)
{
    if (bad_state(as_instance(c), "fmi2SetupExperiment", {mode::instantiated})) return fmi2Error;
    as_instance(c)->time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    if (bad_state(as_instance(c), "fmi2EnterInitializationMode", {mode::instantiated})) return fmi2Error;
    as_instance(c)->m = mode::initialization;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    instance* i = as_instance(c);
    if (bad_state(i, "fmi2ExitInitializationMode", {mode::initialization})) return fmi2Error;
    const fmi2Status s = i->guarded("fmi2ExitInitializationMode", [&] { i->build(); });
    i->m = s == fmi2OK ? mode::stepping : mode::error;
    if (s == fmi2OK)
        i->log(fmi2OK, "logAll", "path %s: %.0f m, starting at s = %.1f m", i->path_file().c_str(),
               i->path_data->length(), i->script->s());
    return s;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    // also from initialisation: a master ends every instance when another one fails to initialise
    if (bad_state(as_instance(c), "fmi2Terminate", {mode::initialization, mode::stepping, mode::error}))
        return fmi2Error;
    as_instance(c)->m = mode::terminated;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    instance* i = as_instance(c);
    if (!i) return fmi2Error;
    instance fresh;
    fresh.name = i->name;
    fresh.cb = i->cb;
    fresh.logging = i->logging;
    fresh.resource_dir = i->resource_dir;
    *i = std::move(fresh);
    return fmi2OK;
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Real v[])
{
    instance* i = as_instance(c);
    return get(i, "fmi2GetReal", vr, n, v, i ? i->reals : nullptr, N_REALS);
}
fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Integer v[])
{
    instance* i = as_instance(c);
    return get(i, "fmi2GetInteger", vr, n, v, i ? i->integers : nullptr, N_INTEGERS);
}
fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2Boolean v[])
{
    instance* i = as_instance(c);
    return get(i, "fmi2GetBoolean", vr, n, v, i ? i->booleans : nullptr, N_BOOLEANS);
}
fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, fmi2String v[])
{
    instance* i = as_instance(c);
    if (bad_state(i, "fmi2GetString", {mode::initialization, mode::stepping, mode::terminated, mode::error}))
        return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] != S_PATH) return fmi2Error;
        v[k] = i->path.c_str();
    }
    return fmi2OK;
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Real v[])
{
    instance* i = as_instance(c);
    return set(i, "fmi2SetReal", vr, n, v, i ? i->reals : nullptr, N_REALS);
}
fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Integer v[])
{
    instance* i = as_instance(c);
    return set(i, "fmi2SetInteger", vr, n, v, i ? i->integers : nullptr, N_INTEGERS);
}
fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2Boolean v[])
{
    instance* i = as_instance(c);
    return set(i, "fmi2SetBoolean", vr, n, v, i ? i->booleans : nullptr, N_BOOLEANS);
}
fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t n, const fmi2String v[])
{
    instance* i = as_instance(c);
    if (bad_state(i, "fmi2SetString", {mode::instantiated, mode::initialization})) return fmi2Error;
    for (size_t k = 0; k < n; ++k) {
        if (vr[k] != S_PATH || !v[k]) return fmi2Error;
        i->path = v[k];
    }
    return fmi2OK;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real t, fmi2Real h, fmi2Boolean)
{
    instance* i = as_instance(c);
    if (bad_state(i, "fmi2DoStep", {mode::stepping})) return fmi2Error;
    ego_script_inputs in;
    in.leader_gap = i->reals[R_LEADER_GAP];
    in.leader_speed = i->reals[R_LEADER_SPEED];
    in.tls_dist = i->reals[R_TLS_DIST];
    in.tls_state = i->integers[I_TLS_STATE];
    i->script->step(t, h, in);
    i->publish();
    i->time = t + h;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component) { return fmi2Error; }

fmi2Status fmi2GetStatus(fmi2Component, const fmi2StatusKind, fmi2Status*) { return fmi2Discard; }
fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value)
{
    if (!c || s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = as_instance(c)->time;
    return fmi2OK;
}
fmi2Status fmi2GetIntegerStatus(fmi2Component, const fmi2StatusKind, fmi2Integer*) { return fmi2Discard; }
fmi2Status fmi2GetBooleanStatus(fmi2Component, const fmi2StatusKind, fmi2Boolean*) { return fmi2Discard; }
fmi2Status fmi2GetStringStatus(fmi2Component, const fmi2StatusKind, fmi2String*) { return fmi2Discard; }

// Not supported (modelDescription says so): FMU state, directional derivatives, input derivatives.
fmi2Status fmi2GetFMUstate(fmi2Component, fmi2FMUstate*) { return fmi2Error; }
fmi2Status fmi2SetFMUstate(fmi2Component, fmi2FMUstate) { return fmi2Error; }
fmi2Status fmi2FreeFMUstate(fmi2Component, fmi2FMUstate*) { return fmi2Error; }
fmi2Status fmi2SerializedFMUstateSize(fmi2Component, fmi2FMUstate, size_t*) { return fmi2Error; }
fmi2Status fmi2SerializeFMUstate(fmi2Component, fmi2FMUstate, fmi2Byte[], size_t) { return fmi2Error; }
fmi2Status fmi2DeSerializeFMUstate(fmi2Component, const fmi2Byte[], size_t, fmi2FMUstate*) { return fmi2Error; }
fmi2Status fmi2GetDirectionalDerivative(fmi2Component, const fmi2ValueReference[], size_t, const fmi2ValueReference[],
                                        size_t, const fmi2Real[], fmi2Real[])
{
    return fmi2Error;
}
fmi2Status fmi2SetRealInputDerivatives(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[])
{
    return fmi2Error;
}
fmi2Status fmi2GetRealOutputDerivatives(fmi2Component, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[])
{
    return fmi2Error;
}

} // extern "C"
