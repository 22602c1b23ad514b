/* The ATC's calibration (docs/calibration.md); defaults = atc_default_params(). */
#include "adas_apps/calibration.h"
#include "sc_calibration.h"

ADAS_CAL_F64(atc_upshift_rpm, 3500.0, 500.0, 8000.0, "1/min", "shift up above this engine speed");
ADAS_CAL_F64(atc_downshift_rpm, 1500.0, 500.0, 8000.0, "1/min", "shift down below this engine speed");
ADAS_CAL_F64(atc_kickdown_rpm, 2200.0, 500.0, 8000.0, "1/min", "kick down below this engine speed ...");
ADAS_CAL_F64(atc_kickdown_throttle, 0.9, 0.0, 1.0, "", "... at this throttle or more");
ADAS_CAL_F64(atc_start_throttle, 0.05, 0.0, 1.0, "", "leave neutral above this throttle");
ADAS_CAL_F64(atc_min_gear_time, 1.0, 0.0, 10.0, "s", "minimum time between two gear commands");
ADAS_CAL_I32(atc_max_gear, 6, 1, 6, "", "highest forward gear");

void sc_calibrated_atc_params(atc_params* p)
{
    atc_default_params(p);
    p->upshift_rpm = atc_upshift_rpm;
    p->downshift_rpm = atc_downshift_rpm;
    p->kickdown_rpm = atc_kickdown_rpm;
    p->kickdown_throttle = atc_kickdown_throttle;
    p->start_throttle = atc_start_throttle;
    p->min_gear_time = atc_min_gear_time;
    p->max_gear = atc_max_gear;
}
