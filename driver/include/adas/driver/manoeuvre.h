#pragma once
/// Scripted manoeuvres of the driver model: what to do at a time or at a travelled distance (docs/driver.md
/// "Manoeuvre file"). One entry per line: `<trigger> <action> [arguments]`, `#` starts a comment.
///     t=5 lka_mode 2            at 5 s: LKA mode 2 (avoid departure)
///     s=120 lane_select 1       after 120 m: the incoming lane
///     t=8 throttle 0.6 2        at 8 s: throttle 0.6 for 2 s (brake released)
///     t=12 speed 8.5            target speed 8.5 m/s instead of the speed limit; `speed off` ends the override
///     s=300 stop                brake to a standstill and stay (until a later `speed`)
#include <filesystem>
#include <string>
#include <vector>

#include "adas/core/time.h"

namespace adas::driver {

/// What a manoeuvre does.
enum class manoeuvre_action { lka_mode, lane_select, throttle_pulse, speed, speed_off, stop };

/// One scripted manoeuvre.
struct manoeuvre {
    bool at_distance = false;      ///< trigger: false at time `time`, true at travelled distance `distance`
    sim_time time{};               ///< when at_distance is false
    double distance = 0.0;         ///< [m] when at_distance is true
    manoeuvre_action action = manoeuvre_action::stop;
    int mode = 0;                  ///< lka_mode (0..2) or lane_select (0..1)
    double value = 0.0;            ///< throttle_pulse: pedal 0..1; speed: target [m/s]
    sim_duration duration{};       ///< throttle_pulse: how long
    int line = 0;                  ///< line in its file, for messages
};

/// Parses manoeuvre text; `file` names it in messages ("file:line: ..."). Throws adas::error.
std::vector<manoeuvre> parse_manoeuvres(const std::string& text, const std::string& file);

/// Reads and parses a manoeuvre file. Throws adas::error (unreadable file, or a parse error with file:line).
std::vector<manoeuvre> load_manoeuvres(const std::filesystem::path& file);

} // namespace adas::driver
