// Elevation from the net's z (docs/vehicle.md "The road"): the road mesh the wheels stand on, the lines and the lane
// camera at the road's height, the start pose on the road, gravity along the grade. Test nets (tests/vehicle_dyn/nets):
//   grade:  edge "up" (lane centre y = −1.75) rising from z = 0 at x = 0 to 15 m at x = 1000 m (1.5 %), "down" the
//           other way (y = 1.75); lines at y = −3.5, 0, 3.5.
//   crest:  edges "east"/"west" over x = 0 .. 600 m, z = 7 − 7·((x − 300)/300)² (±4.7 % at the ends).
//   small_roads: the OpenDRIVE import (netconvert --opendrive-files tests/nets/small_roads.xodr); its road 1 (edge
//           "1", lane centre y = 1.75) rises from z = 0 at x = −15 to 5.78 m at x = −400 (1.5 %).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "support/temp_dir.h"
#include "vehicle_test_support.h"

using namespace adas;
using namespace adas::vehicle;
using namespace adas::vehicle::test;

namespace {

constexpr double grade = 0.015;

simulation_config on_lane(const std::string& net, const std::string& edge, double pos, double speed = 0, int gear = 0)
{
    simulation_config c = flat("car", speed, gear);
    c.net = test_net(net);
    c.start_edge = edge;
    c.start_pos_m = pos;
    return c;
}

/// Holds the brake for `seconds`.
void hold(vehicle_simulation& sim, double seconds, double brake = 1.0)
{
    run(sim, seconds, [&](simulation_inputs& in) { in.brake = brake; });
}

/// The car's CG height above the ground at rest on flat ground (settled on its springs).
double rest_height()
{
    vehicle_simulation sim(flat("car"));
    hold(sim, 3);
    return sim.outputs().z_m;
}

/// The road's height under the CG of a car on `lane`, a straight lane along ±x starting at x0.
double road_z_at(const vehicle_simulation& sim, const net_lane& lane, double x0)
{
    const double pos = std::clamp(std::abs(sim.outputs().x_m - x0), 0.0, lane.length_m);
    return sim.network()->lane_pose(lane, pos).z_m;
}

} // namespace

TEST(RoadElevation, NetworkKeepsZPerShapePoint)
{
    const auto net = road_network::load(test_net("grade"));
    EXPECT_TRUE(net.has_elevation());
    const auto& up = net.lane("up", 0);
    ASSERT_EQ(up.elevation.size(), up.shape.size());
    EXPECT_DOUBLE_EQ(up.elevation.front(), 0);
    EXPECT_DOUBLE_EQ(up.elevation.back(), 15);
    EXPECT_NEAR(net.lane_pose(up, 500).z_m, 7.5, 1e-9);
    EXPECT_NEAR(net.lane_pose(up, 500).x_m, 500, 1e-9); // positions along the plan, as before
    EXPECT_NEAR(up.length_m, 1000, 1e-9);
    EXPECT_NEAR(net.lane_pose(net.lane("down", 0), 200).z_m, 12, 1e-9);

    const auto crest = road_network::load(test_net("crest"));
    EXPECT_TRUE(crest.has_elevation());
    EXPECT_NEAR(crest.lane_pose(crest.lane("east", 0), 300).z_m, 7, 1e-6);

    const auto flat_net = road_network::load(test_net("straight"));
    EXPECT_FALSE(flat_net.has_elevation());
    for (const auto& l : flat_net.lanes()) {
        EXPECT_EQ(l.elevation.size(), l.shape.size());
        for (double z : l.elevation) EXPECT_EQ(z, 0);
    }

    // SUMO leaves z out where it is 0, also within one shape.
    adas::test_support::temp_dir dir;
    std::ofstream(dir / "mixed.net.xml") << R"(<net>
  <edge id="e" from="a" to="b">
    <lane id="e_0" index="0" width="3.5" shape="0.00,0.00 10.00,0.00,1.50 20.00,0.00"/>
  </edge>
</net>
)";
    const auto mixed = road_network::load(dir / "mixed.net.xml");
    EXPECT_TRUE(mixed.has_elevation());
    EXPECT_EQ(mixed.lanes()[0].elevation, (std::vector<double>{0, 1.5, 0}));
    EXPECT_NEAR(mixed.lane_pose(mixed.lanes()[0], 15).z_m, 0.75, 1e-12);
}

TEST(RoadElevation, GeometryFollowsTheRoadsHeight)
{
    ode_library ode;
    const auto net = road_network::load(test_net("grade"));
    road_geometry road(net);
    ASSERT_TRUE(road.has_elevation());
    ASSERT_NE(road.road_surface(), nullptr);
    // The mesh is the road: 7.5 m up at x = 500 on both lanes and between them, the plane below the lowest point.
    EXPECT_NEAR(road.ground_z(vec2(500, -1.75)), 7.5, 1e-6);
    EXPECT_NEAR(road.ground_z(vec2(500, 0.0)), 7.5, 1e-6);
    EXPECT_NEAR(road.ground_z(vec2(500, 3.5)), 7.5, 1e-6); // 2 cm of overlap beyond the edge
    EXPECT_NEAR(road.ground_z(vec2(999, 1.75), 16), 14.985, 1e-6);
    const double off = road.ground_z(vec2(500, -10));
    EXPECT_LT(off, -road_geometry::ground_below_road_m);
    EXPECT_GT(off, -road_geometry::ground_below_road_m - 0.05);
    // Lines at marker height above the road: seen from the road's height, not from the flat road's.
    const auto hits = road.cast_lines(vec2(500, -1.75), vec2(0, 1), 20, 7.5);
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_NEAR(hits[0].perpendicular_m, 1.75, 1e-6);
    EXPECT_NEAR(hits[1].perpendicular_m, 5.25, 1e-6);
    EXPECT_EQ(road.cast_lines(vec2(500, -1.75), vec2(0, 1), 20, 0).size(), 0u);
    EXPECT_EQ(road.cast_lines(vec2(500, -1.75), vec2(0, -1), 20, 7.5).size(), 1u); // the right edge
    EXPECT_TRUE(road.on_surface(vec2(500, -1.75), 7.5));
    EXPECT_FALSE(road.on_surface(vec2(500, -1.75), 0));
    EXPECT_FALSE(road.on_surface(vec2(500, -3.6), 7.5));

    // A flat net keeps the plane z = 0 and no mesh.
    const auto flat_net = road_network::load(test_net("straight"));
    road_geometry flat_road(flat_net);
    EXPECT_FALSE(flat_road.has_elevation());
    EXPECT_EQ(flat_road.road_surface(), nullptr);
    EXPECT_EQ(flat_road.ground_z(vec2(500, -1.75)), 0);
}

TEST(RoadElevation, StartsAtTheRoadsHeightPitchedToTheGradeAndStandsWithTheBrake)
{
    const double rest = rest_height();
    const double pitch = std::atan(grade);
    for (double pos : {100.0, 500.0, 900.0}) {
        SCOPED_TRACE("pos " + std::to_string(pos));
        vehicle_simulation sim(on_lane("grade", "up", pos));
        const auto& lane = sim.network()->lane("up", 0);
        // Placed at cg_height above the road perpendicular to the grade (the springs settle it to `rest`).
        EXPECT_NEAR(sim.outputs().z_m - road_z_at(sim, lane, 0), 0.55, 1e-3);
        EXPECT_NEAR(sim.outputs().pitch_rad, -pitch, 1e-6);
        hold(sim, 3);
        const auto& o = sim.outputs();
        EXPECT_NEAR(o.x_m, pos, 0.01);
        EXPECT_NEAR(o.speed_m_s, 0, 0.01);
        EXPECT_NEAR(o.z_m - road_z_at(sim, lane, 0), rest, 0.02);
        EXPECT_NEAR(o.pitch_rad, -pitch, 2e-3); // uphill: nose up, pitch negative
        EXPECT_NEAR(o.roll_rad, 0, 1e-4);
        EXPECT_TRUE(o.lane.on_road);
        EXPECT_NEAR(o.lane.lane_width_m, 3.5, 0.01);
    }
    // Facing downhill the nose points down.
    vehicle_simulation down(on_lane("grade", "down", 500));
    hold(down, 2);
    EXPECT_NEAR(down.outputs().pitch_rad, pitch, 2e-3);
}

TEST(RoadElevation, RollsBackDownTheGradeWithoutBrake)
{
    // Neutral, no brake: on the flat the rolling resistance holds the car; on 1.5 % (more than C_rr = 1.2 %) it
    // rolls back, with a ≈ g·(sin θ − C_rr·cos θ)·m/m_eff.
    vehicle_simulation level(on_lane("straight", "east", 500));
    hold(level, 10, 0.0);
    EXPECT_NEAR(level.outputs().x_m, 500, 0.01);

    vehicle_simulation sim(on_lane("grade", "up", 500));
    hold(sim, 10, 0.0);
    const auto& s = sim.spec();
    const double m_eff = s.mass_kg + 4 * s.tyre.wheel_inertia_kg_m2 / (s.tyre.radius_m * s.tyre.radius_m);
    const double theta = std::atan(grade);
    const double a = g * (std::sin(theta) - s.tyre.rolling_resistance * std::cos(theta)) * s.mass_kg / m_eff;
    std::printf("rolled back: speed %.3f m/s after 10 s (ideal %.3f), %.2f m\n", sim.outputs().speed_m_s, -a * 10,
                sim.outputs().x_m - 500);
    EXPECT_LT(sim.outputs().speed_m_s, -0.5 * a * 10);
    EXPECT_GT(sim.outputs().speed_m_s, -1.2 * a * 10);
    EXPECT_LT(sim.outputs().x_m, 499.5);
    // The brake holds it: the regularised brake creeps by slip speed ∝ torque / capacity (3.7 cm in 10 s at brake
    // 0.1, a few mm at full brake).
    vehicle_simulation braked(on_lane("grade", "up", 500));
    hold(braked, 10, 1.0);
    std::printf("full brake on the grade: moved %.4f m in 10 s\n", braked.outputs().x_m - 500);
    EXPECT_NEAR(braked.outputs().x_m, 500, 0.01);
    vehicle_simulation light(on_lane("grade", "up", 500));
    hold(light, 10, 0.1);
    EXPECT_NEAR(light.outputs().x_m, 500, 0.05);
}

TEST(RoadElevation, CoastingUpAndDownTheGradeDiffersByGravityAlongIt)
{
    // From 10 m/s in neutral for 8 s: the speed lost uphill beyond the flat road's is g·sin θ·m/m_eff·t (drag at
    // the different speeds changes it by about 2 %).
    auto coast = [](const simulation_config& c) {
        vehicle_simulation sim(c);
        hold(sim, 8, 0.0);
        return sim.outputs().speed_m_s;
    };
    const double v_flat = coast(on_lane("straight", "east", 100, 10));
    const double v_up = coast(on_lane("grade", "up", 100, 10));
    const double v_down = coast(on_lane("grade", "down", 100, 10));
    const auto spec = load_vehicle_spec(resolve_vehicle_file("car"));
    const double m_eff = spec.mass_kg + 4 * spec.tyre.wheel_inertia_kg_m2 / (spec.tyre.radius_m * spec.tyre.radius_m);
    const double expected = g * std::sin(std::atan(grade)) * spec.mass_kg / m_eff * 8;
    std::printf("coasting 8 s from 10 m/s: flat %.3f, uphill %.3f, downhill %.3f m/s; g sin θ t m/m_eff = %.3f m/s\n",
                v_flat, v_up, v_down, expected);
    EXPECT_NEAR(v_flat - v_up, expected, 0.05 * expected);
    EXPECT_NEAR(v_down - v_flat, expected, 0.05 * expected);
}

namespace {

struct drive_figures {
    double worst_height_error_m = 0; ///< |CG z − road z − rest height|
    double min_lane_width_m = 1e9, max_lane_width_m = -1e9;
    double worst_half_width_error_m = 0; ///< |d_left − w/2|, |d_right − w/2| (the car keeps the lane centre)
    int steps = 0, lines_missed = 0, off_road = 0, angle_invalid = 0;
    double mean_throttle = 0;
    double pitch_start = 0, pitch_end = 0; ///< mean pitch over the first and the last 100 m
};

/// Drives lane 0 of `edge` (straight along +x from x = 0) at 20 m/s with a simple lane keeper until x_end.
drive_figures drive_along(const std::string& net, const std::string& edge, double x_end, double rest)
{
    vehicle_simulation sim(on_lane(net, edge, 20, 20, 4));
    const auto& lane = sim.network()->lane(edge, 0);
    drive_figures f;
    int n_start = 0, n_end = 0, n_throttle = 0;
    run(sim, 60, [&](simulation_inputs& in) {
        const auto& o = sim.outputs();
        in.gear_cmd = 4;
        in.throttle = std::clamp(0.25 + 0.3 * (20 - o.speed_m_s), 0.0, 1.0);
        if (o.lane.lane_width_m > 0) in.steer_driver_rad = 0.05 * 0.5 * (o.lane.lane_d_left_m - o.lane.lane_d_right_m) +
                                                           0.5 * o.lane.veh_road_angle_rad;
        if (o.x_m < 40) return; // the start settles
        ++f.steps;
        f.worst_height_error_m = std::max(f.worst_height_error_m, std::abs(o.z_m - road_z_at(sim, lane, 0) - rest));
        if (o.lane.lane_width_m < 0) ++f.lines_missed;
        else {
            f.min_lane_width_m = std::min(f.min_lane_width_m, o.lane.lane_width_m);
            f.max_lane_width_m = std::max(f.max_lane_width_m, o.lane.lane_width_m);
            f.worst_half_width_error_m = std::max({f.worst_half_width_error_m, std::abs(o.lane.lane_d_left_m - 1.75),
                                                   std::abs(o.lane.lane_d_right_m - 1.75)});
        }
        f.off_road += !o.lane.on_road;
        f.angle_invalid += !o.lane.road_angle_valid;
        if (o.x_m > 100) {
            f.mean_throttle += in.throttle;
            ++n_throttle;
        }
        if (o.x_m < 140) {
            f.pitch_start += o.pitch_rad;
            ++n_start;
        }
        if (o.x_m > x_end - 100) {
            f.pitch_end += o.pitch_rad;
            ++n_end;
        }
    }, [&] { return sim.outputs().x_m > x_end; });
    f.mean_throttle /= std::max(n_throttle, 1);
    f.pitch_start /= std::max(n_start, 1);
    f.pitch_end /= std::max(n_end, 1);
    return f;
}

void expect_lane_seen(const drive_figures& f)
{
    EXPECT_GT(f.steps, 1000);
    EXPECT_EQ(f.lines_missed, 0);
    EXPECT_EQ(f.off_road, 0);
    EXPECT_EQ(f.angle_invalid, 0);
    EXPECT_GT(f.min_lane_width_m, 3.49);
    EXPECT_LT(f.max_lane_width_m, 3.51);
    EXPECT_LT(f.worst_half_width_error_m, 0.15);
}

} // namespace

TEST(RoadElevation, UpTheGradeTheCarFollowsTheRoadAndSeesTheLines)
{
    const double rest = rest_height();
    const auto up = drive_along("grade", "up", 950, rest);
    const auto level = drive_along("straight", "east", 950, rest);
    std::printf("grade at 20 m/s: steps %d, worst |z - road - rest| %.4f m, lane width %.4f..%.4f m, worst d-w/2 "
                "%.3f m, mean throttle %.3f (flat %.3f), pitch %.4f rad\n",
                up.steps, up.worst_height_error_m, up.min_lane_width_m, up.max_lane_width_m,
                up.worst_half_width_error_m, up.mean_throttle, level.mean_throttle, up.pitch_end);
    expect_lane_seen(up);
    EXPECT_LT(up.worst_height_error_m, 0.03);
    EXPECT_NEAR(up.pitch_start, -std::atan(grade), 2e-3);
    EXPECT_NEAR(up.pitch_end, -std::atan(grade), 2e-3);
    // The same speed uphill takes more throttle than on the flat.
    EXPECT_GT(up.mean_throttle, level.mean_throttle + 0.05);
}

TEST(RoadElevation, OverTheCrestTheCarFollowsTheRoadAndSeesTheLines)
{
    const double rest = rest_height();
    const auto f = drive_along("crest", "east", 580, rest);
    std::printf("crest at 20 m/s: steps %d, worst |z - road - rest| %.4f m, lane width %.4f..%.4f m, worst d-w/2 "
                "%.3f m, pitch %.4f before, %.4f after the top\n",
                f.steps, f.worst_height_error_m, f.min_lane_width_m, f.max_lane_width_m, f.worst_half_width_error_m,
                f.pitch_start, f.pitch_end);
    expect_lane_seen(f);
    EXPECT_LT(f.worst_height_error_m, 0.03);
    EXPECT_LT(f.pitch_start, -0.02); // climbing (grade 4 % around x = 90 m)
    EXPECT_GT(f.pitch_end, 0.02);    // descending
}

TEST(RoadElevation, OpenDriveImportStandsAtTheRoadsHeight)
{
    const auto net = road_network::load(test_net("small_roads"));
    ASSERT_TRUE(net.has_elevation());
    const double rest = rest_height();
    const auto& lane = net.lane("1", 0);
    for (double pos : {50.0, 150.0, 250.0, 350.0}) {
        SCOPED_TRACE("station " + std::to_string(pos));
        vehicle_simulation sim(on_lane("small_roads", "1", pos));
        hold(sim, 2);
        const auto& o = sim.outputs();
        const double road_z = net.lane_pose(lane, std::clamp(-15 - o.x_m, 0.0, lane.length_m)).z_m;
        EXPECT_GT(road_z, 0.5);
        EXPECT_NEAR(o.z_m - road_z, rest, 0.02);
        EXPECT_NEAR(o.pitch_rad, -std::atan(5.78 / 385), 2e-3);
        EXPECT_NEAR(o.speed_m_s, 0, 0.01);
        EXPECT_TRUE(o.lane.on_road);
        EXPECT_NEAR(o.lane.lane_width_m, 3.5, 0.02);
    }
}

TEST(RoadElevation, OffTheRoadTheGroundIsThePlaneBelowTheLowestRoadPoint)
{
    // start_x/start_y: on the road the car stands on the road's z; beside it on the plane (the terrain beside the
    // road is not modelled: a net with elevation has its roads on embankments above that plane).
    const double rest = rest_height();
    simulation_config c = flat("car");
    c.net = test_net("grade");
    c.start_x_m = 500;
    c.start_y_m = -1.75;
    vehicle_simulation on(c);
    hold(on, 2);
    EXPECT_NEAR(on.outputs().z_m, 7.5 + rest, 0.02);
    EXPECT_TRUE(on.outputs().lane.on_road);
    c.start_y_m = -12;
    vehicle_simulation off(c);
    hold(off, 2);
    const double plane = off.road().ground_z(vec2(500, -12));
    EXPECT_LT(plane, -road_geometry::ground_below_road_m);
    EXPECT_NEAR(off.outputs().z_m, plane + rest, 0.02);
    EXPECT_FALSE(off.outputs().lane.on_road);

    // Steering off the road where it is 3 m up: the car drops 3 m onto the plane. The model has no body collision,
    // so this is a crash it does not resolve (the body ends tilted, partly below the plane: docs/vehicle.md); the
    // state stays finite and on_road says where it is.
    vehicle_simulation sim(on_lane("grade", "up", 200, 10, 2));
    run(sim, 12, [&](simulation_inputs& in) {
        const double t = to_seconds(sim.elapsed());
        in.gear_cmd = 2;
        in.steer_driver_rad = t < 1.0 ? -0.1 : 0.0;
        in.brake = t > 3.0 ? 1.0 : 0.0;
    });
    const auto& o = sim.outputs();
    std::printf("off the embankment: y %.2f m, z %.3f m (plane %.3f), roll %.3f, pitch %.3f rad\n", o.y_m, o.z_m,
                plane, o.roll_rad, o.pitch_rad);
    EXPECT_LT(o.y_m, -5);
    EXPECT_FALSE(o.lane.on_road);
    EXPECT_TRUE(std::isfinite(o.z_m) && std::isfinite(o.x_m) && std::isfinite(o.pitch_rad));
    EXPECT_LT(o.z_m, 1.0);
}
