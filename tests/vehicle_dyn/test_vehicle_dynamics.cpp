// The vehicle's dynamics against hand-computed bounds: acceleration through the gears, top speed, engine speed vs
// gear ratio and wheel speed, coasting, braking against μ (dry and wet), steady-state cornering, car vs truck,
// gear commands, steering, determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "vehicle_test_support.h"

using namespace adas;
using namespace adas::vehicle;
using namespace adas::vehicle::test;

namespace {

constexpr double air_density = 1.2;

/// The largest engine power on the full-load curve [W].
double peak_power_w(const vehicle_spec& s)
{
    double best = 0;
    for (double rpm = s.engine.idle_rpm; rpm <= s.engine.rev_limit_rpm; rpm += 10) {
        engine_model e(s.engine);
        best = std::max(best, e.full_load_torque(rpm * rpm_to_rad_s) * rpm * rpm_to_rad_s);
    }
    return best;
}

/// Speed at which aero drag + rolling resistance take all of the power at the wheels (η·P): solved by bisection.
double power_limited_speed(const vehicle_spec& s)
{
    const double p = s.gearbox.efficiency * peak_power_w(s);
    const double k = 0.5 * air_density * s.drag_coefficient * s.frontal_area_m2;
    double lo = 0, hi = 200;
    for (int i = 0; i < 100; ++i) {
        const double v = 0.5 * (lo + hi);
        ((k * v * v + s.tyre.rolling_resistance * s.mass_kg * g) * v < p ? lo : hi) = v;
    }
    return lo;
}

/// Mass including the rotational inertia of the four wheels (what coasting decelerates).
double effective_mass(const vehicle_spec& s)
{
    return s.mass_kg + 4 * s.tyre.wheel_inertia_kg_m2 / (s.tyre.radius_m * s.tyre.radius_m);
}

struct acceleration_run {
    double t_100_s = -1;             ///< 0 → 100 km/h
    double t_80_s = -1;              ///< 0 → 80 km/h
    int max_gear = 0;
    bool only_commanded_gears = true; ///< the gear output only ever took the previous or the commanded value
    double worst_rpm_error = 0;      ///< |engine − ratio·driven wheels| / engine while the clutch is locked
};

acceleration_run accelerate(const std::string& vehicle, double up_rpm, double seconds)
{
    vehicle_simulation sim(flat(vehicle));
    upshifter shifter{up_rpm};
    acceleration_run r;
    int last_gear = 0;
    double released_since = -1;
    run(sim, seconds, [&](simulation_inputs& in) {
        const auto& o = sim.outputs();
        const int commanded = shifter.cmd;
        if (o.gear != last_gear && o.gear != commanded) r.only_commanded_gears = false;
        last_gear = o.gear;
        r.max_gear = std::max(r.max_gear, o.gear);
        if (r.t_80_s < 0 && o.speed_m_s >= 80 * kmh) r.t_80_s = to_seconds(sim.elapsed());
        if (r.t_100_s < 0 && o.speed_m_s >= 100 * kmh) r.t_100_s = to_seconds(sim.elapsed());
        const auto& m = sim.model();
        const double t = to_seconds(sim.elapsed());
        if (!o.clutch_released || o.clutch < 1.0) released_since = -1;
        else if (released_since < 0) released_since = t;
        // Half a second after a shift (or the launch) has finished, the clutch must be locked.
        if (released_since >= 0 && t - released_since > 0.5) {
            const auto& w = m.wheels();
            const bool front = sim.spec().driven == driven_axle::front;
            const double axle = front ? 0.5 * (w[front_left].omega_rad_s + w[front_right].omega_rad_s)
                                      : 0.5 * (w[rear_left].omega_rad_s + w[rear_right].omega_rad_s);
            const double expected = m.gearbox().ratio() * axle / rpm_to_rad_s;
            r.worst_rpm_error = std::max(r.worst_rpm_error, std::abs(o.engine_rpm - expected) / o.engine_rpm);
        }
        shifter(o, in);
        in.throttle = 1;
    });
    return r;
}

/// Holds `speed` with a P throttle controller and a fixed steering angle; returns the sim after `seconds`.
void corner(vehicle_simulation& sim, double speed, double steer, double seconds)
{
    run(sim, seconds, [&](simulation_inputs& in) {
        in.gear_cmd = sim.outputs().gear;
        in.throttle = std::clamp(0.5 * (speed - sim.outputs().speed_m_s) + 0.1, 0.0, 1.0);
        in.steer_driver_rad = steer;
    });
}

/// Stopping distance from `speed` with the brake at `brake` and the clutch open (N).
double stopping_distance(const std::string& vehicle, double speed, double brake, double precipitation = 0)
{
    auto c = flat(vehicle, speed, 0);
    c.conditions.precipitation_mm_h = precipitation;
    vehicle_simulation sim(c);
    const double x0 = sim.outputs().x_m;
    run(sim, 60, [&](simulation_inputs& in) { in.brake = brake; },
        [&] { return sim.outputs().speed_m_s < 0.01; }, std::chrono::milliseconds(1));
    return sim.outputs().x_m - x0;
}

} // namespace

TEST(VehicleDynamics, CarAcceleratesThroughTheGearsPlausibly)
{
    const auto r = accelerate("car", 6000, 25);
    std::printf("car: 0-80 km/h %.2f s, 0-100 km/h %.2f s, top gear used %d, worst rpm error %.4f\n", r.t_80_s, r.t_100_s,
                r.max_gear, r.worst_rpm_error);
    // A 98 kW, 1350 kg compact car: 0-100 km/h in 9-12 s is typical; the hand bound below is generous.
    EXPECT_GT(r.t_100_s, 7.0);
    EXPECT_LT(r.t_100_s, 14.0);
    EXPECT_GE(r.max_gear, 4);
    EXPECT_TRUE(r.only_commanded_gears);
    // Engine speed = gear ratio × final drive × driven wheel speed whenever the clutch is closed.
    EXPECT_LT(r.worst_rpm_error, 0.005);
}

TEST(VehicleDynamics, TopSpeedIsBelowThePowerLimitAndClose)
{
    vehicle_simulation sim(flat("car", 150 * kmh, 5));
    run(sim, 90, [&](simulation_inputs& in) {
        in.throttle = 1;
        in.gear_cmd = 5;
    });
    const double v = sim.outputs().speed_m_s;
    const double bound = power_limited_speed(sim.spec());
    std::printf("car top speed %.1f km/h (power limit %.1f km/h), a = %.4f m/s2, %.0f rpm\n", v / kmh, bound / kmh,
                sim.outputs().accel_long_m_s2, sim.outputs().engine_rpm);
    EXPECT_LT(v, bound * 1.005);  // tyre slip and the curve's shape can only lose power
    EXPECT_GT(v, bound * 0.93);
    EXPECT_NEAR(sim.outputs().accel_long_m_s2, 0.0, 0.05);
}

TEST(VehicleDynamics, EngineSpeedFollowsGearRatioAndWheelSpeed)
{
    for (int gear = 1; gear <= 6; ++gear) {
        const double speed = 40 * kmh + 10 * gear * kmh;
        vehicle_simulation sim(flat("car", speed, gear));
        run(sim, 2, [&](simulation_inputs& in) {
            in.throttle = 0.3;
            in.gear_cmd = gear;
        });
        const auto& o = sim.outputs();
        const auto& s = sim.spec();
        const double expected = s.gearbox.forward_ratios[gear - 1] * s.gearbox.final_drive * o.speed_m_s /
                                s.tyre.radius_m / rpm_to_rad_s;
        // Part throttle: tyre slip stays below 1 %.
        EXPECT_NEAR(o.engine_rpm, expected, 0.01 * expected) << "gear " << gear;
        EXPECT_EQ(o.gear, gear);
    }
}

TEST(VehicleDynamics, CoastingInNeutralMatchesRollingResistanceAndDrag)
{
    vehicle_simulation sim(flat("car", 100 * kmh, 0));
    const double x0 = sim.outputs().x_m;
    run(sim, 200, [](simulation_inputs& in) { in.gear_cmd = 0; }, [&] { return sim.outputs().speed_m_s <= 50 * kmh; },
        std::chrono::milliseconds(1));
    const double d = sim.outputs().x_m - x0;
    // m_eff·v·dv/dx = −(Crr·m·g + k·v²) → x = m_eff/(2k)·ln((F0 + k·v0²)/(F0 + k·v1²)).
    const auto& s = sim.spec();
    const double k = 0.5 * air_density * s.drag_coefficient * s.frontal_area_m2;
    const double f0 = s.tyre.rolling_resistance * s.mass_kg * g;
    const double v0 = 100 * kmh, v1 = sim.outputs().speed_m_s;
    const double expected = effective_mass(s) / (2 * k) * std::log((f0 + k * v0 * v0) / (f0 + k * v1 * v1));
    std::printf("coasting 100→50 km/h: %.1f m (hand %.1f m)\n", d, expected);
    EXPECT_NEAR(d, expected, 0.03 * expected);
}

TEST(VehicleDynamics, LockedWheelBrakingDistanceAgainstMu)
{
    const double v = 100 * kmh;
    const double d = stopping_distance("car", v, 1.0);
    vehicle_simulation probe(flat("car"));
    const double mu = probe.model().surface_mu();
    const double ideal = v * v / (2 * mu * g); // every tyre at its peak all the time
    std::printf("car braking 100→0: %.1f m (μ %.2f: ideal %.1f m)\n", d, mu, ideal);
    EXPECT_GT(d, ideal);
    // Locked wheels slide at ≈ 80 % of the peak μ (magic formula at large slip); no ABS.
    EXPECT_LT(d, ideal / 0.70);
}

TEST(VehicleDynamics, WetBrakingIsLongerByTheFrictionRatio)
{
    const double v = 80 * kmh;
    const double dry = stopping_distance("car", v, 1.0);
    const double wet = stopping_distance("car", v, 1.0, 10.0);
    const double ratio = 1.0 / wet_friction_factor(10.0);
    std::printf("braking 80→0: dry %.1f m, wet (10 mm/h) %.1f m, ratio %.3f (μ ratio %.3f)\n", dry, wet, wet / dry, ratio);
    EXPECT_NEAR(wet / dry, ratio, 0.12 * ratio);
}

TEST(VehicleDynamics, PartialBrakingDeceleratesByBrakeTorque)
{
    // Below the friction limit the deceleration is the brake torque over r·m_eff (plus rolling resistance and drag).
    const double v = 60 * kmh, brake = 0.3;
    vehicle_simulation sim(flat("car", v, 0));
    run(sim, 1.0, [&](simulation_inputs& in) { in.brake = brake; });
    const auto& s = sim.spec();
    const double k = 0.5 * air_density * s.drag_coefficient * s.frontal_area_m2;
    const double vm = sim.outputs().speed_m_s;
    const double expected = (brake * s.max_brake_torque_nm / s.tyre.radius_m + s.tyre.rolling_resistance * s.mass_kg * g +
                             k * vm * vm) / effective_mass(s);
    EXPECT_NEAR(-sim.outputs().accel_long_m_s2, expected, 0.03 * expected);
}

TEST(VehicleDynamics, SteadyStateCorneringYawRateIsSpeedOverRadius)
{
    const double v = 8.0, steer = 0.04;
    vehicle_simulation sim(flat("car", v, 2));
    corner(sim, v, steer, 20);
    // Radius of the path from three positions 1 s apart (a circle through them).
    auto position = [&] { return vec2(sim.outputs().x_m, sim.outputs().y_m); };
    std::vector<vec2> p;
    for (int i = 0; i < 3; ++i) {
        p.push_back(position());
        corner(sim, v, steer, 1.0);
    }
    const double a = (p[1] - p[0]).norm(), b = (p[2] - p[1]).norm(), c = (p[2] - p[0]).norm();
    const double area2 = std::abs((p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x());
    const double radius = a * b * c / (2 * area2);
    const auto& o = sim.outputs();
    const double lat_acc = o.speed_m_s * o.yaw_rate_rad_s;
    const double kinematic = sim.spec().wheelbase_m / std::tan(steer);
    std::printf("cornering: v %.2f m/s, yaw rate %.4f rad/s, R %.2f m (kinematic %.2f m), a_y %.2f m/s2\n", o.speed_m_s,
                o.yaw_rate_rad_s, radius, kinematic, lat_acc);
    EXPECT_LT(lat_acc, 0.15 * g); // low lateral acceleration
    EXPECT_NEAR(o.yaw_rate_rad_s, o.speed_m_s / radius, 0.01 * o.yaw_rate_rad_s);
    // And the radius is the Ackermann one, slightly larger with understeer.
    EXPECT_NEAR(radius, kinematic, 0.05 * kinematic);
}

TEST(VehicleDynamics, CarAndTruckBehaveDifferently)
{
    const auto car = accelerate("car", 6000, 20);
    const auto truck = accelerate("truck", 2300, 60);
    std::printf("0-80 km/h: car %.1f s, truck %.1f s\n", car.t_80_s, truck.t_80_s);
    ASSERT_GT(truck.t_80_s, 0);
    EXPECT_GT(truck.t_80_s, 2.0 * car.t_80_s);
    EXPECT_LT(truck.t_80_s, 60);
    EXPECT_TRUE(truck.only_commanded_gears);

    // The truck's speed limiter holds 90 km/h.
    vehicle_simulation t(flat("truck", 80 * kmh, 6));
    run(t, 30, [](simulation_inputs& in) {
        in.throttle = 1;
        in.gear_cmd = 6;
    });
    EXPECT_NEAR(t.outputs().speed_m_s, 90 * kmh, 1 * kmh);

    // Braking: less friction and brake torque per tonne.
    const double d_car = stopping_distance("car", 80 * kmh, 1.0), d_truck = stopping_distance("truck", 80 * kmh, 1.0);
    std::printf("braking 80→0: car %.1f m, truck %.1f m\n", d_car, d_truck);
    EXPECT_GT(d_truck, 1.15 * d_car);

    // Steering: the same road-wheel angle turns the truck's longer wheelbase on a wider circle.
    vehicle_simulation sc(flat("car", 8, 2)), st(flat("truck", 8, 3));
    corner(sc, 8, 0.04, 15);
    corner(st, 8, 0.04, 15);
    EXPECT_LT(st.outputs().yaw_rate_rad_s, 0.7 * sc.outputs().yaw_rate_rad_s);
}

TEST(VehicleDynamics, InvalidGearCommandsAreRejectedAndReported)
{
    std::vector<std::string> log;
    vehicle_simulation sim(flat("car", 100 * kmh, 4), [&](const std::string& m) { log.push_back(m); });
    auto hold = [&](int cmd, double seconds) {
        run(sim, seconds, [&](simulation_inputs& in) {
            in.gear_cmd = cmd;
            in.throttle = 0.3;
        });
    };
    hold(7, 1.0);
    EXPECT_EQ(sim.outputs().gear, 4);
    EXPECT_EQ(sim.outputs().gear_status, static_cast<int>(gear_status::out_of_range));
    ASSERT_EQ(log.size(), 1u); // once, not every step
    EXPECT_NE(log[0].find("gear_cmd 7 rejected"), std::string::npos) << log[0];

    hold(-1, 1.0);
    EXPECT_EQ(sim.outputs().gear, 4);
    EXPECT_EQ(sim.outputs().gear_status, static_cast<int>(gear_status::direction_change_at_speed));
    ASSERT_EQ(log.size(), 2u);
    EXPECT_NE(log[1].find("direction"), std::string::npos) << log[1];

    hold(1, 1.0); // 100 km/h in first gear: far above the rev limit
    EXPECT_EQ(sim.outputs().gear, 4);
    EXPECT_EQ(sim.outputs().gear_status, static_cast<int>(gear_status::would_over_rev));
    ASSERT_EQ(log.size(), 3u);

    hold(5, 2.0); // a valid command is carried out
    EXPECT_EQ(sim.outputs().gear, 5);
    EXPECT_EQ(sim.outputs().gear_status, 0);
    EXPECT_TRUE(sim.outputs().clutch_released);
}

TEST(VehicleDynamics, ShiftSequenceOpensAndClosesTheClutch)
{
    vehicle_simulation sim(flat("car", 50 * kmh, 2));
    const auto& s = sim.spec();
    double released_again = -1, gear_changed = -1;
    bool saw_open = false;
    run(sim, 2, [&](simulation_inputs& in) {
        in.gear_cmd = 3;
        in.throttle = 0.5;
        const auto& o = sim.outputs();
        const double t = to_seconds(sim.elapsed());
        if (!o.clutch_released && o.clutch == 0) saw_open = true;
        if (gear_changed < 0 && o.gear == 3) gear_changed = t;
        if (gear_changed > 0 && released_again < 0 && o.clutch_released) released_again = t;
    });
    EXPECT_TRUE(saw_open);
    EXPECT_NEAR(gear_changed, s.clutch.open_s + s.gearbox.shift_s, 0.02);
    EXPECT_NEAR(released_again, s.clutch.open_s + s.gearbox.shift_s + s.clutch.close_s, 0.02);
}

TEST(VehicleDynamics, ReverseGearDrivesBackwards)
{
    vehicle_simulation sim(flat("car"));
    run(sim, 5, [](simulation_inputs& in) {
        in.gear_cmd = -1;
        in.throttle = 0.3;
    });
    EXPECT_EQ(sim.outputs().gear, -1);
    EXPECT_LT(sim.outputs().speed_m_s, -1.0);
    EXPECT_LT(sim.outputs().x_m, -1.0);
}

TEST(VehicleDynamics, StandsStillInGearWithoutThrottle)
{
    vehicle_simulation sim(flat("car", 0, 1));
    run(sim, 5, [](simulation_inputs& in) { in.gear_cmd = 1; });
    EXPECT_LT(std::abs(sim.outputs().speed_m_s), 0.01);
    EXPECT_NEAR(sim.outputs().engine_rpm, sim.spec().engine.idle_rpm, 20);
}

TEST(VehicleDynamics, SteeringIsRateLimitedWithAckermannAngles)
{
    vehicle_simulation sim(flat("car", 5, 1));
    run(sim, 0.1, [](simulation_inputs& in) {
        in.gear_cmd = 1;
        in.steer_driver_rad = 0.5;
    });
    const auto& s = sim.spec();
    EXPECT_NEAR(sim.outputs().steer_rad, 0.1 * s.max_steer_rate_rad_s, 1e-9);
    run(sim, 2.0, [](simulation_inputs& in) {
        in.gear_cmd = 1;
        in.steer_driver_rad = 0.3;
    });
    EXPECT_NEAR(sim.outputs().steer_rad, 0.3, 1e-12);
    const auto& w = sim.model().wheels();
    // Both front wheels point at the same turning centre on the rear axle line.
    const double radius = s.wheelbase_m / std::tan(0.3);
    EXPECT_NEAR(w[front_left].steer_rad, std::atan(s.wheelbase_m / (radius - s.track_front_m / 2)), 1e-9);
    EXPECT_NEAR(w[front_right].steer_rad, std::atan(s.wheelbase_m / (radius + s.track_front_m / 2)), 1e-9);
    EXPECT_GT(w[front_left].steer_rad, w[front_right].steer_rad);
    // ADAS steering replaces the driver's only while active.
    run(sim, 2.0, [](simulation_inputs& in) {
        in.gear_cmd = 1;
        in.steer_driver_rad = 0.3;
        in.steer_adas_rad = -0.1;
        in.adas_steer_active = true;
    });
    EXPECT_NEAR(sim.outputs().steer_rad, -0.1, 1e-12);
}

TEST(VehicleDynamics, SameInputsGiveBitIdenticalOutputs)
{
    auto drive = [](std::vector<simulation_outputs>& trace) {
        auto c = flat("car");
        vehicle_simulation sim(c);
        upshifter shift{5500};
        int n = 0;
        run(sim, 20, [&](simulation_inputs& in) {
            shift(sim.outputs(), in);
            in.throttle = 0.8;
            in.steer_driver_rad = 0.05 * std::sin(0.01 * n++);
            in.brake = n > 1500 ? 0.2 : 0.0;
            trace.push_back(sim.outputs());
        });
    };
    std::vector<simulation_outputs> a, b;
    drive(a);
    drive(b);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a[i].x_m, b[i].x_m) << i;
        ASSERT_EQ(a[i].y_m, b[i].y_m) << i;
        ASSERT_EQ(a[i].yaw_rad, b[i].yaw_rad) << i;
        ASSERT_EQ(a[i].speed_m_s, b[i].speed_m_s) << i;
        ASSERT_EQ(a[i].engine_rpm, b[i].engine_rpm) << i;
        ASSERT_EQ(a[i].gear, b[i].gear) << i;
        ASSERT_EQ(a[i].accel_lat_m_s2, b[i].accel_lat_m_s2) << i;
    }
}

TEST(VehicleDynamics, SubStepSizeBarelyChangesTheResult)
{
    auto run_with = [](sim_duration sub) {
        auto c = flat("car", 20, 3);
        c.sub_step = sub;
        vehicle_simulation sim(c);
        run(sim, 10, [](simulation_inputs& in) {
            in.gear_cmd = 3;
            in.throttle = 0.5;
            in.steer_driver_rad = 0.03;
        });
        return sim.outputs();
    };
    const auto fine = run_with(std::chrono::microseconds(500));
    const auto normal = run_with(std::chrono::milliseconds(1));
    const auto coarse = run_with(std::chrono::milliseconds(2));
    EXPECT_NEAR(normal.speed_m_s, fine.speed_m_s, 0.01 * fine.speed_m_s);
    EXPECT_NEAR(coarse.speed_m_s, fine.speed_m_s, 0.02 * fine.speed_m_s);
    EXPECT_NEAR(normal.yaw_rad, fine.yaw_rad, 0.01);
}
