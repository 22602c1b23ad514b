// Road geometry from a .net.xml and the lane camera on two nets of known geometry (tests/vehicle_dyn/nets):
//   straight: eastbound edge "east" with 2 lanes of 3.5 m (centres y = −5.25, −1.75), westbound "west" with 1 lane
//             of 3.25 m (centre y = 1.625); lines at y = −7 (edge), −3.5, 0 (centre line), 3.25 (edge).
//   curve:    edge "arc", 2 lanes of 3.5 m on a left-hand quarter circle around C = (0, 150): lines on circles of
//             radius 153.5 (right edge), 150 and 146.5 m (left edge).
// Sensor values must match the geometry within 1 cm.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "adas/core/error.h"
#include "support/temp_dir.h"
#include "support/test_system.h"
#include "vehicle_test_support.h"

using namespace adas;
using namespace adas::vehicle;
using namespace adas::vehicle::test;

namespace {

constexpr double cm = 0.01;
constexpr double pi = 3.14159265358979323846;

/// The car with its lane camera's measuring point at (px, py), heading `yaw`, at rest.
simulation_outputs read_at(const std::string& net, double px, double py, double yaw, double visibility = 1000)
{
    const auto spec = load_vehicle_spec(resolve_vehicle_file("car"));
    simulation_config c = flat("car");
    c.net = test_net(net);
    c.start_x_m = px - spec.camera.x_from_cg_m * std::cos(yaw);
    c.start_y_m = py - spec.camera.x_from_cg_m * std::sin(yaw);
    c.start_yaw_rad = yaw;
    c.conditions.visibility_m = visibility;
    vehicle_simulation sim(c);
    return sim.outputs();
}

/// Distance along the ray p + s·u (s > 0) to the circle around c with radius r (the nearer crossing).
double ray_to_circle(const vec2& p, const vec2& u, const vec2& c, double r)
{
    const vec2 d = p - c;
    const double b = u.dot(d), cc = d.squaredNorm() - r * r;
    const double disc = std::sqrt(b * b - cc);
    const double s1 = -b - disc, s2 = -b + disc;
    return s1 > 0 ? s1 : s2;
}

} // namespace

TEST(RoadNetwork, ReadsLanesWithShapesAndWidths)
{
    const auto net = road_network::load(test_net("straight"));
    const auto& east0 = net.lane("east", 0);
    EXPECT_EQ(east0.id, "east_0");
    EXPECT_DOUBLE_EQ(east0.width_m, 3.5);
    ASSERT_EQ(east0.shape.size(), 2u);
    EXPECT_NEAR(east0.shape[0].y(), -5.25, 1e-9);
    EXPECT_NEAR(net.lane("west", 0).shape[0].y(), 1.625, 1e-9);
    EXPECT_NEAR(net.lane("west", 0).width_m, 3.25, 1e-12);
    const auto pose = net.lane_pose(net.lane("east", 1), 100);
    EXPECT_NEAR(pose.x_m, 100, 1e-9);
    EXPECT_NEAR(pose.y_m, -1.75, 1e-9);
    EXPECT_NEAR(pose.yaw_rad, 0, 1e-12);
    EXPECT_NEAR(net.lane_pose(net.lane("west", 0), 10).yaw_rad, pi, 1e-12);
}

TEST(RoadGeometry, LinesOfATwoWayRoad)
{
    ode_library ode;
    const auto net = road_network::load(test_net("straight"));
    road_geometry road(net);
    // Four lines: two road edges, the line between the eastbound lanes, the shared centre line (drawn once).
    ASSERT_EQ(road.lines().size(), 4u);
    int edges = 0;
    for (const auto& l : road.lines()) edges += l.road_edge;
    EXPECT_EQ(edges, 2);
    const auto hits = road.cast_lines(vec2(500, -5), vec2(0, 1), 50);
    ASSERT_EQ(hits.size(), 3u); // y = −3.5, 0, 3.25
    EXPECT_NEAR(hits[0].perpendicular_m, 1.5, 1e-9);
    EXPECT_NEAR(hits[1].perpendicular_m, 5.0, 1e-9);
    EXPECT_NEAR(hits[2].perpendicular_m, 8.25, 1e-9);
    EXPECT_TRUE(road.on_surface(vec2(500, 3)));
    EXPECT_FALSE(road.on_surface(vec2(500, 3.5)));
}

TEST(RoadGeometry, NoGapInTheSurfaceBetweenAdjacentLanes)
{
    // netconvert writes shapes to 1 cm by default: two 3.25 m lanes of the city's arterials have centres 3.26 m
    // apart, and their surfaces left a 1 cm strip between them where on_road was false (10 ms of a lane change,
    // measured in the driver's route test through the city). The surface overlaps its neighbour now.
    ode_library ode;
    adas::test_support::temp_dir dir;
    std::ofstream(dir / "rounded.net.xml") << R"(<net>
  <edge id="e" from="a" to="b">
    <lane id="e_0" index="0" speed="13.89" length="100.00" width="3.25" shape="0.00,-4.89 100.00,-4.89"/>
    <lane id="e_1" index="1" speed="13.89" length="100.00" width="3.25" shape="0.00,-1.63 100.00,-1.63"/>
  </edge>
</net>
)";
    const auto net = road_network::load(dir / "rounded.net.xml");
    road_geometry road(net);
    for (double y = -3.30; y <= -3.22; y += 0.001) EXPECT_TRUE(road.on_surface(vec2(50, y))) << y;
    EXPECT_TRUE(road.on_surface(vec2(50, -0.01)));   // the edge of the road: 1.6 cm beyond e_1's half width
    EXPECT_FALSE(road.on_surface(vec2(50, 0.05)));   // 5 cm beyond it: off the road
    EXPECT_FALSE(road.on_surface(vec2(50, -6.6)));
}

TEST(LaneSensor, StraightRoadInTheRightLane)
{
    const auto o = read_at("straight", 100, -5.0, 0);
    EXPECT_NEAR(o.lane.lane_d_right_m, 2.0, cm);
    EXPECT_NEAR(o.lane.lane_d_left_m, 1.5, cm);
    EXPECT_NEAR(o.lane.lane_width_m, 3.5, cm);
    EXPECT_NEAR(o.lane.road_width_m, 10.25, cm);
    EXPECT_EQ(o.lane.lane_index, 0);
    EXPECT_TRUE(o.lane.road_angle_valid);
    EXPECT_NEAR(o.lane.veh_road_angle_rad, 0, 1e-6);
    EXPECT_NEAR(o.lane.seg_rel_yaw_rad, 0, 1e-9);
    EXPECT_TRUE(o.lane.on_road);
}

TEST(LaneSensor, StraightRoadAtAnAngle)
{
    const double yaw = 0.05;
    const auto o = read_at("straight", 200, -5.2, yaw);
    // Perpendicular distances to the lines, whatever the heading; the road points 0.05 rad to the right.
    EXPECT_NEAR(o.lane.lane_d_right_m, 1.8, cm);
    EXPECT_NEAR(o.lane.lane_d_left_m, 1.7, cm);
    EXPECT_NEAR(o.lane.lane_width_m, 3.5, cm);
    EXPECT_NEAR(o.lane.veh_road_angle_rad, -yaw, 1e-6);
    EXPECT_NEAR(o.lane.seg_rel_yaw_rad, -yaw, 1e-9);
}

TEST(LaneSensor, LaneIndexCountsLanesToTheRightEdge)
{
    const auto left_lane = read_at("straight", 300, -2.0, 0);
    EXPECT_EQ(left_lane.lane.lane_index, 1);
    EXPECT_NEAR(left_lane.lane.lane_d_left_m, 2.0, cm); // to the centre line
    EXPECT_NEAR(left_lane.lane.lane_d_right_m, 1.5, cm);
    // Westbound in its own lane: the edge at y = 3.25 is on its right.
    const auto westbound = read_at("straight", 300, 1.625, pi);
    EXPECT_EQ(westbound.lane.lane_index, 0);
    EXPECT_NEAR(westbound.lane.lane_d_right_m, 1.625, cm);
    EXPECT_NEAR(westbound.lane.lane_d_left_m, 1.625, cm);
    EXPECT_NEAR(westbound.lane.road_width_m, 10.25, cm);
    // Eastbound on the oncoming lane: three lines to the right edge.
    const auto wrong_side = read_at("straight", 300, 1.5, 0);
    EXPECT_EQ(wrong_side.lane.lane_index, 2);
}

TEST(LaneSensor, OffTheRoadNoRightLineAndNoLane)
{
    const auto o = read_at("straight", 400, -9.0, 0);
    EXPECT_NEAR(o.lane.lane_d_left_m, 2.0, cm); // the road's right edge, seen from outside
    EXPECT_EQ(o.lane.lane_d_right_m, -1);
    EXPECT_EQ(o.lane.lane_width_m, -1);
    EXPECT_EQ(o.lane.road_width_m, -1);
    EXPECT_EQ(o.lane.lane_index, -1);
    EXPECT_FALSE(o.lane.on_road);
}

TEST(LaneSensor, NoLineSeenBeyondTheVisibility)
{
    // Fog of 1.8 m: the left line (1.5 m) is seen, the right one (2.0 m) not; the preview point (10 m) is hidden.
    const auto fog = read_at("straight", 100, -5.0, 0, 1.8);
    EXPECT_NEAR(fog.lane.lane_d_left_m, 1.5, cm);
    EXPECT_EQ(fog.lane.lane_d_right_m, -1);
    EXPECT_EQ(fog.lane.lane_width_m, -1);
    EXPECT_EQ(fog.lane.lane_index, -1);
    EXPECT_FALSE(fog.lane.road_angle_valid);
    EXPECT_EQ(fog.lane.veh_road_angle_rad, 0);
    EXPECT_EQ(fog.lane.seg_rel_yaw_rad, 0);
    const auto dense = read_at("straight", 100, -5.0, 0, 1.0);
    EXPECT_EQ(dense.lane.lane_d_left_m, -1);
    EXPECT_EQ(dense.lane.lane_d_right_m, -1);
    // Just beyond the preview distance both lines are seen there again.
    const auto light = read_at("straight", 100, -5.0, 0, 10.5);
    EXPECT_TRUE(light.lane.road_angle_valid);
    EXPECT_NEAR(light.lane.lane_width_m, 3.5, cm);
}

TEST(LaneSensor, CurvedLaneOfKnownRadius)
{
    const vec2 centre(0, 150);
    const auto spec = load_vehicle_spec(resolve_vehicle_file("car"));
    for (double t_deg : {20.0, 45.0, 70.0}) {
        for (double rho : {151.2, 151.75, 152.3}) { // in the outer lane (lane 0, centre radius 151.75)
            for (double eps : {0.0, 0.03}) {
                const double t = t_deg * pi / 180;
                const vec2 p = centre + rho * vec2(std::sin(t), -std::cos(t));
                const double yaw = t + eps; // heading along the arc is t
                const auto o = read_at("curve", p.x(), p.y(), yaw);
                SCOPED_TRACE("t " + std::to_string(t_deg) + "° radius " + std::to_string(rho) + " yaw offset " +
                             std::to_string(eps));
                EXPECT_NEAR(o.lane.lane_d_right_m, 153.5 - rho, cm);
                EXPECT_NEAR(o.lane.lane_d_left_m, rho - 150.0, cm);
                EXPECT_NEAR(o.lane.lane_width_m, 3.5, cm);
                EXPECT_NEAR(o.lane.road_width_m, 7.0, cm);
                EXPECT_EQ(o.lane.lane_index, 0);
                // The line piece beside P runs along the tangent there (pieces are 0.5° long).
                EXPECT_NEAR(o.lane.seg_rel_yaw_rad, -eps, 0.005);
                // veh_road_angle: the direction from where the lines are seen at P to where they are seen 10 m ahead.
                const vec2 h(std::cos(yaw), std::sin(yaw)), left(-h.y(), h.x());
                const vec2 q = p + spec.camera.preview_m * h;
                const double right0 = ray_to_circle(p, -left, centre, 153.5), rightq = ray_to_circle(q, -left, centre, 153.5);
                const double left0 = ray_to_circle(p, left, centre, 150.0), leftq = ray_to_circle(q, left, centre, 150.0);
                const double expected = 0.5 * (std::atan2(right0 - rightq, spec.camera.preview_m) +
                                               std::atan2(leftq - left0, spec.camera.preview_m));
                EXPECT_NEAR(o.lane.veh_road_angle_rad, expected, 1e-3);
                EXPECT_GT(o.lane.veh_road_angle_rad, 0); // the road turns left ahead
            }
        }
    }
    // The inner lane is lane_index 1.
    const double t = 0.8;
    const vec2 p = centre + 148.25 * vec2(std::sin(t), -std::cos(t));
    EXPECT_EQ(read_at("curve", p.x(), p.y(), t).lane.lane_index, 1);
}

TEST(VehicleStart, OnAnEdgeAtAPosition)
{
    simulation_config c = flat("car");
    c.net = test_net("straight");
    c.start_edge = "east";
    c.start_lane = 1;
    c.start_pos_m = 123;
    vehicle_simulation sim(c);
    EXPECT_NEAR(sim.outputs().x_m, 123, 1e-9);
    EXPECT_NEAR(sim.outputs().y_m, -1.75, 1e-9);
    EXPECT_NEAR(sim.outputs().yaw_rad, 0, 1e-12);
    EXPECT_EQ(sim.outputs().lane.lane_index, 1);
    // Driving straight ahead keeps the lane.
    run(sim, 5, [](simulation_inputs& in) {
        in.gear_cmd = 1;
        in.throttle = 0.3;
    });
    EXPECT_GT(sim.outputs().x_m, 125);
    EXPECT_NEAR(sim.outputs().y_m, -1.75, 0.05);
}

TEST(VehicleStart, ErrorsNameTheProblemAndWhatToDo)
{
    simulation_config c = flat("car");
    c.net = "/nonexistent/country.net.xml";
    try {
        vehicle_simulation sim(c);
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("/nonexistent/country.net.xml"), std::string::npos) << m;
        EXPECT_NE(m.find("not found"), std::string::npos) << m;
    }
    c.net = test_net("straight");
    c.start_edge = "nowhere";
    try {
        vehicle_simulation sim(c);
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("no edge 'nowhere'"), std::string::npos) << m;
        EXPECT_NE(m.find("east"), std::string::npos) << m; // lists edges there are
    }
    c.start_edge = "east";
    c.start_lane = 5;
    EXPECT_THROW(vehicle_simulation{c}, adas::error);
    c.start_lane = 0;
    c.start_pos_m = 5000;
    EXPECT_THROW(vehicle_simulation{c}, adas::error);
    c.start_pos_m = 10;
    c.sub_step = std::chrono::microseconds(10);
    EXPECT_THROW(vehicle_simulation{c}, adas::error);

    adas::test::temp_dir dir;
    std::ofstream(dir / "broken.net.xml") << "<net>\n  <edge id=\"e\">\n    <lane id=\"e_0\" index=\"0\" shape=\"0,0 10,0\">\n</net>\n";
    try {
        road_network::load(dir / "broken.net.xml");
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("broken.net.xml:"), std::string::npos) << m; // file:line
        EXPECT_NE(m.find("XML"), std::string::npos) << m;
    }
    std::ofstream(dir / "noshape.net.xml") << "<net>\n  <edge id=\"e\">\n    <lane id=\"e_0\" index=\"0\" shape=\"0,0 x,1\"/>\n  </edge>\n</net>\n";
    try {
        road_network::load(dir / "noshape.net.xml");
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("noshape.net.xml:3"), std::string::npos) << m;
        EXPECT_NE(m.find("e_0"), std::string::npos) << m;
    }
}
