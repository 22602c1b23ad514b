#pragma once
/// Weather as the vehicle sees it: precipitation lowers the tyre–road friction, visibility limits the lane camera.
namespace adas::vehicle {

/// The weather parameters.
struct weather {
    double precipitation_mm_h = 0; ///< rain rate [mm/h]: 0 dry, ~2.5 moderate, ~10 heavy rain
    double visibility_m = 1000;    ///< meteorological visibility [m] (fog); the lane camera sees no farther
};

/// Friction factor of a wet road relative to dry: 1 − 0.45·p/(p + 2.5 mm/h), i.e. 1 dry, 0.78 at 2.5 mm/h,
/// 0.64 at 10 mm/h, tending to 0.55 in a downpour (typical wet-asphalt values: 0.5–0.8 of dry).
double wet_friction_factor(double precipitation_mm_h);

} // namespace adas::vehicle
