/* The LKA's calibration (docs/calibration.md); defaults = lka_default_params(). */
#include "adas_apps/calibration.h"
#include "sc_calibration.h"

ADAS_CAL_I32(lka_enable, 1, 0, 1, "", "1: the LKA steers in the mode the driver selects; 0: never (as lka_mode 0)");
ADAS_CAL_F64(lka_angle_gain, 1.0, -10.0, 10.0, "", "factor on veh_road_angle + seg_rel_yaw (Algorithm 1: 1)");
ADAS_CAL_F64(lka_distance_gain, 1.0, -10.0, 10.0, "", "factor on d_diff / w_road (Algorithm 1: 1)");
ADAS_CAL_F64(lka_max_steer, 0.3, 0.0, 0.6, "rad", "road-wheel angle limit of the assistant");
ADAS_CAL_F64(lka_departure_dist, 1.2, 0.0, 3.0, "m", "mode 2 takes over when a line is nearer");
ADAS_CAL_F64(lka_release_dist, 1.6, 0.0, 3.0, "m", "mode 2 hands back when both lines are farther");
ADAS_CAL_I32(lka_test_load, 0, 0, 10000000, "loops", "fault injection: busy loop iterations added to every LKA job");

void sc_calibrated_lka_params(lka_params* p)
{
    lka_default_params(p);
    p->angle_gain = lka_angle_gain;
    p->distance_gain = lka_distance_gain;
    p->max_steer = lka_max_steer;
    p->departure_dist = lka_departure_dist;
    p->release_dist = lka_release_dist;
}

void sc_lka_after_step(lka_outputs* o)
{
    if (!lka_enable) {
        o->steer = 0.0;
        o->active = 0;
    }
    for (volatile int32_t i = 0; i < lka_test_load; ++i) {
    }
}
