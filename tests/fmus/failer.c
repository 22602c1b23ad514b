/* failer: the first doStep(t, h) with t >= fail_at - 1e-9 logs "failing on purpose" in the category of `status` and
 * returns status (2 Discard, 3 Error, 4 Fatal; 0 or 1 let the step succeed with that status). t follows time. */
#include "fmu_framework.h"

enum { FAIL_AT, T }; /* Real */
enum { STATUS };     /* Integer */

static const fw_variable reals[] = {
    [FAIL_AT] = {.name = "fail_at", .causality = FW_PARAMETER, .real_start = 1.0},
    [T] = {.name = "t", .causality = FW_OUTPUT},
};
static const fw_variable integers[] = {
    [STATUS] = {.name = "status", .causality = FW_PARAMETER, .int_start = fmi2Error},
};

static void outputs(fw_instance* c, fw_values* v)
{
    (void)c;
    v->r[T] = v->time;
}

static fmi2Status step(fw_instance* c, fw_values* v, double t, double h)
{
    (void)h;
    if (t < v->r[FAIL_AT] - 1e-9) return fmi2OK;
    int s = v->i[STATUS];
    if (s < fmi2OK || s > fmi2Fatal) {
        fw_log(c, fmi2Error, NULL, "status parameter %d is not an fmi2Status from 0 to 4", s);
        return fmi2Error;
    }
    fw_log(c, (fmi2Status)s, NULL, "failing on purpose at t=%g", t);
    return (fmi2Status)s;
}

const fw_model fw_this_model = {
    .reals = reals,
    .n_reals = sizeof reals / sizeof reals[0],
    .integers = integers,
    .n_integers = sizeof integers / sizeof integers[0],
    .outputs = outputs,
    .step = step,
};
