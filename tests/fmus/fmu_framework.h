/* A small framework for the test FMUs: it implements every FMI 2.0 co-simulation function once (state machine,
 * GUID check, callbacks, get/set by value reference, FMU state copies, the asynchronous worker) so that each model
 * is a short C file that only declares its variables and its init/outputs/step hooks.
 *
 * A model file defines exactly one `const fw_model fw_this_model` and is linked with fmu_framework.c.
 * All of a model's state lives in its variables (plus the current time), which is what makes
 * fmi2GetFMUstate/fmi2SetFMUstate a plain copy.
 *
 * Compile definitions understood by fmu_framework.c (besides FMU_GUID and FMU_MODEL_IDENTIFIER from adas_add_fmu):
 *   FMU_BINARY_GUID="..."     the GUID the binary checks, when it must differ from the modelDescription's
 *   FW_OMIT_GET_STRING        do not define fmi2GetString (an FMU with a missing symbol)
 *   FW_ONCE_PER_PROCESS       refuse a second live instance in the process (canBeInstantiatedOnlyOncePerProcess)
 *   FW_ASYNC                  run doStep on a per-instance worker thread when stepFinished is given
 */
#ifndef ADAS_TEST_FMU_FRAMEWORK_H
#define ADAS_TEST_FMU_FRAMEWORK_H

#include "adas/fmi/fmi2.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Causality as far as get/set rules go. Parameters are "fixed": settable only before the end of initialisation. */
typedef enum { FW_PARAMETER, FW_INPUT, FW_OUTPUT, FW_LOCAL } fw_causality;

/* One variable of a type; its value reference is its index in the model's table of that type. */
typedef struct {
    const char* name;
    fw_causality causality;
    double real_start;        /* Real */
    int int_start;            /* Integer and Boolean */
    const char* string_start; /* String (NULL means "") */
} fw_variable;

typedef struct fw_instance fw_instance;

/* Current values, indexed by value reference. Model hooks read and write them directly. */
typedef struct {
    fmi2Real* r;
    fmi2Integer* i;
    fmi2Boolean* b;
    char** s; /* owned, allocated through allocateMemory; change them with fw_set_string */
    double time; /* current communication point */
} fw_values;

/* The per-model hook table. */
typedef struct {
    const fw_variable* reals;
    unsigned n_reals;
    const fw_variable* integers;
    unsigned n_integers;
    const fw_variable* booleans;
    unsigned n_booleans;
    const fw_variable* strings;
    unsigned n_strings;
    /* Sets the initial state from parameters and start values. Called (idempotently) before every get during
     * initialisation mode and at fmi2ExitInitializationMode. May be NULL. */
    void (*init)(fw_instance* c, fw_values* v);
    /* Computes the outputs from state, inputs and time. Called after init and at the end of every step.
     * May be NULL. */
    void (*outputs)(fw_instance* c, fw_values* v);
    /* Advances the state from v->time (= t) over h; the framework sets v->time = t + h afterwards if the result is
     * fmi2OK or fmi2Warning. NULL: nothing to integrate. */
    fmi2Status (*step)(fw_instance* c, fw_values* v, double t, double h);
} fw_model;

/* Defined by the model file. */
extern const fw_model fw_this_model;

/* Logs through the logger callback (errors and warnings always, fmi2OK messages only with logging on).
 * printf-style. The text is formatted here and handed to the logger with '%' escaped. */
void fw_log(fw_instance* c, fmi2Status status, const char* category, const char* format, ...)
    __attribute__((format(printf, 4, 5)));

/* Replaces string variable `vr` by a copy of `value`. Returns 0 when out of memory (and logs it). */
int fw_set_string(fw_instance* c, fw_values* v, unsigned vr, const char* value);

#ifdef __cplusplus
}
#endif

#endif /* ADAS_TEST_FMU_FRAMEWORK_H */
