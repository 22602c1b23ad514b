#pragma once
// Shared helpers of the traffic suites: where the built networks are, options for a test, a straight-line ego.
// Coordinates used by the tests come from the city's grid (sumo-nets.md): a lane centre lies half a lane width right
// of the street's centre line, e.g. eastbound on row 5 at y = 1000 - 1.6 (50 km/h, 3.2 m lanes), northbound on
// column 1 at x = 200 + 1.5 (30 km/h, 3.0 m lanes).
#include <cmath>
#include <filesystem>

#include "adas/traffic/traffic_simulation.h"

namespace adas::traffic::test {

inline const std::filesystem::path nets = ADAS_TEST_NETS_DIR;
inline std::filesystem::path city() { return nets / "city" / "city.sumocfg"; }
inline std::filesystem::path country() { return nets / "country" / "country.sumocfg"; }

/// Options for a test: the city without background traffic unless asked, SUMO_HOME known.
inline traffic_options options(std::filesystem::path cfg = city(), double scale = 0.0)
{
    traffic_options o;
    o.sumocfg = std::move(cfg);
    o.scale = scale;
    o.sumo_home = ADAS_SUMO_HOME;
    return o;
}

/// An ego moving along a straight line at a speed profile.
struct straight_ego {
    ego_input in;
    void advance(double h)
    {
        in.x += in.speed * h * std::cos(in.yaw);
        in.y += in.speed * h * std::sin(in.yaw);
    }
};

/// The ego's start pose of most tests: eastbound on row 5 (y = 1000 - 1.6) on edge n3_5-n4_5, 50.5 m east of node n3_5
/// (x = 650.5), at `speed` m/s.
inline ego_input east_on_row5(double speed) { return {650.5, 998.4, 0.0, speed}; }

inline const sim_duration step20 = std::chrono::milliseconds(20);

} // namespace adas::traffic::test
