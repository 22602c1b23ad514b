// ego_script without SUMO: it drives the path at its limits, slows for a slower part ahead, stops before a red
// light and behind a leader, and stops on request.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "adas/core/error.h"
#include "ego_script.h"

using namespace adas::traffic;

namespace {

/// A straight path east, 1 m apart, at speed v (and v2 from x = slow_from on).
ego_path straight(double length, double v, double slow_from = 1e9, double v2 = 0)
{
    std::vector<double> x, y, vs;
    for (double s = 0; s <= length; s += 1.0) {
        x.push_back(s);
        y.push_back(0);
        vs.push_back(s >= slow_from ? v2 : v);
    }
    return ego_path::from_points(x, y, vs);
}

/// Runs `seconds` at 2 ms with inputs from `inputs(script)`.
template <class F>
void drive(ego_script& e, double seconds, F inputs, double t0 = 0)
{
    for (int k = 0; k < static_cast<int>(seconds / 0.002); ++k) e.step(t0 + 0.002 * k, 0.002, inputs(e));
}

const auto none = [](const ego_script&) { return ego_script_inputs{}; };

} // namespace

TEST(EgoScript, ReachesTheSpeedLimitAndFollowsThePath)
{
    ego_script e(straight(500, 10), {});
    drive(e, 15, none);
    EXPECT_NEAR(e.speed(), 10.0, 0.01);
    EXPECT_NEAR(e.y(), 0.0, 1e-12);
    EXPECT_NEAR(e.yaw(), 0.0, 1e-12);
    EXPECT_NEAR(e.x(), e.s(), 1e-9);
}

TEST(EgoScript, SlowsDownBeforeASlowerPartNotInIt)
{
    ego_script e(straight(400, 14, 200, 6), ego_script_params{.start_speed = 14});
    double speed_at_200 = -1;
    drive(e, 20, [&](const ego_script& s) {
        if (speed_at_200 < 0 && s.s() >= 200) speed_at_200 = s.speed();
        return ego_script_inputs{};
    });
    EXPECT_LT(speed_at_200, 6.5);
    EXPECT_GT(speed_at_200, 5.0);
}

TEST(EgoScript, StopsBeforeARedLight)
{
    ego_script e(straight(400, 14), ego_script_params{.start_speed = 14});
    const double line = 100; // stop line at s = 100
    drive(e, 30, [&](const ego_script& s) { return ego_script_inputs{-1, 0, 3, line - s.s()}; });
    EXPECT_LT(e.speed(), 0.01);
    EXPECT_LT(e.s(), line);
    EXPECT_GT(e.s(), line - 3);
}

TEST(EgoScript, DrivesOnAtGreenAndThroughALateYellow)
{
    ego_script e(straight(400, 14), ego_script_params{.start_speed = 14});
    drive(e, 5, [&](const ego_script& s) { return ego_script_inputs{-1, 0, 1, 100 - s.s()}; });
    EXPECT_GT(e.s(), 60);
    // yellow 5 m ahead at 14 m/s: too late to stop comfortably, so it goes on
    ego_script f(straight(400, 14), ego_script_params{.start_s = 95, .start_speed = 14});
    drive(f, 1, [&](const ego_script& s) { return ego_script_inputs{-1, 0, 2, 100 - s.s()}; });
    EXPECT_GT(f.s(), 100);
}

TEST(EgoScript, StopsBehindAStandingLeaderAndFollowsAMovingOne)
{
    ego_script e(straight(600, 14), ego_script_params{.start_speed = 14});
    drive(e, 30, [&](const ego_script& s) { return ego_script_inputs{150 - s.s(), 0, 0, -1}; });
    EXPECT_LT(e.speed(), 0.01);
    EXPECT_GT(150 - e.s(), 1.5);
    EXPECT_LT(150 - e.s(), 4.0);

    ego_script f(straight(2000, 14), ego_script_params{.start_speed = 8});
    double leader = 40; // 8 m/s leader 40 m ahead
    drive(f, 60, [&](const ego_script& s) {
        leader += 8 * 0.002;
        return ego_script_inputs{leader - s.s(), 8, 0, -1};
    });
    EXPECT_NEAR(f.speed(), 8.0, 0.2);
    EXPECT_GT(leader - f.s(), 8.0); // about standstill gap + time gap * speed
}

TEST(EgoScript, StopsOnRequestAndDrivesOnAfterwards)
{
    ego_script e(straight(2000, 10), ego_script_params{.start_speed = 10, .stop_time = 5, .stop_duration = 10});
    drive(e, 12, none);
    EXPECT_LT(e.speed(), 0.01);
    drive(e, 10, none, 12);
    EXPECT_GT(e.speed(), 5.0);
}

TEST(EgoScript, BrakesToAStopAtTheEndOfThePath)
{
    ego_script e(straight(100, 10), ego_script_params{.start_speed = 10});
    double max_decel = 0, prev = 10;
    drive(e, 30, [&](const ego_script& s) {
        if (!s.done()) max_decel = std::max(max_decel, (prev - s.speed()) / 0.002); // not the final snap to 0
        prev = s.speed();
        return ego_script_inputs{};
    });
    EXPECT_TRUE(e.done());
    EXPECT_NEAR(e.s(), 100, 0.5);
    EXPECT_EQ(e.speed(), 0);
    EXPECT_LT(max_decel, 3.5); // comfortably, not a wall
}

TEST(EgoScript, HeadingFollowsACurve)
{
    std::vector<double> x, y, v;
    for (int k = 0; k <= 90; ++k) { // quarter circle of radius 100 m, counter-clockwise from (100, 0)
        const double a = k * std::numbers::pi / 180;
        x.push_back(100 * std::cos(a));
        y.push_back(100 * std::sin(a));
        v.push_back(10);
    }
    const auto p = ego_path::from_points(x, y, v);
    EXPECT_NEAR(p.length(), 50 * std::numbers::pi, 0.1);
    EXPECT_NEAR(p.heading(p.length() / 2), std::numbers::pi * 3 / 4, 0.01);
}

TEST(EgoScript, ABadPathFileIsReportedWithItsLine)
{
    const auto file = std::filesystem::temp_directory_path() / "adas-bad-ego-path.csv";
    std::ofstream(file) << "# s,x,y,v\n0,0,0,10\n1,1,0\n";
    try {
        ego_path::load(file);
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("adas-bad-ego-path.csv:3: expected s,x,y,v"), std::string::npos)
            << e.what();
    }
    std::filesystem::remove(file);
    try {
        ego_path::load("/nonexistent/path.csv");
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot be read"), std::string::npos) << e.what();
    }
}
