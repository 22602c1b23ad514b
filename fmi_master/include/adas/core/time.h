#pragma once
/// Simulated time: integer nanoseconds everywhere; double seconds only at the FMI API boundary.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

namespace adas {

/// A span of simulated time, in integer nanoseconds.
using sim_duration = std::chrono::duration<std::int64_t, std::nano>;

/// A point of simulated time since the experiment's epoch (t = 0 s).
/// It has no now(): simulated time can never be confused with wall time.
struct sim_clock {
    using rep = std::int64_t;
    using period = std::nano;
    using duration = sim_duration;
    using time_point = std::chrono::time_point<sim_clock, sim_duration>;
    static constexpr bool is_steady = true;
    static time_point now() = delete;
};
using sim_time = sim_clock::time_point;

/// Seconds (FMI double) to the nearest nanosecond.
inline sim_duration from_seconds(double s) { return sim_duration{static_cast<std::int64_t>(std::llround(s * 1e9))}; }
/// Nanoseconds to FMI double seconds.
/// Division (not multiplication by 1e-9) so that whole milliseconds give the nearest double: 990 ms → 0.99.
inline double to_seconds(sim_duration d) { return static_cast<double>(d.count()) / 1e9; }
inline double to_seconds(sim_time t) { return to_seconds(t.time_since_epoch()); }
inline sim_time at_seconds(double s) { return sim_time{from_seconds(s)}; }

/// Parses a duration such as "2ms", "0.02", "20 ms", "1s", "500us", "100ns" (plain number = seconds).
/// Throws adas::error on anything else.
sim_duration parse_duration(const std::string& text);

} // namespace adas
