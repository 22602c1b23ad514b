#include "adas/vehicle/weather.h"

#include <algorithm>

namespace adas::vehicle {

double wet_friction_factor(double precipitation_mm_h)
{
    const double p = std::max(precipitation_mm_h, 0.0);
    return 1.0 - 0.45 * p / (p + 2.5);
}

} // namespace adas::vehicle
