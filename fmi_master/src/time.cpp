#include "adas/core/time.h"

#include <cctype>
#include <cstdlib>

#include "adas/core/error.h"

namespace adas {

sim_duration parse_duration(const std::string& text)
{
    const char* begin = text.c_str();
    char* end = nullptr;
    double value = std::strtod(begin, &end);
    if (end == begin || !std::isfinite(value) || value < 0)
        throw error("invalid duration '" + text + "': expected a non-negative number with an optional unit s, ms, us or ns");
    std::string unit(end);
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front()))) unit.erase(unit.begin());
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.pop_back();
    double scale = 1.0;
    if (unit.empty() || unit == "s") scale = 1.0;
    else if (unit == "ms") scale = 1e-3;
    else if (unit == "us") scale = 1e-6;
    else if (unit == "ns") scale = 1e-9;
    else throw error("invalid duration '" + text + "': unknown unit '" + unit + "' (use s, ms, us or ns)");
    const double seconds = value * scale;
    // Simulated time counts whole nanoseconds in an int64 (≈ 292 years).
    if (seconds > 9.2e9)
        throw error("invalid duration '" + text + "': longer than simulated time can count (at most 9.2e9 s, ≈ 292 years)");
    const sim_duration d = from_seconds(seconds);
    if (d.count() == 0 && seconds > 0)
        throw error("invalid duration '" + text + "': shorter than 1 ns, the resolution of simulated time");
    return d;
}

} // namespace adas
