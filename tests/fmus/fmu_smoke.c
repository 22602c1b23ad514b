/* fmu_smoke <fmu-dir>: loads the test FMUs' binaries from <fmu-dir>/<name>/binaries/linux64/<name>.so with dlopen,
 * instantiates them with the GUID of <fmu-dir>/<name>/modelDescription.xml and checks their arithmetic, state
 * machine and error paths. Independent of the master; exits non-zero on any mismatch. */
#include <dlfcn.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adas/fmi/fmi2.h"

static int failures;
static const char* fmu_dir;

#define CHECK(cond, ...)                                                                                               \
    do {                                                                                                               \
        if (!(cond)) {                                                                                                 \
            ++failures;                                                                                                \
            fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond);                                            \
            fprintf(stderr, __VA_ARGS__);                                                                              \
            fputc('\n', stderr);                                                                                       \
        }                                                                                                              \
    } while (0)
#define CHECK_OK(call) CHECK((call) == fmi2OK, "%s", "expected fmi2OK")
#define CHECK_NEAR(a, b, tol) CHECK(fabs((a) - (b)) <= (tol), "%.17g != %.17g", (double)(a), (double)(b))

/* ---- the FMI functions of one binary ---- */

#define FMI2_FUNCTIONS(X)                                                                                              \
    X(GetTypesPlatform) X(GetVersion) X(SetDebugLogging) X(Instantiate) X(FreeInstance) X(SetupExperiment)           \
    X(EnterInitializationMode) X(ExitInitializationMode) X(Terminate) X(Reset) X(GetReal) X(GetInteger)               \
    X(GetBoolean) X(GetString) X(SetReal) X(SetInteger) X(SetBoolean) X(SetString) X(GetFMUstate) X(SetFMUstate)     \
    X(FreeFMUstate) X(SerializedFMUstateSize) X(SerializeFMUstate) X(DeSerializeFMUstate)                             \
    X(GetDirectionalDerivative) X(SetRealInputDerivatives) X(GetRealOutputDerivatives) X(DoStep) X(CancelStep)       \
    X(GetStatus) X(GetRealStatus) X(GetIntegerStatus) X(GetBooleanStatus) X(GetStringStatus)

typedef struct {
    void* handle;
    char guid[128];
#define MEMBER(f) fmi2##f##TYPE* f;
    FMI2_FUNCTIONS(MEMBER)
#undef MEMBER
} fmu;

/* Reads guid="..." from the generated modelDescription.xml (the only attribute of that name). */
static int read_guid(const char* name, char* guid, size_t size)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/modelDescription.xml", fmu_dir, name);
    FILE* f = fopen(path, "rb");
    if (!f) return 0;
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    const char* p = strstr(text, "guid=\"");
    if (!p) return 0;
    p += 6;
    const char* e = strchr(p, '"');
    if (!e || (size_t)(e - p) >= size) return 0;
    memcpy(guid, p, (size_t)(e - p));
    guid[e - p] = '\0';
    return 1;
}

/* Loads <name>; `missing` counts the functions the binary does not export. */
static int load(const char* name, fmu* m, int* missing)
{
    memset(m, 0, sizeof *m);
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/binaries/linux64/%s.so", fmu_dir, name, name);
    m->handle = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!m->handle) {
        fprintf(stderr, "FAIL cannot load %s: %s\n", path, dlerror());
        ++failures;
        return 0;
    }
    if (!read_guid(name, m->guid, sizeof m->guid)) {
        fprintf(stderr, "FAIL no guid in %s/%s/modelDescription.xml\n", fmu_dir, name);
        ++failures;
        return 0;
    }
    *missing = 0;
#define RESOLVE(f)                                                                                                     \
    m->f = (fmi2##f##TYPE*)dlsym(m->handle, "fmi2" #f);                                                                \
    if (!m->f) ++*missing;
    FMI2_FUNCTIONS(RESOLVE)
#undef RESOLVE
    return 1;
}

/* Loads an FMU that must export every function. */
static int load_complete(const char* name, fmu* m)
{
    int missing = 0;
    if (!load(name, m, &missing)) return 0;
    CHECK(missing == 0, "%s lacks %d FMI functions", name, missing);
    return missing == 0;
}

static void unload(fmu* m)
{
    if (m->handle) dlclose(m->handle);
    m->handle = NULL;
}

/* ---- callbacks ---- */

static char last_log[1024];
static fmi2Status last_log_status;
static int verbose;

static void logger(fmi2ComponentEnvironment env, fmi2String instance, fmi2Status status, fmi2String category,
                   fmi2String message, ...)
{
    (void)env;
    va_list ap;
    va_start(ap, message);
    vsnprintf(last_log, sizeof last_log, message, ap);
    va_end(ap);
    last_log_status = status;
    if (verbose) fprintf(stderr, "  [%s %s %d] %s\n", instance, category, (int)status, last_log);
}

static pthread_mutex_t step_lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t step_cond = PTHREAD_COND_INITIALIZER;
static int steps_finished;
static fmi2Status finished_status;

static void step_finished(fmi2ComponentEnvironment env, fmi2Status status)
{
    CHECK(env == (void*)&steps_finished, "%s", "stepFinished got the wrong componentEnvironment");
    pthread_mutex_lock(&step_lock);
    ++steps_finished;
    finished_status = status;
    pthread_cond_signal(&step_cond);
    pthread_mutex_unlock(&step_lock);
}

static const fmi2CallbackFunctions sync_callbacks = {logger, calloc, free, NULL, NULL};
static const fmi2CallbackFunctions async_callbacks = {logger, calloc, free, step_finished, &steps_finished};

static fmi2Component instantiate(fmu* m, const char* name, const fmi2CallbackFunctions* cb)
{
    fmi2Component c = m->Instantiate(name, fmi2CoSimulation, m->guid, "file:///nonexistent", cb, fmi2False, fmi2False);
    CHECK(c != NULL, "fmi2Instantiate(%s) returned NULL: %s", name, last_log);
    return c;
}

/* setupExperiment(0, stop) and enterInitializationMode. */
static fmi2Status initialise(fmu* m, fmi2Component c, double stop)
{
    fmi2Status s = m->SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2True, stop);
    return s == fmi2OK ? m->EnterInitializationMode(c) : s;
}

static void set_real(fmu* m, fmi2Component c, fmi2ValueReference vr, double v) { CHECK_OK(m->SetReal(c, &vr, 1, &v)); }

static double get_real(fmu* m, fmi2Component c, fmi2ValueReference vr)
{
    double v = NAN;
    CHECK_OK(m->GetReal(c, &vr, 1, &v));
    return v;
}

/* ---- the FMUs ---- */

static void test_gain(void)
{
    fmu m;
    if (!load_complete("gain", &m)) return;
    CHECK(strcmp(m.GetVersion(), "2.0") == 0, "%s", m.GetVersion());
    CHECK(strcmp(m.GetTypesPlatform(), "default") == 0, "%s", m.GetTypesPlatform());
    fmi2Component c = instantiate(&m, "gain", &sync_callbacks);
    if (!c) return;
    double y;
    fmi2ValueReference vr_y = 1;
    CHECK(m.GetReal(c, &vr_y, 1, &y) == fmi2Error, "%s", "get before initialisation must fail");
    CHECK(m.DoStep(c, 0.0, 0.1, fmi2True) == fmi2Error, "%s", "doStep before initialisation must fail");
    CHECK(strstr(last_log, "fmi2DoStep") != NULL, "no log for the wrong state: '%s'", last_log);
    CHECK_OK(initialise(&m, c, 1.0));
    set_real(&m, c, 2, 2.0); /* k */
    set_real(&m, c, 0, 3.0); /* u */
    CHECK_NEAR(get_real(&m, c, 1), 6.0, 0.0);
    CHECK_OK(m.ExitInitializationMode(c));
    double k = 5.0;
    fmi2ValueReference vr_k = 2, vr_bad = 7;
    CHECK(m.SetReal(c, &vr_k, 1, &k) == fmi2Error, "%s", "a fixed parameter must not change after initialisation");
    CHECK(m.SetReal(c, &vr_y, 1, &k) == fmi2Error, "%s", "an output must not be set");
    CHECK(m.GetReal(c, &vr_bad, 1, &y) == fmi2Error, "%s", "unknown value reference must fail");
    CHECK(strstr(last_log, "unknown value reference 7") != NULL, "log: '%s'", last_log);
    for (int i = 0; i < 10; ++i) {
        set_real(&m, c, 0, i);
        CHECK_NEAR(get_real(&m, c, 1), i == 0 ? 6.0 : 2.0 * (i - 1), 0.0); /* y follows u only after a step */
        CHECK_OK(m.DoStep(c, i * 0.1, 0.1, fmi2True));
        CHECK_NEAR(get_real(&m, c, 1), 2.0 * i, 0.0);
    }
    fmi2Status s = fmi2Fatal;
    CHECK_OK(m.GetStatus(c, fmi2DoStepStatus, &s));
    CHECK(s == fmi2OK, "last step status %d", (int)s);
    CHECK(m.DoStep(c, 0.5, 0.1, fmi2True) == fmi2Error, "%s", "a step from the wrong time must fail");
    CHECK(m.DoStep(c, 1.0, 0.1, fmi2True) == fmi2Error, "%s", "a step beyond stopTime must fail");
    CHECK_OK(m.Terminate(c));
    CHECK(m.DoStep(c, 1.0, 0.1, fmi2True) == fmi2Error, "%s", "doStep after terminate must fail");
    m.FreeInstance(c);
    unload(&m);
}

/* x0 = 0, u = 2, h = 0.1, 10 steps: x = 2 (also with a state saved at step 5 and restored). */
static void run_integrator(fmu* m, fmi2Component c, int async)
{
    CHECK_OK(initialise(m, c, 10.0));
    set_real(m, c, 0, 2.0);
    CHECK_NEAR(get_real(m, c, 1), 0.0, 0.0);
    CHECK_OK(m->ExitInitializationMode(c));
    fmi2FMUstate saved = NULL;
    for (int i = 0; i < 10; ++i) {
        if (i == 5) CHECK_OK(m->GetFMUstate(c, &saved));
        fmi2Status s = m->DoStep(c, i * 0.1, 0.1, fmi2True);
        if (async) {
            CHECK(s == fmi2Pending, "async doStep returned %d", (int)s);
            pthread_mutex_lock(&step_lock);
            while (steps_finished == 0) pthread_cond_wait(&step_cond, &step_lock);
            steps_finished = 0;
            pthread_mutex_unlock(&step_lock);
            CHECK(finished_status == fmi2OK, "stepFinished(%d)", (int)finished_status);
            fmi2Status done = fmi2Fatal;
            CHECK_OK(m->GetStatus(c, fmi2DoStepStatus, &done));
            CHECK(done == fmi2OK, "fmi2DoStepStatus %d after stepFinished", (int)done);
        } else {
            CHECK(s == fmi2OK, "doStep returned %d", (int)s);
        }
    }
    CHECK_NEAR(get_real(m, c, 1), 2.0, 1e-12);
    CHECK_OK(m->SetFMUstate(c, saved));
    CHECK_NEAR(get_real(m, c, 1), 1.0, 1e-12);
    double t = 0;
    CHECK_OK(m->GetRealStatus(c, fmi2LastSuccessfulTime, &t));
    CHECK_NEAR(t, 0.5, 1e-12);
    CHECK_OK(m->FreeFMUstate(c, &saved));
    CHECK(saved == NULL, "%s", "fmi2FreeFMUstate must clear the pointer");
    CHECK_OK(m->Terminate(c));
    /* Reset: back to instantiated with start values; x0 = 0.5 this time. */
    CHECK_OK(m->Reset(c));
    CHECK_OK(initialise(m, c, 10.0));
    set_real(m, c, 2, 0.5);
    CHECK_OK(m->ExitInitializationMode(c));
    CHECK_NEAR(get_real(m, c, 0), 0.0, 0.0); /* u back to its start value */
    CHECK_NEAR(get_real(m, c, 1), 0.5, 0.0);
}

static void test_integrator(void)
{
    fmu m;
    if (!load_complete("integrator", &m)) return;
    fmi2Component c = instantiate(&m, "integrator", &sync_callbacks);
    if (c) {
        run_integrator(&m, c, 0);
        m.FreeInstance(c);
    }
    unload(&m);
}

static void test_async_integrator(void)
{
    fmu m;
    if (!load_complete("async_integrator", &m)) return;
    fmi2Component c = instantiate(&m, "async", &async_callbacks);
    if (c) {
        run_integrator(&m, c, 1);
        m.FreeInstance(c);
    }
    c = instantiate(&m, "async_without_callback", &sync_callbacks); /* no stepFinished: synchronous */
    if (c) {
        run_integrator(&m, c, 0);
        m.FreeInstance(c);
    }
    /* Freed while a step is pending: fmi2FreeInstance joins the worker. */
    c = instantiate(&m, "async_freed_pending", &async_callbacks);
    if (c) {
        CHECK_OK(initialise(&m, c, 1.0));
        CHECK_OK(m.ExitInitializationMode(c));
        CHECK(m.DoStep(c, 0.0, 0.1, fmi2True) == fmi2Pending, "%s", "expected fmi2Pending");
        m.FreeInstance(c);
        pthread_mutex_lock(&step_lock);
        CHECK(steps_finished == 1, "stepFinished called %d times", steps_finished);
        steps_finished = 0;
        pthread_mutex_unlock(&step_lock);
    }
    unload(&m);
}

static void test_counter(void)
{
    fmu m;
    if (!load_complete("counter", &m)) return;
    fmi2Component c = instantiate(&m, "counter", &sync_callbacks);
    if (!c) return;
    const fmi2ValueReference vr0 = 0, vr1 = 1;
    CHECK_OK(initialise(&m, c, 1.0));
    const fmi2Integer inc = 3;
    CHECK_OK(m.SetInteger(c, &vr1, 1, &inc));
    char prefix[16];
    strcpy(prefix, "c=");
    const fmi2String p = prefix;
    CHECK_OK(m.SetString(c, &vr1, 1, &p));
    strcpy(prefix, "XX"); /* the FMU must have copied the string */
    CHECK_OK(m.ExitInitializationMode(c));
    fmi2String label = NULL;
    CHECK_OK(m.GetString(c, &vr0, 1, &label));
    CHECK(label && strcmp(label, "c=0") == 0, "label '%s'", label ? label : "(null)");
    for (int i = 0; i < 10; ++i) {
        if (i == 8) { /* disabled for the last two steps */
            const fmi2Boolean off = fmi2False;
            CHECK_OK(m.SetBoolean(c, &vr1, 1, &off));
        }
        CHECK_OK(m.DoStep(c, i * 0.1, 0.1, fmi2True));
    }
    fmi2Integer count = -1;
    fmi2Boolean odd = -1;
    CHECK_OK(m.GetInteger(c, &vr0, 1, &count));
    CHECK_OK(m.GetBoolean(c, &vr0, 1, &odd));
    CHECK_OK(m.GetString(c, &vr0, 1, &label));
    CHECK(count == 24, "count %d", count);
    CHECK(odd == fmi2False, "odd %d", odd);
    CHECK(label && strcmp(label, "c=24") == 0, "label '%s'", label ? label : "(null)");
    CHECK_NEAR(get_real(&m, c, 0), 1.0, 1e-12);
    fmi2String bad = NULL;
    fmi2ValueReference vr2 = 2;
    CHECK(m.GetString(c, &vr2, 1, &bad) == fmi2Error, "%s", "unknown String vr must fail");
    CHECK_OK(m.Terminate(c));
    m.FreeInstance(c);
    unload(&m);
}

static void test_clock_and_failer(void)
{
    fmu m;
    if (load_complete("clock", &m)) {
        fmi2Component c = instantiate(&m, "clock", &sync_callbacks);
        if (c) {
            CHECK_OK(initialise(&m, c, 1.0));
            CHECK_OK(m.ExitInitializationMode(c));
            CHECK_NEAR(get_real(&m, c, 0), 0.0, 0.0);
            for (int i = 0; i < 10; ++i) CHECK_OK(m.DoStep(c, i * 0.1, 0.1, fmi2True));
            CHECK_NEAR(get_real(&m, c, 0), 1.0, 1e-12);
            m.FreeInstance(c);
        }
        unload(&m);
    }
    if (load_complete("failer", &m)) {
        fmi2Component c = instantiate(&m, "failer", &sync_callbacks);
        if (c) {
            CHECK_OK(initialise(&m, c, 10.0));
            set_real(&m, c, 0, 0.5);
            const fmi2ValueReference vr_status = 0;
            const fmi2Integer discard = fmi2Discard;
            CHECK_OK(m.SetInteger(c, &vr_status, 1, &discard));
            CHECK_OK(m.ExitInitializationMode(c));
            int i = 0;
            fmi2Status s = fmi2OK;
            for (; i < 10 && s == fmi2OK; ++i) s = m.DoStep(c, i * 0.1, 0.1, fmi2True);
            CHECK(s == fmi2Discard && i == 6, "step %d returned %d", i, (int)s);
            CHECK(strstr(last_log, "failing on purpose at t=0.5") && last_log_status == fmi2Discard, "log '%s'",
                  last_log);
            CHECK_NEAR(get_real(&m, c, 1), 0.5, 1e-12);
            CHECK_OK(m.Terminate(c));
            m.FreeInstance(c);
        }
        unload(&m);
    }
}

static void test_dahlquist(void)
{
    fmu m;
    if (!load_complete("dahlquist", &m)) return;
    fmi2Component c = instantiate(&m, "dahlquist", &sync_callbacks);
    if (!c) return;
    CHECK_OK(initialise(&m, c, 10.0));
    CHECK_NEAR(get_real(&m, c, 0), 1.0, 0.0);
    CHECK_NEAR(get_real(&m, c, 1), -1.0, 0.0); /* der(x) = -k x */
    CHECK_OK(m.ExitInitializationMode(c));
    fmi2FMUstate saved = NULL;
    CHECK_OK(m.GetFMUstate(c, &saved));
    for (int i = 0; i < 10; ++i) CHECK_OK(m.DoStep(c, i * 0.1, 0.1, fmi2True));
    CHECK_NEAR(get_real(&m, c, 0), pow(0.9, 10), 1e-12);
    CHECK_OK(m.SetFMUstate(c, saved));
    CHECK_NEAR(get_real(&m, c, 0), 1.0, 0.0);
    CHECK_OK(m.DoStep(c, 0.0, 0.5, fmi2True)); /* variable step size */
    CHECK_NEAR(get_real(&m, c, 0), 0.5, 1e-12);
    CHECK_OK(m.FreeFMUstate(c, &saved));
    CHECK(m.SetReal(c, (const fmi2ValueReference[]){2}, 1, (const double[]){3.0}) == fmi2Error, "%s",
          "k is fixed after initialisation");
    CHECK_OK(m.Terminate(c));
    m.FreeInstance(c);
    unload(&m);
}

static void test_variants(void)
{
    fmu m;
    int missing = 0;
    if (load("bad_missing_symbol", &m, &missing)) {
        CHECK(missing == 1 && m.GetString == NULL, "bad_missing_symbol lacks %d functions", missing);
        unload(&m);
    }
    if (load_complete("bad_guid", &m)) {
        last_log[0] = '\0';
        fmi2Component c =
            m.Instantiate("bad", fmi2CoSimulation, m.guid, "", &sync_callbacks, fmi2False, fmi2False);
        CHECK(c == NULL, "%s", "bad_guid must refuse the modelDescription's GUID");
        CHECK(strstr(last_log, "GUID") != NULL && last_log_status == fmi2Error, "log '%s'", last_log);
        if (c) m.FreeInstance(c);
        unload(&m);
    }
    if (load_complete("gain", &m)) {
        fmi2Component c = m.Instantiate("g", fmi2CoSimulation, "{wrong}", "", &sync_callbacks, fmi2False, fmi2False);
        CHECK(c == NULL, "%s", "gain must refuse a wrong GUID");
        c = m.Instantiate("g", fmi2ModelExchange, m.guid, "", &sync_callbacks, fmi2False, fmi2False);
        CHECK(c == NULL, "%s", "model exchange is not supported");
        unload(&m);
    }
    if (load_complete("once_only", &m)) {
        fmi2Component a = instantiate(&m, "first", &sync_callbacks);
        fmi2Component b = m.Instantiate("second", fmi2CoSimulation, m.guid, "", &sync_callbacks, fmi2False, fmi2False);
        CHECK(b == NULL, "%s", "once_only must refuse a second instance");
        if (a) m.FreeInstance(a);
        a = instantiate(&m, "again", &sync_callbacks);
        if (a) m.FreeInstance(a);
        unload(&m);
    }
}

int main(int argc, char** argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: %s <fmu-dir> [-v]\n", argv[0]);
        return 2;
    }
    fmu_dir = argv[1];
    verbose = argc > 2 && strcmp(argv[2], "-v") == 0;
    test_gain();
    test_integrator();
    test_async_integrator();
    test_counter();
    test_clock_and_failer();
    test_dahlquist();
    test_variants();
    if (failures) {
        fprintf(stderr, "fmu_smoke: %d check(s) failed\n", failures);
        return 1;
    }
    printf("fmu_smoke: all checks passed\n");
    return 0;
}
