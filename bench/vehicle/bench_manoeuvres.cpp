// bench_manoeuvres: the ODE vehicle against standard manoeuvres (docs/manoeuvres.md), car and truck presets, flat
// ground, 1 ms sub-steps:
//   - steady-state circular driving, constant steer-angle method (after ISO 4138): a fixed road-wheel angle, one
//     drive per speed held by a throttle controller until steady; radius, yaw rate and lateral acceleration, the
//     understeer gradient, and the yaw-rate and lateral-acceleration gains against the linear single-track model
//     with the axles' cornering stiffness of the tyre model at the static loads;
//   - a double lane change on the course of ISO 3888-1 (sections 15 / 30 / 25 / 25 / 15 m, lateral offset 3.5 m,
//     the standard's gate widths from the vehicle width) at 60 km/h, a pure-pursuit driver on the course's centre
//     line, dry and on ice: whether the body stays inside every gate, and by how much it misses;
//   - full braking from 100 km/h, dry and wet (10 mm/h): stopping distance (no ABS: the wheels lock).
// Prints JSON (and writes it to --out FILE).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/vehicle/tyre.h"
#include "adas/vehicle/vehicle_simulation.h"
#include "adas/vehicle/vehicle_spec.h"

using namespace adas;
using namespace adas::vehicle;
using json = nlohmann::json;

namespace {

constexpr double g = 9.81;
constexpr double pi = 3.14159265358979323846;
const sim_duration step = std::chrono::milliseconds(2);

vehicle_spec spec_of(const std::string& name)
{
    return load_vehicle_spec(std::filesystem::path(ADAS_VEHICLE_DIR) / (name + ".json"));
}

/// The gear that puts the engine nearest 2500 1/min at speed v.
int gear_for(const vehicle_spec& s, double v)
{
    int best = 1;
    double err = 1e300;
    for (int k = 1; k <= s.forward_gears(); ++k) {
        const double rpm = v / s.tyre.radius_m * s.gearbox.forward_ratios[k - 1] * s.gearbox.final_drive * 60 / (2 * pi);
        if (rpm > s.engine.rev_limit_rpm * 0.9) continue;
        if (std::abs(rpm - 2500) < err) {
            err = std::abs(rpm - 2500);
            best = k;
        }
    }
    return best;
}

/// Axle cornering stiffness [N/rad] of the tyre model at the static axle load.
double axle_stiffness(const vehicle_spec& s, double axle_load_n)
{
    tyre_model t(s.tyre);
    t.set_nominal_load(s.mass_kg * g / 4);
    const double fz = axle_load_n / 2, a = 1e-4;
    tyre_slip slip;
    slip.tan_alpha = std::tan(a);
    const double fy = std::abs(t.force(slip, fz, t.mu_at_load(s.tyre.mu_dry, fz)).fy_n);
    return 2 * fy / a;
}

/// Holds `v` with the throttle (and the brake above it) while steering `delta`; returns the mean of the last 2 s.
json circle_point(const std::string& name, const vehicle_spec& s, double delta, double v)
{
    simulation_config c;
    c.vehicle = name;
    c.start_speed_m_s = v;
    c.start_gear = gear_for(s, v);
    vehicle_simulation sim(c);
    simulation_inputs in;
    in.gear_cmd = c.start_gear;
    in.steer_driver_rad = delta;
    const double seconds = 14, settle = 12;
    double sum_r = 0, sum_v = 0, sum_ay = 0, sum_beta = 0;
    int n = 0;
    double integral = 0;
    for (double t = 0; t < seconds; t += to_seconds(step)) {
        const double e = v - sim.outputs().speed_m_s;
        integral = std::clamp(integral + e * to_seconds(step), -20.0, 20.0);
        const double u = 0.4 * e + 0.08 * integral + 0.15;
        in.throttle = std::clamp(u, 0.0, 1.0);
        in.brake = std::clamp(-u, 0.0, 1.0) * 0.3;
        sim.set_inputs(in);
        sim.step(step);
        if (t >= settle) {
            const auto& o = sim.outputs();
            sum_r += o.yaw_rate_rad_s;
            sum_v += o.speed_m_s;
            sum_ay += o.accel_lat_m_s2;
            ++n;
        }
    }
    (void)sum_beta;
    const double r = sum_r / n, vm = sum_v / n, ay = vm * r;
    return {{"speed_m_s", vm}, {"yaw_rate_rad_s", r}, {"lateral_accel_m_s2", ay}, {"accel_lat_sensor_m_s2", sum_ay / n},
            {"radius_m", r != 0 ? vm / r : 0.0}};
}

json circular(const std::string& name)
{
    const auto s = spec_of(name);
    const double L = s.wheelbase_m, a = s.cg_to_front_axle_m, b = s.cg_to_rear_axle_m(), m = s.mass_kg;
    const double cf = axle_stiffness(s, m * g * b / L), cr = axle_stiffness(s, m * g * a / L);
    const double k_lin = m / L * (b / cf - a / cr); // understeer gradient [rad/(m/s²)]
    const double radius = 100, delta = L / radius;   // the steer angle of a 100 m circle at walking pace
    json points = json::array(), linear = json::array();
    double k_sum = 0, worst_r = 0, worst_ay = 0;
    int k_n = 0;
    for (double v = 6; v <= (name == "truck" ? 22.0 : 30.0) + 1e-9; v += 2) {
        auto p = circle_point(name, s, delta, v);
        const double vm = p["speed_m_s"], r = p["yaw_rate_rad_s"], ay = p["lateral_accel_m_s2"];
        const double r_lin = vm / (L + k_lin * vm * vm) * delta, ay_lin = vm * r_lin;
        p["yaw_rate_single_track_rad_s"] = r_lin;
        p["lateral_accel_single_track_m_s2"] = ay_lin;
        p["yaw_rate_gain_error"] = r / r_lin - 1;
        p["lateral_accel_gain_error"] = ay / ay_lin - 1;
        const double k = ay > 0.3 ? (delta - L * r / vm) / ay : 0;
        p["understeer_gradient_rad_per_m_s2"] = k;
        if (ay <= 4.0) { // the linear range
            if (ay > 0.3) {
                k_sum += k;
                ++k_n;
            }
            worst_r = std::max(worst_r, std::abs(r / r_lin - 1));
            worst_ay = std::max(worst_ay, std::abs(ay / ay_lin - 1));
        }
        points.push_back(p);
    }
    return {{"method", "constant steer angle (after ISO 4138), flat dry road, one steady drive per speed"},
            {"steer_rad", delta},
            {"axle_cornering_stiffness_n_per_rad", {{"front", cf}, {"rear", cr}}},
            {"understeer_gradient_single_track_rad_per_m_s2", k_lin},
            {"understeer_gradient_measured_rad_per_m_s2", k_n ? k_sum / k_n : 0.0},
            {"linear_range_m_s2", 4.0},
            {"max_yaw_rate_gain_error_linear", worst_r},
            {"max_lateral_accel_gain_error_linear", worst_ay},
            {"points", points}};
}

/// ISO 3888-1 course: the centre line y(x) and the gates (x from, x to, centre y, width).
struct gate {
    double x0, x1, y, width;
};

double course_y(double x)
{
    auto blend = [](double u) { return 0.5 - 0.5 * std::cos(pi * std::clamp(u, 0.0, 1.0)); };
    if (x < 15) return 0;
    if (x < 45) return 3.5 * blend((x - 15) / 30);
    if (x < 70) return 3.5;
    if (x < 95) return 3.5 * (1 - blend((x - 70) / 25));
    return 0;
}

json lane_change(const std::string& name, double friction, double v)
{
    const auto s = spec_of(name);
    const double w = s.width_m;
    const std::vector<gate> gates{{0, 15, 0, 1.1 * w + 0.25}, {45, 70, 3.5, w + 1}, {95, 125, 0, 1.3 * w + 0.25}};
    simulation_config c;
    c.vehicle = name;
    c.start_x_m = -20;
    c.start_speed_m_s = v;
    c.start_gear = gear_for(s, v);
    c.surface_friction = friction;
    vehicle_simulation sim(c);
    simulation_inputs in;
    in.gear_cmd = c.start_gear;
    double worst = -1e9, worst_x = 0, max_ay = 0, max_yaw_error = 0;
    bool passed = true;
    double integral = 0;
    json path = json::array();
    int k = 0;
    for (double t = 0; t < 12; t += to_seconds(step), ++k) {
        const auto& o = sim.outputs();
        if (o.x_m > 130) break;
        if (k % 25 == 0) path.push_back({o.x_m, o.y_m}); // every 50 ms
        // Pure pursuit on the centre line, look-ahead 0.3 s (at least 4 m), from the front axle.
        const double fx = o.x_m + s.cg_to_front_axle_m * std::cos(o.yaw_rad), fy = o.y_m + s.cg_to_front_axle_m * std::sin(o.yaw_rad);
        const double look = std::max(4.0, 0.3 * std::abs(o.speed_m_s));
        const double tx = fx + look, ty = course_y(tx);
        const double alpha = std::atan2(ty - fy, tx - fx) - o.yaw_rad;
        in.steer_driver_rad = std::clamp(std::atan(2 * s.wheelbase_m * std::sin(alpha) / look), -s.max_steer_rad, s.max_steer_rad);
        const double e = v - o.speed_m_s;
        integral = std::clamp(integral + e * to_seconds(step), -20.0, 20.0);
        in.throttle = std::clamp(0.4 * e + 0.08 * integral + 0.1, 0.0, 1.0);
        sim.set_inputs(in);
        sim.step(step);
        const auto& p = sim.outputs();
        max_ay = std::max(max_ay, std::abs(p.accel_lat_m_s2));
        max_yaw_error = std::max(max_yaw_error, std::abs(p.yaw_rad));
        // The body's corners against the gate the CG is in.
        for (const auto& gt : gates) {
            if (p.x_m < gt.x0 || p.x_m > gt.x1) continue;
            const double half_w = w / 2, half_l = s.length_m / 2;
            const double spread = std::abs(std::sin(p.yaw_rad)) * half_l + std::abs(std::cos(p.yaw_rad)) * half_w;
            const double outside = std::abs(p.y_m - gt.y) + spread - gt.width / 2; // > 0: a cone is hit
            if (outside > worst) {
                worst = outside;
                worst_x = p.x_m;
            }
            if (outside > 0) passed = false;
        }
    }
    return {{"speed_m_s", v}, {"surface_friction", friction}, {"passed", passed},
            {"worst_margin_m", -worst}, {"worst_at_x_m", worst_x}, {"max_lateral_accel_m_s2", max_ay},
            {"max_heading_rad", max_yaw_error}, {"path_xy_m", path}};
}

json braking(const std::string& name, double precipitation)
{
    const auto s = spec_of(name);
    const double v0 = name == "truck" ? 80 / 3.6 : 100 / 3.6;
    simulation_config c;
    c.vehicle = name;
    c.start_speed_m_s = v0;
    c.start_gear = gear_for(s, v0);
    c.conditions.precipitation_mm_h = precipitation;
    vehicle_simulation sim(c);
    simulation_inputs in;
    in.gear_cmd = 0; // declutched: the brakes alone
    in.brake = 1;
    double t = 0;
    const double x0 = sim.outputs().x_m;
    while (sim.outputs().speed_m_s > 0.05 && t < 30) {
        sim.set_inputs(in);
        sim.step(step);
        t += to_seconds(step);
    }
    return {{"from_m_s", v0}, {"precipitation_mm_h", precipitation}, {"stopping_distance_m", sim.outputs().x_m - x0},
            {"stopping_time_s", t}, {"mean_deceleration_m_s2", v0 / std::max(t, 1e-9)}};
}

} // namespace

int main(int argc, char** argv)
{
    std::string out;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--help" || a == "-h") {
            std::cout << "usage: bench_manoeuvres [--out FILE.json]\n"
                         "Steady-state circular driving (after ISO 4138), the ISO 3888-1 double lane change and full\n"
                         "braking of the car and truck presets; JSON on stdout (docs/manoeuvres.md).\n";
            return 0;
        } else {
            std::cerr << "bench_manoeuvres: unknown argument '" << a << "' (see --help)\n";
            return 2;
        }
    }
    json doc;
    doc["benchmark"] = "manoeuvres";
    for (const std::string name : {"car", "truck"}) {
        std::cerr << "bench_manoeuvres: " << name << " ...\n";
        json v;
        v["steady_state_circular"] = circular(name);
        const double lc_speed = 60 / 3.6;
        v["double_lane_change"] = {{"dry", lane_change(name, 1.0, lc_speed)}, {"ice", lane_change(name, 0.1, lc_speed)}};
        v["braking"] = {{"dry", braking(name, 0)}, {"wet", braking(name, 10)}};
        doc[name] = v;
    }
    const std::string text = doc.dump(2);
    std::cout << text << "\n";
    if (!out.empty()) {
        std::ofstream f(out);
        f << text << "\n";
        if (!f) {
            std::cerr << "bench_manoeuvres: cannot write " << out << "\n";
            return 1;
        }
    }
    return 0;
}
