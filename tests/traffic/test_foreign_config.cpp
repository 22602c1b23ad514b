// A SUMO configuration from elsewhere (docs/traffic.md "Foreign configurations"): no ego vehicle type, a route the ego
// may not drive, and right of way at a priority junction without traffic lights (yield_dist). On the test net
// "cross" (tests/vehicle_dyn/nets: a priority junction c, the main road w-e, the side road from s, the north arm for
// buses only), with configurations written here.
#include <algorithm>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include "adas/core/error.h"
#include "support/temp_dir.h"
#include "traffic_support.h"

using namespace adas;
using namespace adas::traffic;
using namespace adas::traffic::test;

namespace {

const std::filesystem::path cross_net = ADAS_TEST_CROSS_NET;

/// A .sumocfg in `dir` with the cross net and, if given, a route file with `routes` inside <routes>.
std::filesystem::path write_config(const adas::test_support::temp_dir& dir, const std::string& routes = "")
{
    std::ofstream cfg(dir / "foreign.sumocfg");
    cfg << "<configuration>\n  <input>\n    <net-file value=\"" << cross_net.string() << "\"/>\n";
    if (!routes.empty()) {
        std::ofstream r(dir / "foreign.rou.xml");
        r << "<routes>\n" << routes << "\n</routes>\n";
        cfg << "    <route-files value=\"foreign.rou.xml\"/>\n";
    }
    cfg << "  </input>\n</configuration>\n";
    return dir / "foreign.sumocfg";
}

/// Northbound on the side road s_c (x = half its 3.25 m lane right of the centre line), `y` metres north of c.
ego_input north_on_side_road(double y, double speed) { return {1.625, y, std::numbers::pi / 2, speed}; }
/// Eastbound on the main road's right lane (lane 0 of two 3.5 m lanes, right of the westbound lane).
ego_input east_on_main_road(double x, double speed) { return {x, -5.25, 0.0, speed}; }

} // namespace

TEST(ForeignConfig, AConfigWithoutAnEgoTypeGetsTheProjectsAndSaysSo)
{
    adas::test_support::temp_dir dir;
    auto o = options(write_config(dir));
    o.ego_route = {"w_c", "c_e"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_main_road(-150, 10)};
    sim.start(at_seconds(0), ego.in);
    ASSERT_EQ(sim.notes().size(), 1u);
    EXPECT_NE(sim.notes()[0].find("define no vehicle type 'ego'"), std::string::npos) << sim.notes()[0];
    EXPECT_DOUBLE_EQ(libsumo::VehicleType::getLength("ego"), 4.6);
    EXPECT_DOUBLE_EQ(libsumo::VehicleType::getMinGap("ego"), 0.0);
    EXPECT_EQ(libsumo::VehicleType::getVehicleClass("ego"), "passenger");
    for (int k = 0; k < 50; ++k) {
        sim.step(step20, ego.in);
        ego.advance(0.02);
    }
    EXPECT_TRUE(sim.ego_in_network());
    EXPECT_EQ(libsumo::Vehicle::getLaneID("ego"), "w_c_0");
}

TEST(ForeignConfig, AProjectConfigKeepsItsOwnEgoTypeWithoutANote)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5"};
    traffic_simulation sim(o);
    sim.start(at_seconds(0), east_on_row5(5));
    EXPECT_TRUE(sim.notes().empty());
}

TEST(ForeignConfig, ARouteOverLanesTheEgoMayNotUseIsRefusedNamingThePair)
{
    adas::test_support::temp_dir dir;
    auto o = options(write_config(dir));
    o.ego_route = {"w_c", "c_n"}; // the north arm is for buses only
    traffic_simulation sim(o);
    try {
        sim.start(at_seconds(0), east_on_main_road(-150, 10));
        FAIL() << "a route onto a bus-only road was accepted";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("vehicle class passenger"), std::string::npos) << m;
        EXPECT_NE(m.find("'c_n'"), std::string::npos) << m;
    }
}

TEST(ForeignConfig, TheSideRoadYieldsToTrafficOnTheMainRoad)
{
    adas::test_support::temp_dir dir;
    // a dense, regular stream on the main road (both lanes), straight through the junction
    auto o = options(write_config(dir, R"(<vType id="car" length="4.5" sigma="0"/>
<flow id="main" type="car" begin="0" end="200" period="4" from="w_c" to="c_e" departLane="best" departSpeed="max"/>)"),
                     1.0);
    o.ego_route = {"s_c", "c_e"};
    traffic_simulation sim(o);
    // the ego creeps north towards the junction (stops 15 m before it) while the stream passes
    straight_ego ego{north_on_side_road(-120, 4.0)};
    sim.start(at_seconds(0), ego.in);
    int yielding = 0;
    double nearest = 1e9;
    for (int k = 0; k < 1500; ++k) { // 30 s
        if (ego.in.y > -25) ego.in.speed = 0;
        sim.step(step20, ego.in);
        ego.advance(0.02);
        const double d = sim.outputs().yield_dist;
        if (d >= 0) {
            ++yielding;
            nearest = std::min(nearest, d);
            // the stop line is at the end of s_c: about where the ego's front is plus what is left of the lane
            EXPECT_LT(d, 120.0);
        }
    }
    EXPECT_GT(yielding, 50) << "the ego on the side road never had to give way to the stream";
    EXPECT_LT(nearest, 20.0);
}

TEST(ForeignConfig, WithoutCrossTrafficTheSideRoadNeedNotYield)
{
    adas::test_support::temp_dir dir;
    auto o = options(write_config(dir), 1.0);
    o.ego_route = {"s_c", "c_e"};
    traffic_simulation sim(o);
    straight_ego ego{north_on_side_road(-120, 4.0)};
    sim.start(at_seconds(0), ego.in);
    for (int k = 0; k < 1200; ++k) {
        if (ego.in.y > -25) ego.in.speed = 0;
        sim.step(step20, ego.in);
        ego.advance(0.02);
        ASSERT_LT(sim.outputs().yield_dist, 0) << "at y = " << ego.in.y;
    }
}

TEST(ForeignConfig, OnTheMainRoadTheEgoNeverHasToYield)
{
    adas::test_support::temp_dir dir;
    auto o = options(write_config(dir, R"(<vType id="car" length="4.5" sigma="0"/>
<flow id="side" type="car" begin="0" end="200" period="4" from="s_c" to="c_w" departSpeed="max"/>)"),
                     1.0);
    o.ego_route = {"w_c", "c_e"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_main_road(-180, 8.0)};
    sim.start(at_seconds(0), ego.in);
    for (int k = 0; k < 1500; ++k) {
        sim.step(step20, ego.in);
        ego.advance(0.02);
        if (ego.in.x > 150) break;
        ASSERT_LT(sim.outputs().yield_dist, 0) << "at x = " << ego.in.x;
    }
}
