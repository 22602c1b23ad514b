// The driver model without any FMU: IDM car following, red-light stops, lane keeping and its imperfection,
// sensors that see nothing, manoeuvres, gear commands and determinism, on the point-mass/bicycle plant of
// driver_test_support.h.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "adas/driver/driver_model.h"
#include "driver_test_support.h"

using namespace adas::driver;
using adas::driver::test::perfect;
using adas::driver::test::plant;
using adas::driver::test::run;

namespace {

manoeuvre at_time(double t, manoeuvre_action a)
{
    manoeuvre m;
    m.time = adas::at_seconds(t);
    m.action = a;
    return m;
}

} // namespace

TEST(Idm, FreeRoadTermsAndInteraction)
{
    const driver_params p;
    EXPECT_DOUBLE_EQ(idm_acceleration(p, 0.0, 10.0, -1, 0), p.max_accel);          // standing, free road
    EXPECT_NEAR(idm_acceleration(p, 10.0, 10.0, -1, 0), 0.0, 1e-12);               // at the desired speed
    EXPECT_LT(idm_acceleration(p, 12.0, 10.0, -1, 0), 0.0);                        // above it
    // equilibrium behind a leader at the same speed: gap s0 + v T gives the free-road term only (v0 huge)
    const double v = 10.0, s_eq = p.min_gap + v * p.time_headway;
    EXPECT_NEAR(idm_acceleration(p, v, 1e6, s_eq, v), 0.0, 1e-9);
    // closing in on a slower leader brakes, and the harder the smaller the gap
    const double far = idm_acceleration(p, 15.0, 15.0, 60.0, 5.0), near = idm_acceleration(p, 15.0, 15.0, 30.0, 5.0);
    EXPECT_LT(far, 0.0);
    EXPECT_LT(near, far);
}

TEST(DriverModel, FollowsASlowerLeaderAtTheTimeHeadwayWithoutCollision)
{
    driver_model m(perfect());
    plant w;
    w.v = 13.0;
    w.speed_limit = 15.0;
    w.leader_x = 80.0;
    w.leader_v = 8.0;
    double min_gap = 1e9;
    run(m, w, 90.0, 0.01, [&](const drive_sample&, const plant& pl) {
        min_gap = std::min(min_gap, pl.inputs(m.params()).leader_gap);
    });
    const auto in = w.inputs(m.params());
    EXPECT_NEAR(w.v, 8.0, 0.2);
    // the IDM equilibrium gap with v0 = 15: s* / sqrt(1 − (v/v0)^4)
    const driver_params& p = m.params();
    const double s_star = p.min_gap + 8.0 * p.time_headway;
    const double s_eq = s_star / std::sqrt(1.0 - std::pow(8.0 / 15.0, 4));
    EXPECT_NEAR(in.leader_gap, s_eq, 1.5);
    EXPECT_GT(min_gap, p.min_gap);
}

TEST(DriverModel, StopsBeforeARedLightAndGoesOnGreen)
{
    driver_model m(perfect());
    plant w;
    w.v = 10.0;
    w.tls_state = 3;
    w.tls_x = 120.0;
    bool braked = false;
    run(m, w, 40.0, 0.01, [&](const drive_sample& s, const plant&) { braked = braked || s.brake > 0; });
    EXPECT_TRUE(braked);
    EXPECT_LT(w.v, 0.05);
    const double front = w.x + m.params().wheelbase + 1.0;
    EXPECT_LT(front, w.tls_x);                                   // not over the line
    EXPECT_NEAR(w.tls_x - front, m.params().stop_margin, 1.0);   // about stop_margin before it
    EXPECT_TRUE(m.diagnostics().stopping_for_light);
    w.tls_state = 1;
    run(m, w, 10.0);
    EXPECT_GT(w.v, 5.0);
    EXPECT_GT(w.x + m.params().wheelbase + 1.0, w.tls_x);        // drove through
}

TEST(DriverModel, PassesALightThatTurnsRedTooLateToStop)
{
    driver_model m(perfect());
    plant w;
    w.v = 13.9;
    w.tls_state = 3;
    w.tls_x = m.params().wheelbase + 1.0 + 4.0; // 4 m ahead of the front bumper at 50 km/h
    const auto s = m.step({}, std::chrono::milliseconds(10), w.inputs(m.params()));
    EXPECT_FALSE(m.diagnostics().stopping_for_light);
    EXPECT_EQ(s.brake, 0.0);
}

TEST(DriverModel, StopsComfortablyBeforeTheEndOfItsRouteAndStaysThere)
{
    driver_model m(perfect());
    plant w;
    w.v = 13.9; // 50 km/h, 300 m before the end
    w.route_end_x = 300.0;
    double v_before = w.v, max_decel = 0.0, closest = 1e9;
    bool flagged = false;
    run(m, w, 120.0, 0.01, [&](const drive_sample&, const plant& pl) {
        if (pl.v > 0.5) max_decel = std::max(max_decel, (v_before - pl.v) / 0.01); // not the hold's last step
        v_before = pl.v;
        closest = std::min(closest, pl.route_end_x - (pl.x + m.params().wheelbase + 1.0));
        flagged = flagged || m.diagnostics().stopping_for_route_end;
    });
    const double front = w.x + m.params().wheelbase + 1.0;
    EXPECT_LT(w.v, 0.05);
    EXPECT_NEAR(w.route_end_x - front, m.params().route_end_margin, 1.0); // about route_end_margin before it
    EXPECT_GT(closest, m.params().route_end_margin - 1.0);                 // never closer on the way
    EXPECT_LT(max_decel, m.params().comfort_decel); // in time, below b (1.64 m/s² measured), not at the last moment
    EXPECT_TRUE(flagged);
    EXPECT_TRUE(m.diagnostics().stopping_for_route_end); // held there after 100 s of standing
    // the drive is over: it stays when route_left drops out (an ego SUMO teleported and the tool adds again)
    const double x_end = w.x;
    w.route_end_x = -1.0;
    run(m, w, 30.0);
    EXPECT_LT(w.v, 0.05);
    EXPECT_NEAR(w.x, x_end, 0.01);
    EXPECT_TRUE(m.diagnostics().stopping_for_route_end);
}

TEST(DriverModel, BrakesHardWhenTheEndOfTheRouteAppearsClose)
{
    // e.g. the ego left its route and the road straight ahead ends at the next junction: it stops, however hard
    driver_model m(perfect());
    plant w;
    w.v = 13.9;
    w.route_end_x = m.params().wheelbase + 1.0 + 40.0; // 40 m ahead: 2.4 m/s² would do
    run(m, w, 30.0);
    EXPECT_LT(w.v, 0.05);
    EXPECT_LT(w.x + m.params().wheelbase + 1.0, w.route_end_x);
}

TEST(DriverModel, AnUnknownRouteEndIsIgnored)
{
    driver_model m(perfect());
    plant w;
    w.v = 13.9;
    run(m, w, 30.0); // route_left -1: drives on at the limit
    EXPECT_NEAR(w.v, 13.9, 0.3);
    EXPECT_FALSE(m.diagnostics().stopping_for_route_end);
}

TEST(DriverModel, HoldsTheTargetSpeedFromTheSpeedLimit)
{
    driver_params p = perfect();
    p.speed_factor = 0.9;
    driver_model m(p);
    plant w;
    w.speed_limit = 13.9;
    run(m, w, 60.0);
    EXPECT_NEAR(w.v, 0.9 * 13.9, 0.3);
    EXPECT_DOUBLE_EQ(m.diagnostics().target_speed, 0.9 * 13.9);
}

TEST(DriverModel, PathFollowingConvergesToTheLaneCentre)
{
    driver_model m(perfect());
    plant w;
    w.v = 10.0;
    w.y = 1.0; // 1 m left of the centre
    double worst_late = 0.0;
    run(m, w, 20.0, 0.01, [&](const drive_sample&, const plant& pl) {
        if (pl.x > 150.0) worst_late = std::max(worst_late, std::abs(pl.offset(m.params())));
    });
    EXPECT_LT(std::abs(w.offset(m.params())), 0.02);
    EXPECT_LT(worst_late, 0.05);
    EXPECT_NEAR(m.diagnostics().lateral_error, w.offset(m.params()), 1e-9 + 0.05);
}

TEST(DriverModel, ImperfectionMakesTheCarWanderWithinTheLane)
{
    driver_params p; // defaults: 0.3 s delay, 0.15 m drift, 0.05 m noise
    driver_model m(p);
    plant w;
    w.v = 13.0;
    std::vector<double> offsets;
    run(m, w, 60.0, 0.01, [&](const drive_sample&, const plant& pl) { offsets.push_back(pl.offset(p)); });
    double mean = 0, sq = 0, worst = 0;
    for (double o : offsets) {
        mean += o;
        worst = std::max(worst, std::abs(o));
    }
    mean /= offsets.size();
    for (double o : offsets) sq += (o - mean) * (o - mean);
    const double sd = std::sqrt(sq / offsets.size());
    EXPECT_GT(sd, 0.03);      // it wanders: work for the LKA
    EXPECT_LT(worst, 0.8);    // but stays in the 3.2 m lane (the car is 1.8 m wide)
}

TEST(DriverModel, ReactionDelayActsLater)
{
    driver_params slow = perfect(), quick = perfect();
    slow.reaction_delay = 0.5;
    driver_model ms(slow), mq(quick);
    plant ws, wq;
    ws.v = wq.v = 10.0;
    ws.y = wq.y = 0.5;
    // quick reacts at the first step; slow holds the wheel until 0.5 s of percepts have passed
    std::vector<double> steer_slow, steer_quick;
    run(ms, ws, 1.0, 0.01, [&](const drive_sample& s, const plant&) { steer_slow.push_back(s.steer_driver); });
    run(mq, wq, 1.0, 0.01, [&](const drive_sample& s, const plant&) { steer_quick.push_back(s.steer_driver); });
    EXPECT_LT(steer_quick[0], -0.001);               // steers right, towards the centre
    EXPECT_DOUBLE_EQ(steer_slow[0], steer_slow[49]); // the first percept for 50 steps
    EXPECT_NE(steer_slow[60], steer_slow[0]);
}

TEST(DriverModel, NoLinesWithoutHeadingHoldLetsTheWheelReturnToStraight)
{
    driver_params p = perfect();
    p.heading_hold = false;
    driver_model m(p);
    plant w;
    w.v = 10.0;
    w.y = 1.0;
    run(m, w, 0.2);
    const double steering = m.step(adas::at_seconds(0.2), std::chrono::milliseconds(10), w.inputs(m.params())).steer_driver;
    ASSERT_LT(steering, -0.005);
    w.lines_visible = false;
    drive_sample last;
    run(m, w, 3.0, 0.01, [&](const drive_sample& s, const plant&) {
        EXPECT_TRUE(std::isfinite(s.steer_driver));
        EXPECT_LE(std::abs(s.steer_driver), std::abs(steering) + 1e-12);
        last = s;
    });
    EXPECT_LT(std::abs(last.steer_driver), 0.01 * std::abs(steering));
}

TEST(DriverModel, HeadingHoldKeepsTheLaneDirectionThroughAJunction)
{
    driver_model m(perfect());
    plant w;
    w.v = 10.0;
    w.y = 1.0;
    run(m, w, 1.0); // turning back towards the centre: heading to the right of the lane
    ASSERT_LT(w.yaw, -0.01);
    w.lines_visible = false; // 50 m of junction
    run(m, w, 5.0);
    EXPECT_LT(std::abs(w.yaw), 0.01); // it steered back to the lane's direction and kept it
}

TEST(DriverModel, HeadingHoldRejectsAJumpingRoadAngle)
{
    // The camera's angle jumps when its two measuring points see different lines; the driver's estimate of the
    // lane direction ignores jumps beyond angle_gate, so the steering stays calm.
    driver_params p = perfect();
    auto steer_with_jumps = [&](bool hold) {
        p.heading_hold = hold;
        driver_model m(p);
        plant w;
        w.v = 12.0;
        double worst = 0.0;
        for (int k = 0; k < 500; ++k) {
            auto in = w.inputs(p);
            if (k % 100 >= 50 && k % 100 < 60) in.veh_road_angle += 0.3; // 0.1 s of a wrong line at Q, every second
            const auto s = m.step(adas::sim_time{adas::from_seconds(0.01 * k)}, std::chrono::milliseconds(10), in);
            w.advance(s, p, 0.01);
            worst = std::max(worst, std::abs(s.steer_driver));
        }
        return worst;
    };
    EXPECT_LT(steer_with_jumps(true), 0.002);
    EXPECT_GT(steer_with_jumps(false), 0.02);
}

TEST(DriverModel, OneLineIsEnoughToFindTheCentre)
{
    for (bool left : {true, false}) {
        driver_model m(perfect());
        plant w;
        w.v = 10.0;
        w.y = left ? -0.8 : 0.8;
        for (int k = 0; k < 2000; ++k) {
            auto in = w.inputs(m.params());
            (left ? in.lane_d_right : in.lane_d_left) = -1; // only one side seen
            in.lane_width = -1;
            const auto s = m.step(adas::sim_time{adas::from_seconds(0.01 * k)}, std::chrono::milliseconds(10), in);
            w.advance(s, m.params(), 0.01);
        }
        EXPECT_LT(std::abs(w.offset(m.params())), 0.05) << (left ? "left line only" : "right line only");
    }
}

TEST(DriverModel, ManoeuvresChangeModesPulseThrottleAndStop)
{
    std::vector<manoeuvre> script;
    auto lka = at_time(1.0, manoeuvre_action::lka_mode);
    lka.mode = 2;
    script.push_back(lka);
    auto lane = at_time(0, manoeuvre_action::lane_select);
    lane.at_distance = true;
    lane.distance = 20.0;
    lane.mode = 1;
    script.push_back(lane);
    auto pulse = at_time(2.0, manoeuvre_action::throttle_pulse);
    pulse.value = 0.8;
    pulse.duration = std::chrono::milliseconds(500);
    script.push_back(pulse);
    script.push_back(at_time(10.0, manoeuvre_action::stop));
    driver_params p = perfect();
    driver_model m(p, script);
    plant w;
    w.v = 10.0;
    std::vector<drive_sample> out;
    std::vector<double> x;
    run(m, w, 20.0, 0.01, [&](const drive_sample& s, const plant& pl) {
        out.push_back(s);
        x.push_back(pl.x);
    });
    EXPECT_EQ(out[98].lka_mode, 1);  // ends at 0.99 s
    EXPECT_EQ(out[99].lka_mode, 2);  // ends at 1.00 s
    for (std::size_t k = 0; k < out.size(); ++k) {
        const double travelled = k == 0 ? 0 : x[k - 1]; // distance is integrated from the speed seen at each step
        if (travelled > 20.5) {
            EXPECT_EQ(out[k].lane_select, 1);
        } else if (travelled < 19.5) {
            EXPECT_EQ(out[k].lane_select, 0);
        }
    }
    EXPECT_DOUBLE_EQ(out[199].throttle, 0.8);    // 2.00 s
    EXPECT_DOUBLE_EQ(out[248].throttle, 0.8);    // 2.49 s
    EXPECT_NE(out[249].throttle, 0.8);           // 2.50 s: over
    EXPECT_LT(w.v, 0.05);                        // stopped after t = 10 s
    EXPECT_DOUBLE_EQ(m.diagnostics().target_speed, 0.0);
}

TEST(DriverModel, ShiftsUpFromNeutralByEngineSpeed)
{
    driver_model m(perfect());
    driver_inputs in;
    in.speed_limit = 13.9;
    in.gear = 0;
    in.lane_d_left = in.lane_d_right = 1.6;
    auto s = m.step({}, std::chrono::milliseconds(10), in);
    EXPECT_GT(s.throttle, 0.0);
    EXPECT_EQ(s.gear_cmd, 1); // from N into first to move off
    in.gear = 1;
    in.speed = 5;
    in.engine_rpm = 4000;
    s = m.step(adas::at_seconds(0.5), std::chrono::milliseconds(10), in);
    EXPECT_EQ(s.gear_cmd, 1); // within min_gear_time of the last command
    s = m.step(adas::at_seconds(1.5), std::chrono::milliseconds(10), in);
    EXPECT_EQ(s.gear_cmd, 2);
}

TEST(DriverModel, SameSeedSameDriveOtherSeedOtherDrive)
{
    auto drive = [](std::uint64_t seed) {
        driver_params p;
        p.seed = seed;
        driver_model m(p);
        plant w;
        w.v = 12.0;
        std::vector<drive_sample> out;
        run(m, w, 10.0, 0.01, [&](const drive_sample& s, const plant&) { out.push_back(s); });
        return out;
    };
    const auto a = drive(7), b = drive(7), c = drive(8);
    EXPECT_TRUE(a == b);
    EXPECT_FALSE(a == c);
}
