/* mass_native: the FIP example's point mass as an ordinary in-process FMU (on the test-FMU framework), for the
 * benchmark against the tool FMU and for the bit-for-bit comparison in scenarios/examples/mass.ssd. The
 * arithmetic is mass_dynamics.h, the same the tool uses; the variables and value references are those
 * fip-package assigns from mass.json (in order per type). */
#include "fmu_framework.h"
#include "mass_dynamics.h"

enum { FORCE, MASS, DAMPING, X0, V0, POSITION, VELOCITY }; /* Real */
enum { STEPS };                                            /* Integer */
enum { MOVING };                                           /* Boolean */
enum { STATE };                                            /* String */

static const fw_variable reals[] = {
    [FORCE] = {.name = "force", .causality = FW_INPUT, .real_start = 0.0},
    [MASS] = {.name = "mass", .causality = FW_PARAMETER, .real_start = 1.0},
    [DAMPING] = {.name = "damping", .causality = FW_PARAMETER, .real_start = 0.5},
    [X0] = {.name = "x0", .causality = FW_PARAMETER, .real_start = 0.0},
    [V0] = {.name = "v0", .causality = FW_PARAMETER, .real_start = 0.0},
    [POSITION] = {.name = "position", .causality = FW_OUTPUT},
    [VELOCITY] = {.name = "velocity", .causality = FW_OUTPUT},
};
static const fw_variable integers[] = {
    [STEPS] = {.name = "steps", .causality = FW_OUTPUT},
};
static const fw_variable booleans[] = {
    [MOVING] = {.name = "moving", .causality = FW_OUTPUT},
};
static const fw_variable strings[] = {
    [STATE] = {.name = "state", .causality = FW_OUTPUT, .string_start = "rest"},
};

static void init(fw_instance* c, fw_values* v)
{
    (void)c;
    v->r[POSITION] = v->r[X0];
    v->r[VELOCITY] = v->r[V0];
    v->i[STEPS] = 0;
}

static void outputs(fw_instance* c, fw_values* v)
{
    const mass_state s = {v->r[POSITION], v->r[VELOCITY]};
    v->b[MOVING] = mass_moving(&s) ? fmi2True : fmi2False;
    fw_set_string(c, v, STATE, mass_state_name(&s));
}

static fmi2Status step(fw_instance* c, fw_values* v, double t, double h)
{
    (void)t;
    if (!(v->r[MASS] > 0)) {
        fw_log(c, fmi2Error, "logStatusError", "mass must be positive, it is %g kg (set the parameter mass)",
               v->r[MASS]);
        return fmi2Error;
    }
    mass_state s = {v->r[POSITION], v->r[VELOCITY]};
    mass_step(&s, v->r[FORCE], v->r[MASS], v->r[DAMPING], h);
    v->r[POSITION] = s.position;
    v->r[VELOCITY] = s.velocity;
    v->i[STEPS] += 1;
    return fmi2OK;
}

const fw_model fw_this_model = {
    .reals = reals,
    .n_reals = sizeof reals / sizeof reals[0],
    .integers = integers,
    .n_integers = sizeof integers / sizeof integers[0],
    .booleans = booleans,
    .n_booleans = sizeof booleans / sizeof booleans[0],
    .strings = strings,
    .n_strings = sizeof strings / sizeof strings[0],
    .init = init,
    .outputs = outputs,
    .step = step,
};
