/* FMI 2.0 co-simulation C API, declared by this project from the function list of the FMI 2.0.x standard.
 * Only types and function-pointer types: an importer resolves the functions with dlsym, an FMU defines them.
 * Platform type set "default" (double, int, int for Boolean, char strings). */
#ifndef ADAS_FMI_FMI2_H
#define ADAS_FMI_FMI2_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef void* fmi2Component;            /* one FMU instance, owned by the FMU */
typedef void* fmi2ComponentEnvironment; /* the importer's context, handed back in callbacks */
typedef void* fmi2FMUstate;             /* an opaque saved state */
typedef unsigned int fmi2ValueReference;
typedef double fmi2Real;
typedef int fmi2Integer;
typedef int fmi2Boolean;
typedef char fmi2Char;
typedef const fmi2Char* fmi2String;
typedef char fmi2Byte;

#define fmi2True 1
#define fmi2False 0
#define fmi2TypesPlatform "default"
#define fmi2Version "2.0"

typedef enum { fmi2OK, fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal, fmi2Pending } fmi2Status;
typedef enum { fmi2ModelExchange, fmi2CoSimulation } fmi2Type;
typedef enum { fmi2DoStepStatus, fmi2PendingStatus, fmi2LastSuccessfulTime, fmi2Terminated } fmi2StatusKind;

typedef void (*fmi2CallbackLogger)(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                                   fmi2String category, fmi2String message, ...);
typedef void* (*fmi2CallbackAllocateMemory)(size_t count, size_t size);
typedef void (*fmi2CallbackFreeMemory)(void* object);
typedef void (*fmi2StepFinished)(fmi2ComponentEnvironment env, fmi2Status status);

typedef struct {
    fmi2CallbackLogger logger;
    fmi2CallbackAllocateMemory allocateMemory;
    fmi2CallbackFreeMemory freeMemory;
    fmi2StepFinished stepFinished; /* NULL: the FMU must step synchronously */
    fmi2ComponentEnvironment componentEnvironment;
} fmi2CallbackFunctions;

/* Common functions */
typedef const char* fmi2GetTypesPlatformTYPE(void);
typedef const char* fmi2GetVersionTYPE(void);
typedef fmi2Status fmi2SetDebugLoggingTYPE(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                                           const fmi2String categories[]);
typedef fmi2Component fmi2InstantiateTYPE(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                                          fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                                          fmi2Boolean visible, fmi2Boolean loggingOn);
typedef void fmi2FreeInstanceTYPE(fmi2Component c);
typedef fmi2Status fmi2SetupExperimentTYPE(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                                           fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime);
typedef fmi2Status fmi2EnterInitializationModeTYPE(fmi2Component c);
typedef fmi2Status fmi2ExitInitializationModeTYPE(fmi2Component c);
typedef fmi2Status fmi2TerminateTYPE(fmi2Component c);
typedef fmi2Status fmi2ResetTYPE(fmi2Component c);

typedef fmi2Status fmi2GetRealTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[]);
typedef fmi2Status fmi2GetIntegerTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                      fmi2Integer value[]);
typedef fmi2Status fmi2GetBooleanTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                      fmi2Boolean value[]);
typedef fmi2Status fmi2GetStringTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                     fmi2String value[]);
typedef fmi2Status fmi2SetRealTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                   const fmi2Real value[]);
typedef fmi2Status fmi2SetIntegerTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2Integer value[]);
typedef fmi2Status fmi2SetBooleanTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                      const fmi2Boolean value[]);
typedef fmi2Status fmi2SetStringTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                     const fmi2String value[]);

typedef fmi2Status fmi2GetFMUstateTYPE(fmi2Component c, fmi2FMUstate* state);
typedef fmi2Status fmi2SetFMUstateTYPE(fmi2Component c, fmi2FMUstate state);
typedef fmi2Status fmi2FreeFMUstateTYPE(fmi2Component c, fmi2FMUstate* state);
typedef fmi2Status fmi2SerializedFMUstateSizeTYPE(fmi2Component c, fmi2FMUstate state, size_t* size);
typedef fmi2Status fmi2SerializeFMUstateTYPE(fmi2Component c, fmi2FMUstate state, fmi2Byte serialized[],
                                             size_t size);
typedef fmi2Status fmi2DeSerializeFMUstateTYPE(fmi2Component c, const fmi2Byte serialized[], size_t size,
                                               fmi2FMUstate* state);
typedef fmi2Status fmi2GetDirectionalDerivativeTYPE(fmi2Component c, const fmi2ValueReference vUnknown[],
                                                    size_t nUnknown, const fmi2ValueReference vKnown[],
                                                    size_t nKnown, const fmi2Real dvKnown[], fmi2Real dvUnknown[]);

/* Co-simulation functions */
typedef fmi2Status fmi2SetRealInputDerivativesTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                   const fmi2Integer order[], const fmi2Real value[]);
typedef fmi2Status fmi2GetRealOutputDerivativesTYPE(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                                    const fmi2Integer order[], fmi2Real value[]);
typedef fmi2Status fmi2DoStepTYPE(fmi2Component c, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint);
typedef fmi2Status fmi2CancelStepTYPE(fmi2Component c);
typedef fmi2Status fmi2GetStatusTYPE(fmi2Component c, const fmi2StatusKind s, fmi2Status* value);
typedef fmi2Status fmi2GetRealStatusTYPE(fmi2Component c, const fmi2StatusKind s, fmi2Real* value);
typedef fmi2Status fmi2GetIntegerStatusTYPE(fmi2Component c, const fmi2StatusKind s, fmi2Integer* value);
typedef fmi2Status fmi2GetBooleanStatusTYPE(fmi2Component c, const fmi2StatusKind s, fmi2Boolean* value);
typedef fmi2Status fmi2GetStringStatusTYPE(fmi2Component c, const fmi2StatusKind s, fmi2String* value);

/* An FMU defines these with C linkage and default visibility. */
#ifdef ADAS_FMI2_DECLARE_FUNCTIONS
#define ADAS_FMI2_EXPORT __attribute__((visibility("default")))
ADAS_FMI2_EXPORT fmi2GetTypesPlatformTYPE fmi2GetTypesPlatform;
ADAS_FMI2_EXPORT fmi2GetVersionTYPE fmi2GetVersion;
ADAS_FMI2_EXPORT fmi2SetDebugLoggingTYPE fmi2SetDebugLogging;
ADAS_FMI2_EXPORT fmi2InstantiateTYPE fmi2Instantiate;
ADAS_FMI2_EXPORT fmi2FreeInstanceTYPE fmi2FreeInstance;
ADAS_FMI2_EXPORT fmi2SetupExperimentTYPE fmi2SetupExperiment;
ADAS_FMI2_EXPORT fmi2EnterInitializationModeTYPE fmi2EnterInitializationMode;
ADAS_FMI2_EXPORT fmi2ExitInitializationModeTYPE fmi2ExitInitializationMode;
ADAS_FMI2_EXPORT fmi2TerminateTYPE fmi2Terminate;
ADAS_FMI2_EXPORT fmi2ResetTYPE fmi2Reset;
ADAS_FMI2_EXPORT fmi2GetRealTYPE fmi2GetReal;
ADAS_FMI2_EXPORT fmi2GetIntegerTYPE fmi2GetInteger;
ADAS_FMI2_EXPORT fmi2GetBooleanTYPE fmi2GetBoolean;
ADAS_FMI2_EXPORT fmi2GetStringTYPE fmi2GetString;
ADAS_FMI2_EXPORT fmi2SetRealTYPE fmi2SetReal;
ADAS_FMI2_EXPORT fmi2SetIntegerTYPE fmi2SetInteger;
ADAS_FMI2_EXPORT fmi2SetBooleanTYPE fmi2SetBoolean;
ADAS_FMI2_EXPORT fmi2SetStringTYPE fmi2SetString;
ADAS_FMI2_EXPORT fmi2GetFMUstateTYPE fmi2GetFMUstate;
ADAS_FMI2_EXPORT fmi2SetFMUstateTYPE fmi2SetFMUstate;
ADAS_FMI2_EXPORT fmi2FreeFMUstateTYPE fmi2FreeFMUstate;
ADAS_FMI2_EXPORT fmi2SerializedFMUstateSizeTYPE fmi2SerializedFMUstateSize;
ADAS_FMI2_EXPORT fmi2SerializeFMUstateTYPE fmi2SerializeFMUstate;
ADAS_FMI2_EXPORT fmi2DeSerializeFMUstateTYPE fmi2DeSerializeFMUstate;
ADAS_FMI2_EXPORT fmi2GetDirectionalDerivativeTYPE fmi2GetDirectionalDerivative;
ADAS_FMI2_EXPORT fmi2SetRealInputDerivativesTYPE fmi2SetRealInputDerivatives;
ADAS_FMI2_EXPORT fmi2GetRealOutputDerivativesTYPE fmi2GetRealOutputDerivatives;
ADAS_FMI2_EXPORT fmi2DoStepTYPE fmi2DoStep;
ADAS_FMI2_EXPORT fmi2CancelStepTYPE fmi2CancelStep;
ADAS_FMI2_EXPORT fmi2GetStatusTYPE fmi2GetStatus;
ADAS_FMI2_EXPORT fmi2GetRealStatusTYPE fmi2GetRealStatus;
ADAS_FMI2_EXPORT fmi2GetIntegerStatusTYPE fmi2GetIntegerStatus;
ADAS_FMI2_EXPORT fmi2GetBooleanStatusTYPE fmi2GetBooleanStatus;
ADAS_FMI2_EXPORT fmi2GetStringStatusTYPE fmi2GetStringStatus;
#endif

#ifdef __cplusplus
}
#endif

#endif /* ADAS_FMI_FMI2_H */
