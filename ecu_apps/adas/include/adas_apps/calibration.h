#ifndef ADAS_APPS_CALIBRATION_H
#define ADAS_APPS_CALIBRATION_H
/* Calibration: parameters the VP (or a calibration tool) sets by name when the firmware is loaded, without a
 * rebuild (docs/calibration.md). Each parameter is a const volatile object in section .calibration (volatile: the
 * compiler may not fold its build-time value into the code) and an entry in section .calibration_table naming it
 * with its type, range, unit and meaning — what an A2L file describes for a real ECU. The linker script keeps both
 * and marks the table with __calibration_table_start / __calibration_table_end.
 *
 *     ADAS_CAL_F64(lka_distance_gain, 1.0, -10.0, 10.0, "", "factor on d_diff / w_road (Algorithm 1: 1)");
 *     ... lka_p.distance_gain = lka_distance_gain;
 *
 * The entry's layout (7 words on the 32-bit ARM) is what vp/src/calibration.cpp reads. */
#include <stdint.h>

typedef struct {
    const char* name;
    const volatile void* value;
    uint32_t type; /* ADAS_CAL_TYPE_F64 or ADAS_CAL_TYPE_I32 */
    float min, max;
    const char* unit;
    const char* description;
} adas_cal_entry;

#define ADAS_CAL_TYPE_F64 1u
#define ADAS_CAL_TYPE_I32 2u

#define ADAS_CAL_DEFINE_(ctype, typecode, name, start, lo, hi, unit, text)                                           \
    const volatile ctype name __attribute__((section(".calibration"), used)) = (start);                          \
    static const adas_cal_entry name##_cal_entry__ __attribute__((section(".calibration_table"), used)) = {      \
        #name, &name, typecode, (lo), (hi), unit, text}

/* A double parameter `name` starting at `start`, settable within [lo, hi]. */
#define ADAS_CAL_F64(name, start, lo, hi, unit, text) ADAS_CAL_DEFINE_(double, ADAS_CAL_TYPE_F64, name, start, lo, hi, unit, text)
/* An int32_t parameter. */
#define ADAS_CAL_I32(name, start, lo, hi, unit, text) ADAS_CAL_DEFINE_(int32_t, ADAS_CAL_TYPE_I32, name, start, lo, hi, unit, text)

#endif
