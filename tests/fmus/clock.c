/* clock: time = the communication point the FMU is at (t + h after each step, the start time after
 * initialisation). */
#include "fmu_framework.h"

enum { TIME }; /* Real */

static const fw_variable reals[] = {
    [TIME] = {.name = "time", .causality = FW_OUTPUT},
};

static void outputs(fw_instance* c, fw_values* v)
{
    (void)c;
    v->r[TIME] = v->time;
}

const fw_model fw_this_model = {
    .reals = reals,
    .n_reals = sizeof reals / sizeof reals[0],
    .outputs = outputs,
};
