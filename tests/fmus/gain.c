/* gain: y = k·u, from the current u at the exit of initialisation and at the end of every step. */
#include "fmu_framework.h"

enum { U, Y, K }; /* Real value references */

static const fw_variable reals[] = {
    [U] = {.name = "u", .causality = FW_INPUT, .real_start = 0.0},
    [Y] = {.name = "y", .causality = FW_OUTPUT},
    [K] = {.name = "k", .causality = FW_PARAMETER, .real_start = 1.0},
};

static void outputs(fw_instance* c, fw_values* v)
{
    (void)c;
    v->r[Y] = v->r[K] * v->r[U];
}

const fw_model fw_this_model = {
    .reals = reals,
    .n_reals = sizeof reals / sizeof reals[0],
    .outputs = outputs,
};
