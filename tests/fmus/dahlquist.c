/*
 * dahlquist - the Dahlquist test equation  der(x) = -k * x,  x(0) = 1.
 *
 * This FMU deliberately does not use the test FMU framework: it is one self-contained file in the manner of an
 * FMU exported by a modelling tool (one ModelInstance struct, a state mask per function, a fixed-step solver
 * inside doStep), so the master is also tested against code that was not written alongside it.
 *
 * Co-simulation only. Solver: explicit Euler over each communication step, x <- x + h * (-k * x), for any h > 0
 * (canHandleVariableCommunicationStepSize). FMU state get/set is supported; serialization is not.
 *
 * Variables (all Real):  vr 0 x (output, initial exact, start 1), vr 1 der(x) (local), vr 2 k (parameter, start 1).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "adas/fmi/fmi2.h"

#define MODEL_IDENTIFIER_STRING FMU_MODEL_IDENTIFIER
#define MODEL_GUID FMU_GUID

/* value references */
#define VR_X 0u
#define VR_DER_X 1u
#define VR_K 2u

#define START_X 1.0
#define START_K 1.0

/* Where a function may be called (FMI 2.0 co-simulation state machine). */
typedef enum {
    StateInstantiated = 1 << 0,
    StateInitializationMode = 1 << 1,
    StateStepComplete = 1 << 2,
    StateStepFailed = 1 << 3,
    StateTerminated = 1 << 4,
    StateError = 1 << 5,
    StateFatal = 1 << 6
} ModelState;

#define MASK_BEFORE_INIT_DONE (StateInstantiated | StateInitializationMode)
#define MASK_INITIALIZED (StateStepComplete | StateStepFailed | StateTerminated | StateError)
#define MASK_GET (StateInitializationMode | MASK_INITIALIZED)
#define MASK_STATE (StateInstantiated | StateInitializationMode | MASK_INITIALIZED)

/* Everything that evolves: what an FMU state snapshot stores. */
typedef struct {
    double x;
    double k;
    double time;
    ModelState state;
    fmi2Status lastStepStatus;
} ModelData;

typedef struct {
    char* instanceName;
    fmi2CallbackFunctions functions;
    fmi2Boolean loggingOn;
    fmi2Boolean stopTimeDefined;
    double stopTime;
    ModelData d;
} ModelInstance;

/* ------------------------------------------------------------------------------------------------------------ */

static void logMessage(const fmi2CallbackFunctions* f, const char* instanceName, fmi2Boolean loggingOn,
                       fmi2Status status, const char* fmt, ...) __attribute__((format(printf, 5, 6)));

static void logMessage(const fmi2CallbackFunctions* f, const char* instanceName, fmi2Boolean loggingOn,
                       fmi2Status status, const char* fmt, ...)
{
    static const char* const categories[] = {"logAll", "logStatusWarning", "logStatusDiscard", "logStatusError",
                                             "logStatusFatal", "logAll"};
    char buffer[512], safe[1024];
    va_list args;
    size_t i, j;

    if (f == NULL || f->logger == NULL) return;
    if (status == fmi2OK && !loggingOn) return;
    va_start(args, fmt);
    vsnprintf(buffer, sizeof(buffer), fmt, args);
    va_end(args);
    /* the message argument of the logger is itself a format string */
    for (i = 0, j = 0; buffer[i] != '\0' && j + 2 < sizeof(safe); i++) {
        if (buffer[i] == '%') safe[j++] = '%';
        safe[j++] = buffer[i];
    }
    safe[j] = '\0';
    f->logger(f->componentEnvironment, instanceName ? instanceName : "dahlquist", status,
              categories[status <= fmi2Pending ? status : 0], safe);
}

#define LOG_ERROR(comp, ...) logMessage(&(comp)->functions, (comp)->instanceName, fmi2True, fmi2Error, __VA_ARGS__)

static const char* stateName(ModelState s)
{
    switch (s) {
    case StateInstantiated: return "instantiated";
    case StateInitializationMode: return "initializationMode";
    case StateStepComplete: return "stepComplete";
    case StateStepFailed: return "stepFailed";
    case StateTerminated: return "terminated";
    case StateError: return "error";
    case StateFatal: return "fatal";
    }
    return "?";
}

static int invalidState(ModelInstance* comp, const char* function, int mask)
{
    if (comp == NULL) return 1;
    if (comp->d.state & mask) return 0;
    LOG_ERROR(comp, "%s: illegal call sequence (not allowed in state %s)", function, stateName(comp->d.state));
    return 1;
}

static int invalidArrays(ModelInstance* comp, const char* function, const void* vr, size_t nvr, const void* value)
{
    if (nvr > 0 && (vr == NULL || value == NULL)) {
        LOG_ERROR(comp, "%s: NULL argument for %u values", function, (unsigned)nvr);
        return 1;
    }
    return 0;
}

static double derivative(const ModelData* d) { return -d->k * d->x; }

static void setStartValues(ModelInstance* comp)
{
    comp->d.x = START_X;
    comp->d.k = START_K;
    comp->d.time = 0.0;
    comp->d.lastStepStatus = fmi2OK;
    comp->stopTimeDefined = fmi2False;
    comp->stopTime = 0.0;
}

static fmi2Status noType(ModelInstance* comp, const char* function, const char* type, size_t nvr)
{
    if (nvr == 0) return fmi2OK;
    LOG_ERROR(comp, "%s: the model has no %s variables", function, type);
    return fmi2Error;
}

/* ------------------------------------------------------------------------------------------------------------ */
/* Inquire version numbers, logging */

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }

const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    ModelInstance* comp = (ModelInstance*)c;
    (void)nCategories;
    (void)categories;
    if (invalidState(comp, "fmi2SetDebugLogging", MASK_STATE)) return fmi2Error;
    comp->loggingOn = loggingOn;
    return fmi2OK;
}

/* ------------------------------------------------------------------------------------------------------------ */
/* Creation and destruction */

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    ModelInstance* comp;
    (void)fmuResourceLocation;
    (void)visible;

    if (functions == NULL) return NULL;
    if (functions->allocateMemory == NULL || functions->freeMemory == NULL) {
        logMessage(functions, instanceName, fmi2True, fmi2Error, "fmi2Instantiate: missing memory callbacks");
        return NULL;
    }
    if (instanceName == NULL || instanceName[0] == '\0') {
        logMessage(functions, instanceName, fmi2True, fmi2Error, "fmi2Instantiate: missing instance name");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        logMessage(functions, instanceName, fmi2True, fmi2Error,
                   "fmi2Instantiate: " MODEL_IDENTIFIER_STRING " was exported for co-simulation only");
        return NULL;
    }
    if (fmuGUID == NULL || strcmp(fmuGUID, MODEL_GUID) != 0) {
        logMessage(functions, instanceName, fmi2True, fmi2Error, "fmi2Instantiate: wrong GUID %s, expected %s",
                   fmuGUID ? fmuGUID : "(null)", MODEL_GUID);
        return NULL;
    }

    comp = (ModelInstance*)functions->allocateMemory(1, sizeof(ModelInstance));
    if (comp == NULL) return NULL;
    comp->instanceName = (char*)functions->allocateMemory(strlen(instanceName) + 1, 1);
    if (comp->instanceName == NULL) {
        functions->freeMemory(comp);
        return NULL;
    }
    strcpy(comp->instanceName, instanceName);
    comp->functions = *functions;
    comp->loggingOn = loggingOn;
    comp->d.state = StateInstantiated;
    setStartValues(comp);
    return comp;
}

void fmi2FreeInstance(fmi2Component c)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (comp == NULL) return;
    comp->functions.freeMemory(comp->instanceName);
    comp->functions.freeMemory(comp);
}

/* ------------------------------------------------------------------------------------------------------------ */
/* Initialization, termination, reset */

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    ModelInstance* comp = (ModelInstance*)c;
    (void)toleranceDefined; /* fixed-step solver */
    (void)tolerance;
    if (invalidState(comp, "fmi2SetupExperiment", StateInstantiated)) return fmi2Error;
    comp->d.time = startTime;
    comp->stopTimeDefined = stopTimeDefined;
    comp->stopTime = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2EnterInitializationMode", StateInstantiated)) return fmi2Error;
    comp->d.state = StateInitializationMode;
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2ExitInitializationMode", StateInitializationMode)) return fmi2Error;
    comp->d.state = StateStepComplete;
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component c)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2Terminate", StateStepComplete | StateStepFailed)) return fmi2Error;
    comp->d.state = StateTerminated;
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component c)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2Reset", MASK_STATE)) return fmi2Error;
    setStartValues(comp);
    comp->d.state = StateInstantiated;
    return fmi2OK;
}

/* ------------------------------------------------------------------------------------------------------------ */
/* Getting and setting variable values */

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    size_t i;
    if (invalidState(comp, "fmi2GetReal", MASK_GET) || invalidArrays(comp, "fmi2GetReal", vr, nvr, value))
        return fmi2Error;
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_X: value[i] = comp->d.x; break;
        case VR_DER_X: value[i] = derivative(&comp->d); break;
        case VR_K: value[i] = comp->d.k; break;
        default: LOG_ERROR(comp, "fmi2GetReal: unknown value reference %u", vr[i]); return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2GetInteger", MASK_GET) || invalidArrays(comp, "fmi2GetInteger", vr, nvr, value))
        return fmi2Error;
    return noType(comp, "fmi2GetInteger", "Integer", nvr);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2GetBoolean", MASK_GET) || invalidArrays(comp, "fmi2GetBoolean", vr, nvr, value))
        return fmi2Error;
    return noType(comp, "fmi2GetBoolean", "Boolean", nvr);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2GetString", MASK_GET) || invalidArrays(comp, "fmi2GetString", vr, nvr, value))
        return fmi2Error;
    return noType(comp, "fmi2GetString", "String", nvr);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    size_t i;
    if (comp == NULL || invalidArrays(comp, "fmi2SetReal", vr, nvr, value)) return fmi2Error;
    /* x has initial="exact" and k is a fixed parameter: both only until initialisation ends. */
    if (nvr > 0 && !(comp->d.state & MASK_BEFORE_INIT_DONE)) {
        LOG_ERROR(comp, "fmi2SetReal: x and k can only be set before fmi2ExitInitializationMode (state %s)",
                  stateName(comp->d.state));
        return fmi2Error;
    }
    for (i = 0; i < nvr; i++) {
        switch (vr[i]) {
        case VR_X: comp->d.x = value[i]; break;
        case VR_K: comp->d.k = value[i]; break;
        case VR_DER_X: LOG_ERROR(comp, "fmi2SetReal: der(x) is calculated and cannot be set"); return fmi2Error;
        default: LOG_ERROR(comp, "fmi2SetReal: unknown value reference %u", vr[i]); return fmi2Error;
        }
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2SetInteger", MASK_BEFORE_INIT_DONE | StateStepComplete) ||
        invalidArrays(comp, "fmi2SetInteger", vr, nvr, value))
        return fmi2Error;
    return noType(comp, "fmi2SetInteger", "Integer", nvr);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2SetBoolean", MASK_BEFORE_INIT_DONE | StateStepComplete) ||
        invalidArrays(comp, "fmi2SetBoolean", vr, nvr, value))
        return fmi2Error;
    return noType(comp, "fmi2SetBoolean", "Boolean", nvr);
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2SetString", MASK_BEFORE_INIT_DONE | StateStepComplete) ||
        invalidArrays(comp, "fmi2SetString", vr, nvr, value))
        return fmi2Error;
    return noType(comp, "fmi2SetString", "String", nvr);
}

/* ------------------------------------------------------------------------------------------------------------ */
/* FMU state */

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate* FMUstate)
{
    ModelInstance* comp = (ModelInstance*)c;
    ModelData* copy;
    if (invalidState(comp, "fmi2GetFMUstate", MASK_STATE)) return fmi2Error;
    if (FMUstate == NULL) return fmi2Error;
    copy = (ModelData*)*FMUstate; /* an existing state is overwritten */
    if (copy == NULL) {
        copy = (ModelData*)comp->functions.allocateMemory(1, sizeof(ModelData));
        if (copy == NULL) {
            LOG_ERROR(comp, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
    }
    *copy = comp->d;
    *FMUstate = copy;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2SetFMUstate", MASK_STATE)) return fmi2Error;
    if (FMUstate == NULL) {
        LOG_ERROR(comp, "fmi2SetFMUstate: NULL state");
        return fmi2Error;
    }
    comp->d = *(const ModelData*)FMUstate;
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate* FMUstate)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2FreeFMUstate", MASK_STATE)) return fmi2Error;
    if (FMUstate == NULL) return fmi2OK;
    comp->functions.freeMemory(*FMUstate);
    *FMUstate = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate, size_t* size)
{
    (void)FMUstate;
    (void)size;
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2SerializedFMUstateSize: not supported (canSerializeFMUstate=false)");
    return fmi2Error;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate, fmi2Byte serialized[], size_t size)
{
    (void)FMUstate;
    (void)serialized;
    (void)size;
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2SerializeFMUstate: not supported (canSerializeFMUstate=false)");
    return fmi2Error;
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serialized[], size_t size,
                                   fmi2FMUstate* FMUstate)
{
    (void)serialized;
    (void)size;
    (void)FMUstate;
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2DeSerializeFMUstate: not supported (canSerializeFMUstate=false)");
    return fmi2Error;
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown_ref[],
                                        size_t nUnknown, const fmi2ValueReference vKnown_ref[], size_t nKnown,
                                        const fmi2Real dvKnown[], fmi2Real dvUnknown[])
{
    (void)vUnknown_ref;
    (void)nUnknown;
    (void)vKnown_ref;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2GetDirectionalDerivative: not supported");
    return fmi2Error;
}

/* ------------------------------------------------------------------------------------------------------------ */
/* Co-simulation */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr;
    (void)order;
    (void)value;
    if (nvr == 0) return fmi2OK;
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2SetRealInputDerivatives: the model has no inputs");
    return fmi2Error;
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2GetRealOutputDerivatives: not supported (maxOutputDerivativeOrder=0)");
    return fmi2Error;
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    ModelInstance* comp = (ModelInstance*)c;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    (void)noSetFMUStatePriorToCurrentPoint;

    if (invalidState(comp, "fmi2DoStep", StateStepComplete)) return fmi2Error;
    if (!(h > 0.0)) {
        LOG_ERROR(comp, "fmi2DoStep: communication step size %g is not positive", h);
        return fmi2Error;
    }
    if (fabs(t - comp->d.time) > 1e-9 * (1.0 + fabs(t))) {
        LOG_ERROR(comp, "fmi2DoStep: communication point %.17g does not match the model time %.17g", t, comp->d.time);
        return fmi2Error;
    }
    if (comp->stopTimeDefined && t + h > comp->stopTime * (1.0 + 1e-12) + 1e-9) {
        LOG_ERROR(comp, "fmi2DoStep: step to %.17g exceeds the stop time %.17g", t + h, comp->stopTime);
        return fmi2Error;
    }
    comp->d.x += h * derivative(&comp->d); /* explicit Euler, one solver step per communication step */
    comp->d.time = t + h;
    comp->d.lastStepStatus = fmi2OK;
    return fmi2OK;
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    if (c) LOG_ERROR((ModelInstance*)c, "fmi2CancelStep: steps are synchronous, there is nothing to cancel");
    return fmi2Error;
}

#define MASK_STATUS (MASK_INITIALIZED | StateFatal)

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status* value)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2GetStatus", MASK_STATUS) || value == NULL) return fmi2Error;
    if (s != fmi2DoStepStatus) return fmi2Discard;
    *value = comp->d.lastStepStatus;
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real* value)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2GetRealStatus", MASK_STATUS) || value == NULL) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    *value = comp->d.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value)
{
    ModelInstance* comp = (ModelInstance*)c;
    (void)s;
    (void)value;
    if (invalidState(comp, "fmi2GetIntegerStatus", MASK_STATUS)) return fmi2Error;
    return fmi2Discard;
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value)
{
    ModelInstance* comp = (ModelInstance*)c;
    if (invalidState(comp, "fmi2GetBooleanStatus", MASK_STATUS) || value == NULL) return fmi2Error;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False;
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String* value)
{
    ModelInstance* comp = (ModelInstance*)c;
    (void)s;
    (void)value;
    if (invalidState(comp, "fmi2GetStringStatus", MASK_STATUS)) return fmi2Error;
    return fmi2Discard; /* never pending */
}
