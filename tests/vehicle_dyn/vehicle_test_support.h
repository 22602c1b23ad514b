#pragma once
// Helpers for the vehicle suites: building a simulation, stepping it with a simple automatic shifter, test nets.
#include <cmath>
#include <functional>
#include <string>

#include "adas/vehicle/vehicle_simulation.h"

namespace adas::vehicle::test {

inline constexpr double g = 9.81;
inline constexpr double kmh = 1.0 / 3.6; ///< km/h → m/s

/// Path of a test net built by netconvert (tests/vehicle_dyn/nets).
inline std::string test_net(const std::string& name) { return std::string(ADAS_VEHICLE_TEST_NET_DIR) + "/" + name + ".net.xml"; }

/// A configuration on flat ground without a net, facing east at the origin.
inline simulation_config flat(const std::string& vehicle, double speed_m_s = 0, int gear = 0)
{
    simulation_config c;
    c.vehicle = vehicle;
    c.start_speed_m_s = speed_m_s;
    c.start_gear = gear;
    return c;
}

/// Runs `sim` in steps of `step` until `done` or `max_s` simulated seconds; `drive` sets the inputs before each
/// step. Returns the simulated time at the end [s].
inline double run(vehicle_simulation& sim, double max_s, const std::function<void(simulation_inputs&)>& drive,
                  const std::function<bool()>& done = {}, sim_duration step = std::chrono::milliseconds(10))
{
    simulation_inputs in;
    const double t0 = to_seconds(sim.elapsed());
    while (to_seconds(sim.elapsed()) - t0 < max_s - 1e-9) {
        drive(in);
        sim.set_inputs(in);
        sim.step(step);
        if (done && done()) break;
    }
    return to_seconds(sim.elapsed()) - t0;
}

/// Full-throttle shifter: first gear from rest, up one gear at `up_rpm` when the clutch is released.
struct upshifter {
    double up_rpm;
    int max_gear = 6;
    int cmd = 1;
    void operator()(const simulation_outputs& o, simulation_inputs& in)
    {
        if (o.clutch_released && o.gear == cmd && o.engine_rpm > up_rpm && cmd < max_gear) ++cmd;
        in.gear_cmd = cmd;
    }
};

} // namespace adas::vehicle::test
