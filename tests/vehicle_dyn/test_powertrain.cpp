// The powertrain pieces alone: tyre curve, engine torque (curve, governor, rev limiter), the gearbox's shift
// sequence and its refusal of invalid or unrequested shifts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>

#include "vehicle_test_support.h"

using namespace adas;
using namespace adas::vehicle;

namespace {
vehicle_spec car() { return load_vehicle_spec(resolve_vehicle_file("car")); }
} // namespace

TEST(Tyre, CurvePeaksAtTheGivenSlipAndStaysInTheFrictionCircle)
{
    const auto spec = car();
    tyre_model t(spec.tyre);
    t.set_nominal_load(4000);
    EXPECT_NEAR(t.curve(1.0), 1.0, 1e-12);
    EXPECT_LT(t.curve(0.95), 1.0);
    EXPECT_LT(t.curve(1.05), 1.0);
    // Pure longitudinal slip: the peak force at κ = peak_slip_ratio is μ·Fz.
    const auto peak = t.force({spec.tyre.peak_slip_ratio, 0}, 4000, 1.0);
    EXPECT_NEAR(peak.fx_n, 4000, 1e-6);
    EXPECT_NEAR(peak.fy_n, 0, 1e-9);
    // A lateral velocity to the left gives a force to the right.
    EXPECT_LT(t.force({0, 0.02}, 4000, 1.0).fy_n, 0);
    // Combined slip never exceeds the circle.
    std::uint32_t seed = 1;
    auto next = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0; };
    for (int i = 0; i < 2000; ++i) {
        const tyre_slip s{4 * (next() - 0.5), 2 * (next() - 0.5)};
        const auto f = t.force(s, 3000, 0.9);
        EXPECT_LE(std::hypot(f.fx_n, f.fy_n), 0.9 * 3000 * (1 + 1e-12));
        EXPECT_GE(f.dfx_dkappa_n, 0);
    }
    // Load sensitivity: a more loaded tyre has a lower μ.
    EXPECT_LT(t.mu_at_load(1.0, 6000), t.mu_at_load(1.0, 2000));
}

TEST(Engine, TorqueCurveGovernorAndLimiter)
{
    const auto spec = car();
    engine_model e(spec.engine);
    EXPECT_NEAR(e.full_load_torque(3500 * rpm_to_rad_s), 185, 1e-9);
    EXPECT_NEAR(e.full_load_torque(3000 * rpm_to_rad_s), 180, 1e-9); // halfway between 175 and 185
    EXPECT_NEAR(e.torque(3000 * rpm_to_rad_s, 0.0), -e.drag_torque(3000 * rpm_to_rad_s), 1e-9);
    // The governor opens the throttle below idle, the limiter closes it at the rev limit.
    EXPECT_GT(e.effective_throttle(600 * rpm_to_rad_s, 0.0), 0.1);
    EXPECT_EQ(e.effective_throttle(spec.engine.rev_limit_rpm * rpm_to_rad_s, 1.0), 0.0);
    EXPECT_EQ(e.effective_throttle(4000 * rpm_to_rad_s, 0.7), 0.7);
}

TEST(Engine, IdlesAndRevsFreelyInNeutralUpToTheLimit)
{
    vehicle_simulation sim(test::flat("car"));
    test::run(sim, 3, [](simulation_inputs& in) { in.gear_cmd = 0; });
    EXPECT_NEAR(sim.outputs().engine_rpm, sim.spec().engine.idle_rpm, 10);
    double highest = 0;
    test::run(sim, 3, [&](simulation_inputs& in) {
        in.gear_cmd = 0;
        in.throttle = 1;
        highest = std::max(highest, sim.outputs().engine_rpm);
    });
    EXPECT_GT(highest, sim.spec().engine.rev_limit_rpm - 150);
    EXPECT_LE(highest, sim.spec().engine.rev_limit_rpm);
    EXPECT_NEAR(sim.outputs().speed_m_s, 0, 1e-6);
}

TEST(Transmission, ChecksCommands)
{
    const auto spec = car();
    transmission t(spec);
    t.reset(3);
    const double w20 = 20 / spec.tyre.radius_m;
    EXPECT_EQ(t.check(7, 20, w20), gear_status::out_of_range);
    EXPECT_EQ(t.check(-2, 20, w20), gear_status::out_of_range);
    EXPECT_EQ(t.check(-1, 20, w20), gear_status::direction_change_at_speed);
    EXPECT_EQ(t.check(-1, 0.5, 0.5 / spec.tyre.radius_m), gear_status::ok);
    EXPECT_EQ(t.check(1, -3, -3 / spec.tyre.radius_m), gear_status::direction_change_at_speed);
    EXPECT_EQ(t.check(1, 20, w20), gear_status::would_over_rev); // 20 m/s in 1st: ~8800 rpm
    EXPECT_EQ(t.check(2, 20, w20), gear_status::ok);
    EXPECT_EQ(t.check(0, 20, w20), gear_status::ok);
}

TEST(Transmission, NeverShiftsUnrequested)
{
    // Random commands (valid and invalid) at random speeds: the gear only ever becomes a value that was
    // commanded when its shift began, and stays put while the command equals it.
    const auto spec = car();
    transmission t(spec);
    t.reset(1);
    std::uint32_t seed = 7;
    auto next = [&] { return (seed = seed * 1664525u + 1013904223u) >> 8; };
    int cmd = 1, last_gear = 1;
    std::set<int> commanded_since_last_change{1};
    int changes = 0;
    for (int step = 0; step < 200000; ++step) {
        if (next() % 500 == 0) {
            cmd = static_cast<int>(next() % 10) - 2; // −2 .. 7
            commanded_since_last_change.insert(cmd);
        }
        const double speed = (next() % 4000) / 100.0 - 5.0; // −5 .. 35 m/s
        t.update(0.001, cmd, speed, speed / spec.tyre.radius_m);
        if (t.gear() != last_gear) {
            ++changes;
            EXPECT_TRUE(commanded_since_last_change.count(t.gear())) << "gear " << t.gear() << " was never commanded";
            EXPECT_GE(t.gear(), -1);
            EXPECT_LE(t.gear(), 6);
            last_gear = t.gear();
            commanded_since_last_change = {cmd};
        }
    }
    EXPECT_GT(changes, 10);
}
