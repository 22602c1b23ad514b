#ifndef SC_CALIBRATION_H
#define SC_CALIBRATION_H
/* The calibratable parameters of the SC firmware's LKA and ATC (docs/calibration.md): their build-time values are
 * lka_default_params() / atc_default_params(); the VP may set others by name when it loads the image. */
#include "adas_apps/atc.h"
#include "adas_apps/lka.h"

/* The LKA's parameters as calibrated (sc_cal_lka.c). */
void sc_calibrated_lka_params(lka_params* p);
/* The ATC's parameters as calibrated (sc_cal_atc.c). */
void sc_calibrated_atc_params(atc_params* p);
/* After every lka_step(): lka_enable 0 hands the wheel back (active 0, steer 0); lka_test_load busy-loops that
 * many iterations (fault injection for tests: an LKA job that overruns its period). */
void sc_lka_after_step(lka_outputs* o);

#endif
