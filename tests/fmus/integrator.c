/* integrator (and async_integrator, built with FW_ASYNC): x(0) = x0, x += h·u per step (explicit Euler with the
 * input held over the step). */
#include "fmu_framework.h"

enum { U, X, X0 }; /* Real value references */

static const fw_variable reals[] = {
    [U] = {.name = "u", .causality = FW_INPUT, .real_start = 0.0},
    [X] = {.name = "x", .causality = FW_OUTPUT},
    [X0] = {.name = "x0", .causality = FW_PARAMETER, .real_start = 0.0},
};

static void init(fw_instance* c, fw_values* v)
{
    (void)c;
    v->r[X] = v->r[X0];
}

static fmi2Status step(fw_instance* c, fw_values* v, double t, double h)
{
    (void)c;
    (void)t;
    v->r[X] += h * v->r[U];
    return fmi2OK;
}

const fw_model fw_this_model = {
    .reals = reals,
    .n_reals = sizeof reals / sizeof reals[0],
    .init = init,
    .step = step,
};
