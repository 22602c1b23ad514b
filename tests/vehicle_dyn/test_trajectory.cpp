// Trajectory replay (docs/resim.md "Trajectory replay"): the three formats (time,x,y,yaw,speed CSV; a run's
// results.csv; SUMO FCD with the front bumper and a compass angle converted to the CG and yaw), interpolation (the
// yaw the shorter way round), errors with file and line; and the vehicle following a trajectory exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "adas/core/error.h"
#include "adas/vehicle/trajectory.h"
#include "adas/vehicle/vehicle_simulation.h"
#include "support/temp_dir.h"

namespace {

using namespace adas::vehicle;
constexpr double pi = 3.14159265358979323846;

TEST(Trajectory, ReadsTheThreeFormats)
{
    adas::test_support::temp_dir d;
    std::ofstream(d / "t.csv") << "time,x,y,yaw,speed\n0,0,0,0,10\n1,10,0,0.1,10\n";
    const auto a = trajectory::load(d / "t.csv", "ego", 1.9);
    ASSERT_EQ(a.points().size(), 2u);
    EXPECT_DOUBLE_EQ(a.at(0.5).x_m, 5.0);
    EXPECT_DOUBLE_EQ(a.at(0.5).yaw_rad, 0.05);
    EXPECT_DOUBLE_EQ(a.at(7).x_m, 10.0) << "held after the end";
    EXPECT_NEAR(a.yaw_rate_at(0.5), 0.1, 1e-9);

    std::ofstream(d / "results.csv") << "time,vehicle.x,vehicle.y,vehicle.yaw,vehicle.speed,adas.steer_adas\n"
                                        "0,1,2,0.5,3,0\n0.002,1.1,2,0.5,3,0\n";
    const auto b = trajectory::load(d / "results.csv", "ego", 1.9);
    EXPECT_DOUBLE_EQ(b.points()[1].x_m, 1.1);
    EXPECT_DOUBLE_EQ(b.points()[0].yaw_rad, 0.5);

    // FCD: heading north (angle 0) is yaw π/2; the CG lies 1.9 m behind the front bumper.
    std::ofstream(d / "fcd.xml") << "<?xml version=\"1.0\"?>\n<fcd-export>\n"
                                    "<timestep time=\"0.00\"><vehicle id=\"other\" x=\"0\" y=\"0\" angle=\"90\" speed=\"1\"/>"
                                    "<vehicle id=\"ego\" x=\"100\" y=\"50\" angle=\"0\" speed=\"12\"/></timestep>\n"
                                    "<timestep time=\"0.10\"><vehicle id=\"ego\" x=\"100\" y=\"51.2\" angle=\"0\" speed=\"12\"/></timestep>\n"
                                    "</fcd-export>\n";
    const auto c = trajectory::load(d / "fcd.xml", "ego", 1.9);
    ASSERT_EQ(c.points().size(), 2u);
    EXPECT_NEAR(c.points()[0].yaw_rad, pi / 2, 1e-12);
    EXPECT_NEAR(c.points()[0].x_m, 100, 1e-9);
    EXPECT_NEAR(c.points()[0].y_m, 48.1, 1e-9);
    EXPECT_DOUBLE_EQ(c.points()[1].speed_m_s, 12);
    EXPECT_THROW(trajectory::load(d / "fcd.xml", "nobody", 1.9), adas::error);
}

TEST(Trajectory, TheYawIsInterpolatedTheShorterWay)
{
    const trajectory t({{0, 0, 0, pi - 0.1, 1}, {1, 1, 0, -pi + 0.1, 1}});
    EXPECT_NEAR(std::abs(t.at(0.5).yaw_rad), pi, 1e-12);
}

TEST(Trajectory, ErrorsNameTheFileAndLine)
{
    adas::test_support::temp_dir d;
    std::ofstream(d / "a.csv") << "time,x,y\n0,0,0\n";
    try {
        trajectory::load(d / "a.csv", "ego", 1.9);
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("a.csv:1: expected the columns time,x,y,yaw,speed"), std::string::npos) << e.what();
    }
    std::ofstream(d / "b.csv") << "time,x,y,yaw,speed\n0,0,0,0,1\n0.1,0,x,0,1\n";
    try {
        trajectory::load(d / "b.csv", "ego", 1.9);
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("b.csv:3: y 'x' is not a number"), std::string::npos) << e.what();
    }
    std::ofstream(d / "c.csv") << "time,x,y,yaw,speed\n0,0,0,0,1\n0,1,0,0,1\n";
    EXPECT_THROW(trajectory::load(d / "c.csv", "ego", 1.9), adas::error) << "times must increase";
}

TEST(Trajectory, TheVehicleFollowsItExactly)
{
    adas::test_support::temp_dir d;
    std::ofstream f(d / "arc.csv");
    f << "time,x,y,yaw,speed\n";
    for (int k = 0; k <= 100; ++k) { // a 50 m circle at 10 m/s
        const double t = 0.05 * k, a = 10 * t / 50;
        f << t << "," << 50 * std::sin(a) << "," << 50 * (1 - std::cos(a)) << "," << a << ",10\n";
    }
    f.close();
    simulation_config c;
    c.trajectory = d / "arc.csv";
    vehicle_simulation sim(c);
    simulation_inputs in;
    in.gear_cmd = 2;
    in.steer_driver_rad = 0.5; // ignored
    for (int k = 0; k < 1000; ++k) {
        sim.set_inputs(in);
        sim.step(std::chrono::milliseconds(2));
    }
    const auto& o = sim.outputs();
    const double a = 10 * 2.0 / 50;
    EXPECT_NEAR(o.x_m, 50 * std::sin(a), 0.01);
    EXPECT_NEAR(o.y_m, 50 * (1 - std::cos(a)), 0.01);
    EXPECT_NEAR(o.yaw_rad, a, 1e-6);
    EXPECT_NEAR(o.yaw_rate_rad_s, 0.2, 1e-3);
    EXPECT_NEAR(o.accel_lat_m_s2, 2.0, 0.02);
    EXPECT_EQ(o.gear, 2);
    EXPECT_GT(o.engine_rpm, 1000) << "the engine turns with the wheels in the commanded gear";
}

} // namespace
