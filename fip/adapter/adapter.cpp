// The generic FIP adapter FMU: the FMI 2.0 co-simulation API of every tool FMU. The same binary is copied into each
// tool FMU as binaries/linux64/<modelIdentifier>.so; what it couples to comes from the FMU's resources/fip.json.
// Every function is a thin shell around adapter::instance that lets no exception escape into the importer's C code.
#include "adapter_instance.h"

using adas::fip::adapter::instance;

namespace {

instance* self(fmi2Component c) { return static_cast<instance*>(c); }

/// Runs `f` on the instance; a NULL component or an escaping exception answers fmi2Error.
template <class F>
fmi2Status guarded(fmi2Component c, const char* function, F&& f) noexcept
{
    if (!c) return fmi2Error;
    try {
        return f(*self(c));
    } catch (const std::exception& e) {
        try {
            self(c)->log(fmi2Error, "logStatusError", std::string(function) + ": " + e.what());
        } catch (...) {
        }
    } catch (...) {
    }
    return fmi2Error;
}

} // namespace

extern "C" {

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return guarded(c, "fmi2SetDebugLogging",
                   [&](instance& a) { return a.set_debug_logging(loggingOn != fmi2False, nCategories, categories); });
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)visible; // a tool shows its own window (e.g. sumo-gui) when its command line says so
    return instance::create(instanceName, fmuType, fmuGUID, fmuResourceLocation, functions, loggingOn);
}

void fmi2FreeInstance(fmi2Component c)
{
    try {
        delete self(c);
    } catch (...) { // a destructor that throws would terminate the importer
    }
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance, fmi2Real startTime,
                               fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    return guarded(c, "fmi2SetupExperiment", [&](instance& a) {
        return a.setup_experiment(toleranceDefined != fmi2False, tolerance, startTime, stopTimeDefined != fmi2False,
                                  stopTime);
    });
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    return guarded(c, "fmi2EnterInitializationMode", [](instance& a) { return a.enter_initialization_mode(); });
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    return guarded(c, "fmi2ExitInitializationMode", [](instance& a) { return a.exit_initialization_mode(); });
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    return guarded(c, "fmi2Terminate", [](instance& a) { return a.terminate(); });
}

fmi2Status fmi2Reset(fmi2Component c)
{
    return guarded(c, "fmi2Reset", [](instance& a) { return a.reset(); });
}

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    return guarded(c, "fmi2GetReal", [&](instance& a) { return a.get_real(vr, nvr, value); });
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    return guarded(c, "fmi2GetInteger", [&](instance& a) { return a.get_integer(vr, nvr, value); });
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    return guarded(c, "fmi2GetBoolean", [&](instance& a) { return a.get_boolean(vr, nvr, value); });
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    return guarded(c, "fmi2GetString", [&](instance& a) { return a.get_string(vr, nvr, value); });
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    return guarded(c, "fmi2SetReal", [&](instance& a) { return a.set_real(vr, nvr, value); });
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    return guarded(c, "fmi2SetInteger", [&](instance& a) { return a.set_integer(vr, nvr, value); });
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    return guarded(c, "fmi2SetBoolean", [&](instance& a) { return a.set_boolean(vr, nvr, value); });
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    return guarded(c, "fmi2SetString", [&](instance& a) { return a.set_string(vr, nvr, value); });
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* state)
{
    return guarded(c, "fmi2GetFMUstate", [&](instance& a) { return a.get_fmu_state(state); });
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    return guarded(c, "fmi2SetFMUstate", [&](instance& a) { return a.set_fmu_state(state); });
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* state)
{
    return guarded(c, "fmi2FreeFMUstate", [&](instance& a) { return a.free_fmu_state(state); });
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate, size_t*)
{
    return guarded(c, "fmi2SerializedFMUstateSize", [](instance& a) {
        return a.unsupported("fmi2SerializedFMUstateSize", "a tool's state lives in the tool process");
    });
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate, fmi2Byte[], size_t)
{
    return guarded(c, "fmi2SerializeFMUstate", [](instance& a) {
        return a.unsupported("fmi2SerializeFMUstate", "a tool's state lives in the tool process");
    });
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte[], size_t, fmi2FMUstate*)
{
    return guarded(c, "fmi2DeSerializeFMUstate", [](instance& a) {
        return a.unsupported("fmi2DeSerializeFMUstate", "a tool's state lives in the tool process");
    });
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference[], size_t,
                                        const fmi2ValueReference[], size_t, const fmi2Real[], fmi2Real[])
{
    return guarded(c, "fmi2GetDirectionalDerivative", [](instance& a) {
        return a.unsupported("fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
    });
}

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                       const fmi2Real[])
{
    return guarded(c, "fmi2SetRealInputDerivatives", [](instance& a) {
        return a.unsupported("fmi2SetRealInputDerivatives", "canInterpolateInputs is false");
    });
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference[], size_t, const fmi2Integer[],
                                        fmi2Real[])
{
    return guarded(c, "fmi2GetRealOutputDerivatives", [](instance& a) {
        return a.unsupported("fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
    });
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    return guarded(c, "fmi2DoStep",
                   [&](instance& a) { return a.do_step(currentCommunicationPoint, communicationStepSize); });
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return guarded(c, "fmi2CancelStep", [](instance& a) { return a.cancel_step(); });
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value)
{
    return guarded(c, "fmi2GetStatus", [&](instance& a) { return a.get_status(s, value); });
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value)
{
    return guarded(c, "fmi2GetRealStatus", [&](instance& a) { return a.get_real_status(s, value); });
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value)
{
    return guarded(c, "fmi2GetIntegerStatus", [&](instance& a) { return a.get_integer_status(s, value); });
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value)
{
    return guarded(c, "fmi2GetBooleanStatus", [&](instance& a) { return a.get_boolean_status(s, value); });
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value)
{
    return guarded(c, "fmi2GetStringStatus", [&](instance& a) { return a.get_string_status(s, value); });
}

} // extern "C"
