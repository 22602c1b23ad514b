#pragma once
// A plant for the driver model's unit tests: a point mass whose acceleration is what the driver's pedal
// feed-forward assumes (throttle·throttle_accel − brake·brake_decel, minus a little drag) and a kinematic bicycle on a
// straight lane along +x with lines at y = ±w/2, measured at the front axle like the vehicle's lane camera.
#include <algorithm>
#include <cmath>
#include <functional>

#include "adas/driver/driver_model.h"

namespace adas::driver::test {

/// The ego on a straight lane (centre y = 0) and the world around it.
struct plant {
    double x = 0.0, y = 0.0, yaw = 0.0, v = 0.0; ///< rear axle position, heading, speed
    double lane_width = 3.2;
    bool lines_visible = true;
    double leader_x = -1.0, leader_v = 0.0;      ///< leader's rear bumper (< 0: none); moves at leader_v
    int tls_state = 0;
    double tls_x = -1.0;                          ///< stop line position (< 0: none)
    double route_end_x = -1.0;                    ///< the end of the route (< 0: unknown)
    double speed_limit = 13.9;
    double drag = 0.05;                           ///< [m/s²] resistance the driver has to make up for

    driver_inputs inputs(const driver_params& p) const
    {
        driver_inputs in;
        in.speed = v;
        in.speed_limit = speed_limit;
        const double front = x + p.wheelbase + 1.0; // front bumper 1 m ahead of the front axle
        if (leader_x >= 0) {
            in.leader_gap = leader_x - front;
            in.leader_speed = leader_v;
        }
        if (tls_x >= 0 && tls_x >= front) {
            in.tls_state = tls_state;
            in.tls_dist = tls_x - front;
        }
        if (route_end_x >= 0) in.route_left = std::max(route_end_x - front, 0.0);
        if (lines_visible) {
            // measuring point P: the front axle (as the vehicle's camera in the presets)
            const double my = y + p.wheelbase * std::sin(yaw);
            in.lane_d_left = lane_width / 2 - my;
            in.lane_d_right = lane_width / 2 + my;
            in.lane_width = lane_width;
            in.veh_road_angle = -yaw;
            in.road_angle_valid = true;
            in.lane_index = 0;
        }
        in.yaw = yaw;
        in.gear = 2;
        in.engine_rpm = 2000;
        return in;
    }
    void advance(const drive_sample& s, const driver_params& p, double h)
    {
        double a = s.throttle * p.throttle_accel - s.brake * p.brake_decel - (v > 0 ? drag : 0.0);
        v = std::max(0.0, v + a * h);
        x += v * std::cos(yaw) * h;
        y += v * std::sin(yaw) * h;
        yaw += v / p.wheelbase * std::tan(s.steer_driver) * h;
        if (leader_x >= 0) leader_x += leader_v * h;
    }
    /// The lateral offset of the measuring point P from the lane centre, left positive.
    double offset(const driver_params& p) const { return y + p.wheelbase * std::sin(yaw); }
};

/// Runs `model` on `world` for `seconds` in steps of h; `each` sees every output.
inline void run(driver_model& model, plant& world, double seconds, double h = 0.01,
                const std::function<void(const drive_sample&, const plant&)>& each = {})
{
    const sim_duration step = from_seconds(h);
    sim_time t{};
    const auto n = static_cast<long>(std::llround(seconds / h));
    for (long k = 0; k < n; ++k) {
        const drive_sample s = model.step(t, step, world.inputs(model.params()));
        world.advance(s, model.params(), h);
        t += step;
        if (each) each(s, world);
    }
}

/// Parameters without imperfection (no delay, drift or noise).
inline driver_params perfect()
{
    driver_params p;
    p.reaction_delay = 0;
    p.drift_amplitude = 0;
    p.noise_std = 0;
    return p;
}

} // namespace adas::driver::test
