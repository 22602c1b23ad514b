// Disturbances the vehicle model applies (docs/vehicle.md "Disturbances"): a crosswind gust pushes the car aside
// only while it blows, road camber makes it drift to the low side, split friction under braking yaws it towards
// the high-friction side; without them the car goes exactly straight; bad values are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "adas/core/error.h"
#include "adas/vehicle/vehicle_simulation.h"

namespace {

using namespace adas;
using namespace adas::vehicle;

struct drive_result {
    double y_at_gust_start = 0, y = 0, yaw = 0;
};

/// 6 s straight on flat ground from 20 m/s in 4th, no steering; `brake` from the start.
drive_result drive(simulation_config c, double brake = 0)
{
    c.start_speed_m_s = 20;
    c.start_gear = 4;
    vehicle_simulation sim(c);
    simulation_inputs in;
    in.gear_cmd = brake > 0 ? 0 : 4;
    in.throttle = brake > 0 ? 0 : 0.2;
    in.brake = brake;
    drive_result r;
    for (int k = 0; k < 3000; ++k) {
        sim.set_inputs(in);
        sim.step(std::chrono::milliseconds(2));
        if (k == 499) r.y_at_gust_start = sim.outputs().y_m;
        if (brake > 0 && sim.outputs().speed_m_s < 1) break;
    }
    r.y = sim.outputs().y_m;
    r.yaw = sim.outputs().yaw_rad;
    return r;
}

TEST(Disturbances, WithoutThemTheCarGoesStraight)
{
    // (to round-off: the ODE solver's left and right are not bit-for-bit mirror images)
    const auto r = drive({});
    EXPECT_LT(std::abs(r.y), 1e-9);
    EXPECT_LT(std::abs(r.yaw), 1e-9);
    const auto b = drive({}, 0.6);
    EXPECT_LT(std::abs(b.yaw), 1e-9) << "symmetric friction: no yaw under braking";
}

TEST(Disturbances, ACrosswindGustPushesTheCarAsideWhileItBlows)
{
    simulation_config c;
    c.wind_gust_n = 3000; // from the right: pushes left
    c.wind_gust_start_s = 1;
    c.wind_gust_duration_s = 2;
    const auto r = drive(c);
    EXPECT_LT(std::abs(r.y_at_gust_start), 1e-9) << "nothing before the gust";
    EXPECT_GT(r.y, 0.3) << "pushed to the left";
    c.wind_gust_n = -3000;
    EXPECT_LT(drive(c).y, -0.3);
}

TEST(Disturbances, RoadCamberMakesTheCarDriftToTheLowSide)
{
    simulation_config c;
    c.road_camber_rad = 0.03; // the road falls to the right
    const auto r = drive(c);
    EXPECT_LT(r.y, -0.3);
}

TEST(Disturbances, SplitFrictionUnderBrakingYawsTowardsTheGrip)
{
    simulation_config c;
    c.split_friction_left = 0.2; // ice on the left
    const auto r = drive(c, 0.6);
    EXPECT_LT(r.yaw, -0.02) << "towards the right, the high-friction side";
    c.split_friction_left = 1;
    c.split_friction_right = 0.2;
    EXPECT_GT(drive(c, 0.6).yaw, 0.02);
}

TEST(Disturbances, BadValuesAreRefused)
{
    simulation_config c;
    c.split_friction_left = 0;
    EXPECT_THROW(vehicle_simulation{c}, adas::error);
    c = {};
    c.road_camber_rad = 0.5;
    EXPECT_THROW(vehicle_simulation{c}, adas::error);
    c = {};
    c.wind_gust_duration_s = -1;
    EXPECT_THROW(vehicle_simulation{c}, adas::error);
}

} // namespace
