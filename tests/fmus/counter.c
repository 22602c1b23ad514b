/* counter: one variable of every type. Each step: if enable, count += inc; odd = count is odd;
 * label = prefix + decimal count; time = t + h. */
#include <stdio.h>

#include "fmu_framework.h"

enum { TIME };          /* Real */
enum { COUNT, INC };    /* Integer */
enum { ODD, ENABLE };   /* Boolean */
enum { LABEL, PREFIX }; /* String */

static const fw_variable reals[] = {
    [TIME] = {.name = "time", .causality = FW_OUTPUT},
};
static const fw_variable integers[] = {
    [COUNT] = {.name = "count", .causality = FW_OUTPUT},
    [INC] = {.name = "inc", .causality = FW_INPUT, .int_start = 1},
};
static const fw_variable booleans[] = {
    [ODD] = {.name = "odd", .causality = FW_OUTPUT},
    [ENABLE] = {.name = "enable", .causality = FW_INPUT, .int_start = fmi2True},
};
static const fw_variable strings[] = {
    [LABEL] = {.name = "label", .causality = FW_OUTPUT, .string_start = ""},
    [PREFIX] = {.name = "prefix", .causality = FW_INPUT, .string_start = "n="},
};

static void init(fw_instance* c, fw_values* v)
{
    (void)c;
    v->i[COUNT] = 0;
}

static void outputs(fw_instance* c, fw_values* v)
{
    v->r[TIME] = v->time;
    v->b[ODD] = (v->i[COUNT] & 1) ? fmi2True : fmi2False;
    char text[256];
    snprintf(text, sizeof text, "%s%d", v->s[PREFIX], v->i[COUNT]);
    fw_set_string(c, v, LABEL, text);
}

static fmi2Status step(fw_instance* c, fw_values* v, double t, double h)
{
    (void)c;
    (void)t;
    (void)h;
    if (v->b[ENABLE]) v->i[COUNT] += v->i[INC];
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
