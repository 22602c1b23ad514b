/* The FMI 2.0 co-simulation functions of every framework-based test FMU (see fmu_framework.h). */
#include "fmu_framework.h"

#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#ifdef FMU_BINARY_GUID
#define FW_GUID FMU_BINARY_GUID
#else
#define FW_GUID FMU_GUID
#endif

/* States of the FMI 2.0 co-simulation state machine (§4.2.4), as bits so that a function lists where it is
 * allowed. */
enum {
    ST_INSTANTIATED = 1 << 0,
    ST_INIT = 1 << 1,
    ST_STEP_COMPLETE = 1 << 2,
    ST_STEP_IN_PROGRESS = 1 << 3,
    ST_STEP_FAILED = 1 << 4, /* after fmi2Discard */
    ST_STEP_CANCELED = 1 << 5,
    ST_TERMINATED = 1 << 6,
    ST_ERROR = 1 << 7,
    ST_FATAL = 1 << 8,
};
#define ST_AFTER_INIT (ST_STEP_COMPLETE | ST_STEP_FAILED | ST_STEP_CANCELED | ST_TERMINATED | ST_ERROR)
#define ST_ANY_BUT_FATAL (ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE | ST_STEP_IN_PROGRESS | ST_AFTER_INIT)

struct fw_instance {
    const fw_model* model;
    char* name;
    fmi2CallbackFunctions cb; /* kept: the importer's struct need not outlive fmi2Instantiate */
    int logging_on;
    unsigned state;
    fw_values v;
    int stop_defined;
    double stop_time;
    fmi2Status last_step_status;

    /* The state and last_step_status are shared with the worker thread; everything else belongs to whichever
     * thread owns the step (the worker exactly while state == ST_STEP_IN_PROGRESS). */
    pthread_mutex_t lock;
    pthread_cond_t wake;
    int worker_running;
    pthread_t worker;
    int step_requested, quit;
    double job_t, job_h;
};

/* A saved FMU state: a deep copy of the values and the state-machine position. */
typedef struct {
    const fw_instance* owner;
    unsigned state;
    fmi2Status last_step_status;
    fw_values v;
} fw_snapshot;

#ifdef FW_ONCE_PER_PROCESS
static int live_instances;
#endif

/* ---- logging ---- */

static const char* default_category(fmi2Status s)
{
    switch (s) {
    case fmi2Warning: return "logStatusWarning";
    case fmi2Discard: return "logStatusDiscard";
    case fmi2Error: return "logStatusError";
    case fmi2Fatal: return "logStatusFatal";
    case fmi2Pending: return "logStatusPending";
    default: return "logAll";
    }
}

static void log_v(const fmi2CallbackFunctions* cb, const char* instance, int logging_on, fmi2Status status,
                  const char* category, const char* format, va_list ap)
{
    if (!cb || !cb->logger) return;
    if (status == fmi2OK && !logging_on) return;
    char text[1024];
    vsnprintf(text, sizeof text, format, ap);
    /* The logger takes a printf format: hand it the finished text with every '%' doubled. */
    char escaped[2 * sizeof text];
    size_t n = 0;
    for (const char* p = text; *p && n + 2 < sizeof escaped; ++p) {
        if (*p == '%') escaped[n++] = '%';
        escaped[n++] = *p;
    }
    escaped[n] = '\0';
    cb->logger(cb->componentEnvironment, instance, status, category ? category : default_category(status), escaped);
}

void fw_log(fw_instance* c, fmi2Status status, const char* category, const char* format, ...)
{
    va_list ap;
    va_start(ap, format);
    log_v(&c->cb, c->name, c->logging_on, status, category, format, ap);
    va_end(ap);
}

/* For fmi2Instantiate before an instance exists. */
static void log_early(const fmi2CallbackFunctions* cb, const char* instance, const char* format, ...)
    __attribute__((format(printf, 3, 4)));
static void log_early(const fmi2CallbackFunctions* cb, const char* instance, const char* format, ...)
{
    va_list ap;
    va_start(ap, format);
    log_v(cb, instance ? instance : "?", 1, fmi2Error, NULL, format, ap);
    va_end(ap);
}

/* ---- memory and values ---- */

static void* alloc(fw_instance* c, size_t count, size_t size)
{
    /* FMI's allocateMemory is calloc-like; ask for at least one element so empty tables are not NULL. */
    return c->cb.allocateMemory(count ? count : 1, size);
}

static char* copy_string(fw_instance* c, const char* s)
{
    if (!s) s = "";
    size_t n = strlen(s) + 1;
    char* p = alloc(c, n, 1);
    if (p) memcpy(p, s, n);
    return p;
}

int fw_set_string(fw_instance* c, fw_values* v, unsigned vr, const char* value)
{
    char* p = copy_string(c, value);
    if (!p) {
        fw_log(c, fmi2Error, NULL, "out of memory copying string variable %s", c->model->strings[vr].name);
        return 0;
    }
    c->cb.freeMemory(v->s[vr]);
    v->s[vr] = p;
    return 1;
}

static void free_values(fw_instance* c, fw_values* v)
{
    if (v->s)
        for (unsigned k = 0; k < c->model->n_strings; ++k) c->cb.freeMemory(v->s[k]);
    c->cb.freeMemory(v->r);
    c->cb.freeMemory(v->i);
    c->cb.freeMemory(v->b);
    c->cb.freeMemory(v->s);
    memset(v, 0, sizeof *v);
}

static int alloc_values(fw_instance* c, fw_values* v)
{
    const fw_model* m = c->model;
    v->r = alloc(c, m->n_reals, sizeof *v->r);
    v->i = alloc(c, m->n_integers, sizeof *v->i);
    v->b = alloc(c, m->n_booleans, sizeof *v->b);
    v->s = alloc(c, m->n_strings, sizeof *v->s);
    return v->r && v->i && v->b && v->s;
}

/* Deep copy of `from` into the already allocated `to`. */
static int copy_values(fw_instance* c, fw_values* to, const fw_values* from)
{
    const fw_model* m = c->model;
    memcpy(to->r, from->r, m->n_reals * sizeof *to->r);
    memcpy(to->i, from->i, m->n_integers * sizeof *to->i);
    memcpy(to->b, from->b, m->n_booleans * sizeof *to->b);
    for (unsigned k = 0; k < m->n_strings; ++k)
        if (!fw_set_string(c, to, k, from->s[k])) return 0;
    to->time = from->time;
    return 1;
}

static int set_start_values(fw_instance* c)
{
    const fw_model* m = c->model;
    for (unsigned k = 0; k < m->n_reals; ++k) c->v.r[k] = m->reals[k].real_start;
    for (unsigned k = 0; k < m->n_integers; ++k) c->v.i[k] = m->integers[k].int_start;
    for (unsigned k = 0; k < m->n_booleans; ++k) c->v.b[k] = m->booleans[k].int_start ? fmi2True : fmi2False;
    for (unsigned k = 0; k < m->n_strings; ++k)
        if (!fw_set_string(c, &c->v, k, m->strings[k].string_start)) return 0;
    c->v.time = 0.0;
    c->stop_defined = 0;
    c->last_step_status = fmi2OK;
    return 1;
}

/* ---- state machine ---- */

static const char* state_name(unsigned s)
{
    switch (s) {
    case ST_INSTANTIATED: return "instantiated";
    case ST_INIT: return "initialization mode";
    case ST_STEP_COMPLETE: return "step complete";
    case ST_STEP_IN_PROGRESS: return "step in progress";
    case ST_STEP_FAILED: return "step failed";
    case ST_STEP_CANCELED: return "step canceled";
    case ST_TERMINATED: return "terminated";
    case ST_ERROR: return "error";
    case ST_FATAL: return "fatal";
    default: return "?";
    }
}

static unsigned get_state(fw_instance* c)
{
    pthread_mutex_lock(&c->lock);
    unsigned s = c->state;
    pthread_mutex_unlock(&c->lock);
    return s;
}

static void set_state(fw_instance* c, unsigned s)
{
    pthread_mutex_lock(&c->lock);
    c->state = s;
    pthread_mutex_unlock(&c->lock);
}

/* True when `function` may be called now; otherwise logs why and the caller returns fmi2Error. */
static int allowed(fw_instance* c, const char* function, unsigned states)
{
    if (!c) return 0;
    unsigned s = get_state(c);
    if (s & states) return 1;
    fw_log(c, fmi2Error, NULL, "%s is not allowed in state '%s'", function, state_name(s));
    return 0;
}

static fmi2Status not_supported(fw_instance* c, const char* function, const char* why)
{
    if (c) fw_log(c, fmi2Error, NULL, "%s is not supported (%s)", function, why);
    return fmi2Error;
}

/* Brings the outputs up to date during initialisation mode, where parameters and inputs may still change. */
static void refresh(fw_instance* c)
{
    if (get_state(c) != ST_INIT) return;
    if (c->model->init) c->model->init(c, &c->v);
    if (c->model->outputs) c->model->outputs(c, &c->v);
}

/* ---- the step ---- */

/* Runs the model's step and moves the state machine; returns the step's status. */
static fmi2Status run_step(fw_instance* c, double t, double h)
{
    fmi2Status s = c->model->step ? c->model->step(c, &c->v, t, h) : fmi2OK;
    unsigned next = ST_STEP_COMPLETE;
    if (s == fmi2OK || s == fmi2Warning) {
        c->v.time = t + h;
        if (c->model->outputs) c->model->outputs(c, &c->v);
    } else if (s == fmi2Discard) {
        next = ST_STEP_FAILED;
    } else if (s == fmi2Error) {
        next = ST_ERROR;
    } else {
        next = ST_FATAL;
    }
    pthread_mutex_lock(&c->lock);
    c->last_step_status = s;
    c->state = next;
    pthread_mutex_unlock(&c->lock);
    return s;
}

#ifdef FW_ASYNC
static void* worker_main(void* arg)
{
    fw_instance* c = arg;
    pthread_mutex_lock(&c->lock);
    for (;;) {
        while (!c->step_requested && !c->quit) pthread_cond_wait(&c->wake, &c->lock);
        if (!c->step_requested) break; /* quit, with no step left to finish */
        c->step_requested = 0;
        double t = c->job_t, h = c->job_h;
        pthread_mutex_unlock(&c->lock);
        /* The state is updated before stepFinished, so fmi2GetStatus answers the result inside the callback. */
        fmi2Status s = run_step(c, t, h);
        c->cb.stepFinished(c->cb.componentEnvironment, s);
        pthread_mutex_lock(&c->lock);
    }
    pthread_mutex_unlock(&c->lock);
    return NULL;
}

static fmi2Status start_async_step(fw_instance* c, double t, double h)
{
    if (!c->worker_running) {
        if (pthread_create(&c->worker, NULL, worker_main, c) != 0) {
            fw_log(c, fmi2Error, NULL, "fmi2DoStep: cannot start the worker thread");
            return fmi2Error;
        }
        c->worker_running = 1;
    }
    pthread_mutex_lock(&c->lock);
    c->state = ST_STEP_IN_PROGRESS;
    c->job_t = t;
    c->job_h = h;
    c->step_requested = 1;
    pthread_cond_signal(&c->wake);
    pthread_mutex_unlock(&c->lock);
    return fmi2Pending;
}

static void stop_worker(fw_instance* c)
{
    if (!c->worker_running) return;
    pthread_mutex_lock(&c->lock);
    c->quit = 1;
    pthread_cond_signal(&c->wake);
    pthread_mutex_unlock(&c->lock);
    pthread_join(c->worker, NULL);
    c->worker_running = 0;
}
#else
static void stop_worker(fw_instance* c) { (void)c; }
#endif

/* ---- common functions ---- */

const char* fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char* fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component comp, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    fw_instance* c = comp;
    (void)nCategories;
    (void)categories; /* every category follows the one switch */
    if (!allowed(c, "fmi2SetDebugLogging", ST_ANY_BUT_FATAL & ~ST_STEP_IN_PROGRESS)) return fmi2Error;
    c->logging_on = loggingOn != fmi2False;
    return fmi2OK;
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation, const fmi2CallbackFunctions* functions,
                              fmi2Boolean visible, fmi2Boolean loggingOn)
{
    (void)fmuResourceLocation; /* no resources used */
    (void)visible;
    if (!functions) return NULL;
    if (!functions->allocateMemory || !functions->freeMemory) {
        log_early(functions, instanceName, "fmi2Instantiate: allocateMemory and freeMemory callbacks are required");
        return NULL;
    }
    if (!instanceName || !*instanceName) {
        log_early(functions, instanceName, "fmi2Instantiate: instanceName must not be empty");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        log_early(functions, instanceName, "fmi2Instantiate: %s supports co-simulation only", FMU_MODEL_IDENTIFIER);
        return NULL;
    }
    if (!fmuGUID || strcmp(fmuGUID, FW_GUID) != 0) {
        log_early(functions, instanceName, "fmi2Instantiate: GUID %s does not match the GUID %s of binary %s",
                  fmuGUID ? fmuGUID : "(null)", FW_GUID, FMU_MODEL_IDENTIFIER);
        return NULL;
    }
#ifdef FW_ONCE_PER_PROCESS
    if (__atomic_fetch_add(&live_instances, 1, __ATOMIC_SEQ_CST) != 0) {
        __atomic_fetch_sub(&live_instances, 1, __ATOMIC_SEQ_CST);
        log_early(functions, instanceName,
                  "fmi2Instantiate: %s can be instantiated only once per process and an instance exists",
                  FMU_MODEL_IDENTIFIER);
        return NULL;
    }
#endif

    fw_instance* c = functions->allocateMemory(1, sizeof *c);
    if (!c) {
        log_early(functions, instanceName, "fmi2Instantiate: out of memory");
        goto fail;
    }
    c->model = &fw_this_model;
    c->cb = *functions;
    c->logging_on = loggingOn != fmi2False;
    c->state = ST_INSTANTIATED;
    pthread_mutex_init(&c->lock, NULL);
    pthread_cond_init(&c->wake, NULL);
    c->name = copy_string(c, instanceName);
    if (!c->name || !alloc_values(c, &c->v) || !set_start_values(c)) {
        log_early(functions, instanceName, "fmi2Instantiate: out of memory");
        fmi2FreeInstance(c);
        return NULL; /* fmi2FreeInstance released the once-per-process slot */
    }
    fw_log(c, fmi2OK, NULL, "instantiated %s", FMU_MODEL_IDENTIFIER);
    return c;

fail:
#ifdef FW_ONCE_PER_PROCESS
    __atomic_fetch_sub(&live_instances, 1, __ATOMIC_SEQ_CST);
#endif
    return NULL;
}

void fmi2FreeInstance(fmi2Component comp)
{
    fw_instance* c = comp;
    if (!c) return;
    stop_worker(c); /* waits for a step in progress */
    free_values(c, &c->v);
    c->cb.freeMemory(c->name);
    pthread_cond_destroy(&c->wake);
    pthread_mutex_destroy(&c->lock);
    fmi2CallbackFreeMemory release = c->cb.freeMemory;
    release(c);
#ifdef FW_ONCE_PER_PROCESS
    __atomic_fetch_sub(&live_instances, 1, __ATOMIC_SEQ_CST);
#endif
}

fmi2Status fmi2SetupExperiment(fmi2Component comp, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined, fmi2Real stopTime)
{
    fw_instance* c = comp;
    (void)toleranceDefined; /* fixed-step models: no tolerance to honour */
    (void)tolerance;
    if (!allowed(c, "fmi2SetupExperiment", ST_INSTANTIATED)) return fmi2Error;
    if (stopTimeDefined && stopTime < startTime) {
        fw_log(c, fmi2Error, NULL, "fmi2SetupExperiment: stopTime %g is before startTime %g", stopTime, startTime);
        return fmi2Error;
    }
    c->v.time = startTime;
    c->stop_defined = stopTimeDefined != fmi2False;
    c->stop_time = stopTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component comp)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2EnterInitializationMode", ST_INSTANTIATED)) return fmi2Error;
    set_state(c, ST_INIT);
    return fmi2OK;
}

fmi2Status fmi2ExitInitializationMode(fmi2Component comp)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2ExitInitializationMode", ST_INIT)) return fmi2Error;
    refresh(c);
    set_state(c, ST_STEP_COMPLETE);
    return fmi2OK;
}

fmi2Status fmi2Terminate(fmi2Component comp)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2Terminate", ST_STEP_COMPLETE | ST_STEP_FAILED | ST_STEP_CANCELED)) return fmi2Error;
    set_state(c, ST_TERMINATED);
    return fmi2OK;
}

fmi2Status fmi2Reset(fmi2Component comp)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2Reset", ST_ANY_BUT_FATAL & ~ST_STEP_IN_PROGRESS)) return fmi2Error;
    if (!set_start_values(c)) return fmi2Error;
    set_state(c, ST_INSTANTIATED);
    return fmi2OK;
}

/* ---- get and set ---- */

/* Checks a value reference against the model's table of that type. */
static int valid_vr(fw_instance* c, const char* function, fmi2ValueReference vr, unsigned n, const char* type)
{
    if (vr < n) return 1;
    fw_log(c, fmi2Error, NULL, "%s: unknown value reference %u (the FMU has %u %s variables)", function, vr, n, type);
    return 0;
}

static int check_array(fw_instance* c, const char* function, const void* vr, size_t nvr, const void* value)
{
    if (nvr == 0 || (vr && value)) return 1;
    fw_log(c, fmi2Error, NULL, "%s: NULL array for %zu values", function, nvr);
    return 0;
}

/* May `var` be set in the current state? Parameters only before the end of initialisation, inputs until
 * termination, outputs and locals never. */
static int settable(fw_instance* c, const char* function, const fw_variable* var)
{
    unsigned s = get_state(c);
    switch (var->causality) {
    case FW_PARAMETER:
        if (s & (ST_INSTANTIATED | ST_INIT)) return 1;
        fw_log(c, fmi2Error, NULL, "%s: parameter %s is fixed and can only be set before fmi2ExitInitializationMode",
               function, var->name);
        return 0;
    case FW_INPUT: return 1;
    default:
        fw_log(c, fmi2Error, NULL, "%s: %s is an %s and cannot be set", function, var->name,
               var->causality == FW_OUTPUT ? "output" : "internal variable");
        return 0;
    }
}

#define SET_STATES (ST_INSTANTIATED | ST_INIT | ST_STEP_COMPLETE)
#define GET_STATES (ST_INIT | ST_AFTER_INIT)

fmi2Status fmi2GetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Real value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetReal", GET_STATES) || !check_array(c, "fmi2GetReal", vr, nvr, value)) return fmi2Error;
    refresh(c);
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2GetReal", vr[k], c->model->n_reals, "Real")) return fmi2Error;
        value[k] = c->v.r[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Integer value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetInteger", GET_STATES) || !check_array(c, "fmi2GetInteger", vr, nvr, value))
        return fmi2Error;
    refresh(c);
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2GetInteger", vr[k], c->model->n_integers, "Integer")) return fmi2Error;
        value[k] = c->v.i[vr[k]];
    }
    return fmi2OK;
}

fmi2Status fmi2GetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2Boolean value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetBoolean", GET_STATES) || !check_array(c, "fmi2GetBoolean", vr, nvr, value))
        return fmi2Error;
    refresh(c);
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2GetBoolean", vr[k], c->model->n_booleans, "Boolean")) return fmi2Error;
        value[k] = c->v.b[vr[k]];
    }
    return fmi2OK;
}

#ifndef FW_OMIT_GET_STRING
/* The pointers stay valid until the next call that changes the strings (FMI 2.0 §2.1.7). */
fmi2Status fmi2GetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, fmi2String value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetString", GET_STATES) || !check_array(c, "fmi2GetString", vr, nvr, value))
        return fmi2Error;
    refresh(c);
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2GetString", vr[k], c->model->n_strings, "String")) return fmi2Error;
        value[k] = c->v.s[vr[k]];
    }
    return fmi2OK;
}
#endif

fmi2Status fmi2SetReal(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Real value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2SetReal", SET_STATES) || !check_array(c, "fmi2SetReal", vr, nvr, value)) return fmi2Error;
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2SetReal", vr[k], c->model->n_reals, "Real") ||
            !settable(c, "fmi2SetReal", &c->model->reals[vr[k]]))
            return fmi2Error;
        c->v.r[vr[k]] = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2SetInteger(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Integer value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2SetInteger", SET_STATES) || !check_array(c, "fmi2SetInteger", vr, nvr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2SetInteger", vr[k], c->model->n_integers, "Integer") ||
            !settable(c, "fmi2SetInteger", &c->model->integers[vr[k]]))
            return fmi2Error;
        c->v.i[vr[k]] = value[k];
    }
    return fmi2OK;
}

fmi2Status fmi2SetBoolean(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2Boolean value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2SetBoolean", SET_STATES) || !check_array(c, "fmi2SetBoolean", vr, nvr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2SetBoolean", vr[k], c->model->n_booleans, "Boolean") ||
            !settable(c, "fmi2SetBoolean", &c->model->booleans[vr[k]]))
            return fmi2Error;
        c->v.b[vr[k]] = value[k] ? fmi2True : fmi2False;
    }
    return fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component comp, const fmi2ValueReference vr[], size_t nvr, const fmi2String value[])
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2SetString", SET_STATES) || !check_array(c, "fmi2SetString", vr, nvr, value))
        return fmi2Error;
    for (size_t k = 0; k < nvr; ++k) {
        if (!valid_vr(c, "fmi2SetString", vr[k], c->model->n_strings, "String") ||
            !settable(c, "fmi2SetString", &c->model->strings[vr[k]]))
            return fmi2Error;
        if (!fw_set_string(c, &c->v, vr[k], value[k])) return fmi2Error; /* the caller's string is copied */
    }
    return fmi2OK;
}

/* ---- FMU state ---- */

#define STATE_STATES (ST_INSTANTIATED | ST_INIT | ST_AFTER_INIT)

fmi2Status fmi2GetFMUstate(fmi2Component comp, fmi2FMUstate* state)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetFMUstate", STATE_STATES)) return fmi2Error;
    if (!state) return not_supported(c, "fmi2GetFMUstate", "NULL state pointer");
    fw_snapshot* snap = *state;
    if (snap && snap->owner != c) {
        fw_log(c, fmi2Error, NULL, "fmi2GetFMUstate: the state to overwrite belongs to another instance");
        return fmi2Error;
    }
    if (!snap) { /* a non-NULL *state is overwritten in place (FMI 2.0 §2.1.8) */
        snap = alloc(c, 1, sizeof *snap);
        if (!snap || !alloc_values(c, &snap->v)) {
            if (snap) {
                free_values(c, &snap->v);
                c->cb.freeMemory(snap);
            }
            fw_log(c, fmi2Error, NULL, "fmi2GetFMUstate: out of memory");
            return fmi2Error;
        }
        snap->owner = c;
    }
    if (!copy_values(c, &snap->v, &c->v)) return fmi2Error;
    snap->state = get_state(c);
    snap->last_step_status = c->last_step_status;
    *state = snap;
    return fmi2OK;
}

fmi2Status fmi2SetFMUstate(fmi2Component comp, fmi2FMUstate state)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2SetFMUstate", STATE_STATES)) return fmi2Error;
    const fw_snapshot* snap = state;
    if (!snap || snap->owner != c) {
        fw_log(c, fmi2Error, NULL, "fmi2SetFMUstate: %s", snap ? "the state belongs to another instance" : "NULL state");
        return fmi2Error;
    }
    if (!copy_values(c, &c->v, &snap->v)) return fmi2Error;
    c->last_step_status = snap->last_step_status;
    set_state(c, snap->state);
    return fmi2OK;
}

fmi2Status fmi2FreeFMUstate(fmi2Component comp, fmi2FMUstate* state)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2FreeFMUstate", STATE_STATES)) return fmi2Error;
    if (!state || !*state) return fmi2OK;
    fw_snapshot* snap = *state;
    free_values(c, &snap->v);
    c->cb.freeMemory(snap);
    *state = NULL;
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t* size)
{
    (void)state;
    (void)size;
    return not_supported(c, "fmi2SerializedFMUstateSize", "canSerializeFMUstate is false");
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte serialized[], size_t size)
{
    (void)state;
    (void)serialized;
    (void)size;
    return not_supported(c, "fmi2SerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serialized[], size_t size, fmi2FMUstate* state)
{
    (void)serialized;
    (void)size;
    (void)state;
    return not_supported(c, "fmi2DeSerializeFMUstate", "canSerializeFMUstate is false");
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[], size_t nUnknown,
                                        const fmi2ValueReference vKnown[], size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown;
    (void)nUnknown;
    (void)vKnown;
    (void)nKnown;
    (void)dvKnown;
    (void)dvUnknown;
    return not_supported(c, "fmi2GetDirectionalDerivative", "providesDirectionalDerivative is false");
}

/* ---- co-simulation ---- */

fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                       const fmi2Integer order[], const fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return not_supported(c, "fmi2SetRealInputDerivatives", "canInterpolateInputs is false");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                                        const fmi2Integer order[], fmi2Real value[])
{
    (void)vr;
    (void)nvr;
    (void)order;
    (void)value;
    return not_supported(c, "fmi2GetRealOutputDerivatives", "maxOutputDerivativeOrder is 0");
}

fmi2Status fmi2DoStep(fmi2Component comp, fmi2Real currentCommunicationPoint, fmi2Real communicationStepSize,
                      fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    fw_instance* c = comp;
    (void)noSetFMUStatePriorToCurrentPoint;
    const double t = currentCommunicationPoint, h = communicationStepSize;
    if (!allowed(c, "fmi2DoStep", ST_STEP_COMPLETE)) return fmi2Error;
    if (!(h > 0.0)) {
        fw_log(c, fmi2Error, NULL, "fmi2DoStep: communicationStepSize %g must be positive", h);
        return fmi2Error;
    }
    /* A master whose time drifts from the FMU's is a bug worth reporting: the tolerance covers the rounding of
     * nanoseconds to double, not lost or repeated steps. */
    if (fabs(t - c->v.time) > 1e-9 + 1e-12 * fabs(t)) {
        fw_log(c, fmi2Error, NULL, "fmi2DoStep: currentCommunicationPoint %.17g differs from the FMU's time %.17g",
               t, c->v.time);
        return fmi2Error;
    }
    if (c->stop_defined && t + h > c->stop_time + 1e-9 + 1e-12 * fabs(c->stop_time)) {
        fw_log(c, fmi2Error, NULL, "fmi2DoStep: step to %.17g goes beyond stopTime %.17g", t + h, c->stop_time);
        return fmi2Error;
    }
#ifdef FW_ASYNC
    if (c->cb.stepFinished) return start_async_step(c, t, h);
#endif
    return run_step(c, t, h);
}

fmi2Status fmi2CancelStep(fmi2Component comp)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2CancelStep", ST_STEP_IN_PROGRESS)) return fmi2Error;
#ifdef FW_ASYNC
    /* The step's arithmetic cannot be interrupted: wait for it, then mark it canceled (only terminate, reset or
     * free follow). stepFinished is still called by the worker. */
    while (get_state(c) == ST_STEP_IN_PROGRESS) sched_yield();
    pthread_mutex_lock(&c->lock);
    if (c->state == ST_STEP_COMPLETE) c->state = ST_STEP_CANCELED; /* a failed step keeps its failure */
    pthread_mutex_unlock(&c->lock);
#endif
    return fmi2OK;
}

#define STATUS_STATES (ST_AFTER_INIT | ST_STEP_IN_PROGRESS | ST_FATAL)

fmi2Status fmi2GetStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Status* value)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetStatus", STATUS_STATES) || !value) return fmi2Error;
    if (s != fmi2DoStepStatus) return fmi2Discard; /* the only fmi2Status-valued kind */
    pthread_mutex_lock(&c->lock);
    *value = c->state == ST_STEP_IN_PROGRESS ? fmi2Pending : c->last_step_status;
    pthread_mutex_unlock(&c->lock);
    return fmi2OK;
}

fmi2Status fmi2GetRealStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Real* value)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetRealStatus", STATUS_STATES) || !value) return fmi2Error;
    if (s != fmi2LastSuccessfulTime) return fmi2Discard;
    if (get_state(c) == ST_STEP_IN_PROGRESS) return fmi2Discard; /* the worker owns the time */
    *value = c->v.time;
    return fmi2OK;
}

fmi2Status fmi2GetIntegerStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Integer* value)
{
    fw_instance* c = comp;
    (void)s;
    (void)value;
    if (!allowed(c, "fmi2GetIntegerStatus", STATUS_STATES)) return fmi2Error;
    return fmi2Discard; /* FMI 2.0 defines no Integer status */
}

fmi2Status fmi2GetBooleanStatus(fmi2Component comp, const fmi2StatusKind s, fmi2Boolean* value)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetBooleanStatus", STATUS_STATES) || !value) return fmi2Error;
    if (s != fmi2Terminated) return fmi2Discard;
    *value = fmi2False; /* these models never ask to end the simulation */
    return fmi2OK;
}

fmi2Status fmi2GetStringStatus(fmi2Component comp, const fmi2StatusKind s, fmi2String* value)
{
    fw_instance* c = comp;
    if (!allowed(c, "fmi2GetStringStatus", STATUS_STATES) || !value) return fmi2Error;
    if (s != fmi2PendingStatus) return fmi2Discard;
    *value = get_state(c) == ST_STEP_IN_PROGRESS ? "step in progress on the worker thread" : "";
    return fmi2OK;
}
