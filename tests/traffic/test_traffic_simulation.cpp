// traffic_simulation with real SUMO (libsumo): the ego is where the inputs say, background vehicles brake behind
// it and yield to it, and the outputs agree with SUMO's own queries. Each test runs in its own process
// (gtest_discover_tests), so libsumo's one-simulation-per-process rule holds.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <libsumo/libsumo.h>

#include "adas/core/error.h"
#include "ego_script.h"
#include "traffic_support.h"

using namespace adas;
using namespace adas::traffic;
using namespace adas::traffic::test;

TEST(Angles, YawAndSumoHeadingConvert)
{
    EXPECT_DOUBLE_EQ(sumo_angle_from_yaw(0), 90);                       // east
    EXPECT_DOUBLE_EQ(sumo_angle_from_yaw(std::numbers::pi / 2), 0);     // north
    EXPECT_DOUBLE_EQ(sumo_angle_from_yaw(std::numbers::pi), 270);       // west
    EXPECT_DOUBLE_EQ(sumo_angle_from_yaw(-std::numbers::pi / 2), 180);  // south
    EXPECT_NEAR(sumo_angle_from_yaw(5 * std::numbers::pi / 2), 0, 1e-12);
    for (double yaw : {-3.0, -1.0, 0.0, 0.5, 2.0, 3.1})
        EXPECT_NEAR(yaw_from_sumo_angle(sumo_angle_from_yaw(yaw)), yaw, 1e-12);
}

TEST(Signals, MapToTheSignalContract)
{
    for (char c : {'G', 'g'}) EXPECT_EQ(tls_state_from_signal(c), 1);
    for (char c : {'y', 'Y'}) EXPECT_EQ(tls_state_from_signal(c), 2);
    for (char c : {'r', 'R', 'u', 's'}) EXPECT_EQ(tls_state_from_signal(c), 3);
    for (char c : {'o', 'O', '?'}) EXPECT_EQ(tls_state_from_signal(c), 0);
}

TEST(Ego, IsPlacedWhereTheInputsSayDeadReckonedToTheStepEnd)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "n4_5-n5_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    EXPECT_FALSE(sim.ego_in_network());
    EXPECT_NEAR(sim.outputs().speed_limit, 50 / 3.6, 0.01);
    EXPECT_EQ(sim.outputs().vehicles, 0);
    for (int k = 0; k < 100; ++k) {
        sim.step(step20, ego.in);
        ego.advance(0.02);
        // SUMO shows the ego at the end of the step, where the input pose is dead-reckoned to
        const auto p = libsumo::Vehicle::getPosition("ego");
        EXPECT_NEAR(p.x, ego.in.x, 1e-6);
        EXPECT_NEAR(p.y, ego.in.y, 1e-6);
        EXPECT_NEAR(libsumo::Vehicle::getAngle("ego"), 90.0, 1e-6);
    }
    EXPECT_TRUE(sim.ego_in_network());
    EXPECT_EQ(libsumo::Vehicle::getLaneID("ego"), "n3_5-n4_5_0");
    EXPECT_NEAR(libsumo::Vehicle::getSpeed("ego"), 10.0, 1e-6);
    EXPECT_EQ(to_seconds(sim.time()), 2.0);
    EXPECT_DOUBLE_EQ(libsumo::Simulation::getTime(), 2.0);
    EXPECT_EQ(sim.outputs().vehicles, 0); // the ego is not counted
}

TEST(Ego, StartsAtTheGivenTime)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(5.0)};
    sim.start(at_seconds(7.5), ego.in);
    sim.step(std::chrono::milliseconds(100), ego.in);
    EXPECT_DOUBLE_EQ(libsumo::Simulation::getTime(), 7.6);
    EXPECT_EQ(sim.time(), at_seconds(7.6));
}

TEST(Ego, AFollowerBrakesBehindTheEgoWhenItStops)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "n4_5-n5_5", "n5_5-n6_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    sim.step(step20, ego.in);
    ego.advance(0.02);
    // a car 35 m behind the ego's rear, as fast as the ego, on the same route
    sim.api().add_vehicle("follower", "adas_ego_route", "car", "0", "0", "10");
    double min_gap = 1e9, follower_max_decel = 0, prev_v = 10;
    for (int k = 0; k < 1500; ++k) {
        const double t = 0.02 * (k + 1);
        if (t > 6) ego.in.speed = std::max(0.0, ego.in.speed - 4.0 * 0.02); // the ego brakes at 4 m/s² and stays
        sim.step(step20, ego.in);
        ego.advance(0.02);
        if (libsumo::Vehicle::getLaneID("follower").empty()) continue; // not inserted yet
        const auto f = libsumo::Vehicle::getPosition("follower");
        // bumper to bumper: ego front minus ego length minus follower front
        const double gap = (ego.in.x - 4.6) - f.x;
        min_gap = std::min(min_gap, gap);
        const double v = libsumo::Vehicle::getSpeed("follower");
        follower_max_decel = std::max(follower_max_decel, (prev_v - v) / 0.02);
        prev_v = v;
    }
    EXPECT_EQ(ego.in.speed, 0.0);
    EXPECT_LT(libsumo::Vehicle::getSpeed("follower"), 0.05); // it stopped behind the ego
    EXPECT_GT(min_gap, 1.0);                                 // without touching it
    EXPECT_LT(min_gap, 5.0);                                 // and closed up (car minGap 2.5 m)
    EXPECT_GT(follower_max_decel, 1.0);                      // by braking
    EXPECT_EQ(sim.outputs().collisions, 0);
    EXPECT_EQ(sim.outputs().ego_collisions, 0);
    EXPECT_EQ(libsumo::Vehicle::getLeader("follower", 100).first, "ego");
}

TEST(Ego, DrivenThroughAStandingCarItCountsAsTheEgosCollision)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "n4_5-n5_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    // a car standing 100 m into the edge, in the ego's lane; the ego is moved by its inputs and never brakes
    sim.api().add_vehicle("standing", "adas_ego_route", "car", "0", "100", "0");
    sim.step(step20, ego.in);
    ego.advance(0.02);
    libsumo::Vehicle::setSpeed("standing", 0);
    // SUMO's own view: the steps in which the ego is in getCollidingVehiclesIDList, and how many runs of them
    int steps_in_collision = 0, episodes = 0;
    bool before = false;
    for (int k = 0; k < 500; ++k) { // 10 s: the ego reaches the car after about 5 s and drives through it
        sim.step(step20, ego.in);
        ego.advance(0.02);
        const auto ids = libsumo::Simulation::getCollidingVehiclesIDList();
        const bool now = std::find(ids.begin(), ids.end(), "ego") != ids.end();
        steps_in_collision += now;
        episodes += now && !before;
        before = now;
    }
    EXPECT_GT(ego.in.x, libsumo::Vehicle::getPosition("standing").x + 10); // past it
    // SUMO flags the ego that moveToXY drives through the car at the first contact and again where their fronts
    // pass, not in the steps between (nor while it stands inside it): two collisions here
    EXPECT_GE(episodes, 1);
    EXPECT_EQ(sim.outputs().ego_collisions, episodes);
    EXPECT_EQ(sim.outputs().collisions, episodes); // the only collisions: the ego's
    EXPECT_GE(steps_in_collision, episodes);
}

namespace {

/// A car from the west and the ego from the south meet at the right-before-left junction n1_5 (30 km/h zone).
/// Returns the car's lowest speed before the junction and the times both entered it (-1: never).
struct crossing {
    double car_min_speed = 1e9, car_enters = -1, ego_enters = -1;
    int collisions = 0;
};

crossing meet_at_n1_5(bool with_ego)
{
    auto o = options();
    o.ego = with_ego;
    o.ego_route = {"n1_4-n1_5", "n1_5-n1_6"};
    traffic_simulation sim(o);
    straight_ego ego{{201.5, 925.0, std::numbers::pi / 2, 7.5}};
    sim.start(at_seconds(0), ego.in);
    sim.api().add_route("car_route", {"n0_5-n1_5", "n1_5-n2_5"});
    sim.api().add_vehicle("car", "car_route", "car", "0", "110", "8");
    crossing c;
    for (int k = 0; k < 1500; ++k) {
        const double t = 0.02 * (k + 1);
        sim.step(step20, ego.in);
        ego.advance(0.02);
        const std::string lane = libsumo::Vehicle::getLaneID("car");
        if (lane == "n0_5-n1_5_0") c.car_min_speed = std::min(c.car_min_speed, libsumo::Vehicle::getSpeed("car"));
        if (c.car_enters < 0 && lane.starts_with(":")) c.car_enters = t;
        if (with_ego && c.ego_enters < 0 && libsumo::Vehicle::getLaneID("ego").starts_with(":")) c.ego_enters = t;
        if (libsumo::Vehicle::getRoadID("car") == "n1_5-n2_5") break;
    }
    c.collisions = sim.outputs().collisions;
    return c;
}

} // namespace

TEST(Ego, ACarYieldsToTheEgoComingFromItsRightAtARightBeforeLeftJunction)
{
    const auto alone = meet_at_n1_5(false);
    const auto with_ego = meet_at_n1_5(true);
    EXPECT_GT(alone.car_min_speed, 4.0); // without the ego it only slows for the junction
    EXPECT_LT(with_ego.car_min_speed, 2.0); // with the ego from its right it (nearly) stops
    EXPECT_GT(with_ego.ego_enters, 0);
    EXPECT_GT(with_ego.car_enters, with_ego.ego_enters); // and enters the junction after the ego
    EXPECT_GT(with_ego.car_enters, alone.car_enters + 0.3);
    EXPECT_EQ(with_ego.collisions, 0);
}

TEST(Outputs, LeaderAndTrafficLightMatchSumosOwnQueries)
{
    auto o = options(city(), 0.02); // some background traffic too
    traffic_simulation sim(o);      // the ego drives the network's route "ego", through traffic lights
    // the scripted ego drives the route's lane-centre path, behind its leader and stopping at red
    ego_script ego(ego_path::load(nets / "city/city.ego_path.csv"), ego_script_params{});
    sim.start(at_seconds(0), {ego.x(), ego.y(), ego.yaw(), ego.speed()});
    ASSERT_FALSE(sim.ego_route().empty());
    EXPECT_EQ(sim.ego_route().front(), "n0_5-n1_5");
    sim.api().add_vehicle("ahead", "adas_ego_route", "car", "0", "60", "5");
    int with_leader = 0, with_light = 0, seen_red = 0, seen_green = 0, moving = 0;
    for (int k = 0; k < 3500; ++k) { // 70 s
        const auto& out = sim.outputs();
        ego.step(0.02 * k, 0.02, {out.leader_gap, out.leader_speed, out.tls_state, out.tls_dist});
        sim.step(step20, {ego.x(), ego.y(), ego.yaw(), ego.speed()});
        const auto leader = libsumo::Vehicle::getLeader("ego", o.leader_range);
        // SUMO may answer with a leader beyond the range it was asked for; the output cuts there
        if (leader.first.empty() || leader.second + libsumo::Vehicle::getMinGap("ego") > o.leader_range) {
            EXPECT_EQ(out.leader_gap, -1.0);
        } else {
            ++with_leader;
            EXPECT_EQ(out.leader_gap, leader.second + libsumo::Vehicle::getMinGap("ego"));
            EXPECT_EQ(out.leader_speed, libsumo::Vehicle::getSpeed(leader.first));
        }
        const auto tls = libsumo::Vehicle::getNextTLS("ego");
        if (tls.empty()) {
            EXPECT_EQ(out.tls_state, 0);
            EXPECT_EQ(out.tls_dist, -1.0);
        } else {
            ++with_light;
            EXPECT_EQ(out.tls_dist, tls[0].dist);
            EXPECT_EQ(out.tls_state, tls_state_from_signal(tls[0].state));
            seen_red += out.tls_state == 3;
            seen_green += out.tls_state == 1;
        }
        const std::string lane = libsumo::Vehicle::getLaneID("ego");
        if (!lane.starts_with(":")) {
            EXPECT_EQ(out.speed_limit, libsumo::Lane::getMaxSpeed(lane));
        }
        EXPECT_EQ(out.vehicles, libsumo::Vehicle::getIDCount() - 1);
        // the background vehicles on a lane, one by one
        double speed_sum = 0;
        int on_lanes = 0;
        for (const auto& id : libsumo::Vehicle::getIDList()) {
            if (id == "ego" || libsumo::Vehicle::getLaneID(id).empty()) continue;
            speed_sum += libsumo::Vehicle::getSpeed(id);
            ++on_lanes;
        }
        EXPECT_NEAR(out.mean_speed, on_lanes > 0 ? speed_sum / on_lanes : 0.0, 1e-9);
        moving += out.mean_speed > 1.0;
    }
    EXPECT_GT(with_leader, 100);
    EXPECT_GT(with_light, 100);
    EXPECT_GT(seen_red, 10);
    EXPECT_GT(seen_green, 10);
    EXPECT_GT(moving, 3000); // the background traffic moves
    EXPECT_GT(ego.s(), 400.0) << "the ego got stuck";
}

TEST(Ego, DrivesOnPastTheEndOfItsRoute)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5"};
    traffic_simulation sim(o);
    straight_ego ego{{760.0, 998.4, 0.0, 10.0}};
    sim.start(at_seconds(0), ego.in);
    for (int k = 0; k < 500; ++k) { // 100 m: off the end of the one-edge route, onto n4_5-n5_5
        sim.step(step20, ego.in);
        ego.advance(0.02);
    }
    EXPECT_EQ(libsumo::Vehicle::getLaneID("ego"), "n4_5-n5_5_0");
    EXPECT_NEAR(libsumo::Vehicle::getPosition("ego").x, ego.in.x, 1e-6);
    EXPECT_EQ(sim.ego_reinsertions(), 0);
    // past its end the route goes on straight ahead, to the city's edge
    EXPECT_EQ(sim.ego_route_now(), (std::vector<std::string>{"n3_5-n4_5", "n4_5-n5_5", "n5_5-n6_5", "n6_5-n7_5",
                                                             "n7_5-n8_5", "n8_5-n9_5", "n9_5-n10_5"}));
    EXPECT_EQ(libsumo::Vehicle::getRoute("ego"), sim.ego_route_now());
}

TEST(Route, WhatIsLeftOfItIsMeasuredToTheEndOfItsLastEdge)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "n4_5-n5_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    EXPECT_EQ(sim.outputs().route_left, -1.0); // before the first step SUMO has not placed the ego
    const double end_x = libsumo::Lane::getShape("n4_5-n5_5_0").value.back().x;
    for (int k = 0; k < 2500; ++k) { // at 10 m/s to 5 m before the end of n4_5-n5_5, about 340 m
        sim.step(step20, ego.in);
        ego.advance(0.02);
        if (end_x - ego.in.x < 5.0) break;
        // the junction n4_5 in between is on the route: no jump there
        ASSERT_NEAR(sim.outputs().route_left, end_x - libsumo::Vehicle::getPosition("ego").x, 0.05) << "step " << k;
    }
    EXPECT_LT(sim.outputs().route_left, 6.0);
    EXPECT_EQ(sim.ego_route_now(), o.ego_route);
}

TEST(Route, OffItsRouteTheEgoFollowsTheRoadStraightAheadToItsEnd)
{
    // the city's route 'ego' turns right at n7_5; an ego going straight on drives to the city's edge n10_5, where
    // row 5 ends in a T junction: the end of its route is the end of n9_5-n10_5
    traffic_simulation sim(options());
    straight_ego ego{{1300.0, 998.4, 0.0, 14.0}}; // on n6_5-n7_5, 100 m before n7_5
    sim.start(at_seconds(0), ego.in);
    const std::vector<std::string> planned = sim.ego_route();
    ASSERT_EQ(planned.back(), "n9_3-n10_3");
    const double end_x = libsumo::Lane::getShape("n9_5-n10_5_0").value.back().x;
    double before = 1e9;
    for (int k = 0; k < 2500 && ego.in.x < end_x - 10.0; ++k) {
        sim.step(step20, ego.in);
        ego.advance(0.02);
        const double left = sim.outputs().route_left;
        if (ego.in.x < 1380.0) {
            EXPECT_EQ(sim.ego_route_now(), planned);
            EXPECT_GT(left, 1000.0); // along the planned route, 2 km to its end at n10_3
        } else if (ego.in.x > 1420.0) {
            ASSERT_EQ(sim.ego_route_now(), (std::vector<std::string>{"n6_5-n7_5", "n7_5-n8_5", "n8_5-n9_5",
                                                                      "n9_5-n10_5"}));
            ASSERT_NEAR(left, end_x - libsumo::Vehicle::getPosition("ego").x, 0.05) << "at x " << ego.in.x;
            ASSERT_LT(left, before); // no jump at the junctions n8_5 and n9_5
        }
        before = left;
    }
    EXPECT_EQ(libsumo::Vehicle::getRoute("ego"), sim.ego_route_now()); // SUMO has it too: leaders, lights ahead
    EXPECT_LT(sim.outputs().route_left, 11.0);
}

TEST(Route, StraightContinuationsOfTheNetworks)
{
    const auto city = straight_continuations(nets / "city" / "city.net.xml");
    EXPECT_EQ(city.at("n6_5-n7_5"), "n7_5-n8_5");
    EXPECT_EQ(city.at("n3_5-n4_5"), "n4_5-n5_5");
    EXPECT_FALSE(city.count("n9_5-n10_5")); // a T junction at the city's edge: right or left only
    const auto country = straight_continuations(nets / "country" / "country.net.xml");
    EXPECT_EQ(country.at("main_e2"), "main_e3"); // through the village crossing
    EXPECT_EQ(country.at("main_e7"), "main_e8");
    EXPECT_FALSE(country.count("main_e8"));     // the road ends at 'east'
}

TEST(Ego, IsAddedAgainWhenSumoNoLongerKnowsIt)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "n4_5-n5_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    for (int k = 0; k < 100; ++k) {
        if (k == 50) libsumo::Vehicle::remove("ego"); // as SUMO does when a vehicle arrives
        sim.step(step20, ego.in);
        ego.advance(0.02);
    }
    EXPECT_EQ(sim.ego_reinsertions(), 1);
    EXPECT_NEAR(libsumo::Vehicle::getPosition("ego").x, ego.in.x, 1e-6);
    EXPECT_EQ(libsumo::Vehicle::getRoute("ego"), (std::vector<std::string>{"n3_5-n4_5", "n4_5-n5_5"}));
}

TEST(Ego, MayLeaveTheRoadForAWhile)
{
    auto o = options(city(), 0.02);
    o.ego_route = {"n3_5-n4_5", "n4_5-n5_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    for (int k = 0; k < 300; ++k) {
        ego.in.y = k > 100 && k < 200 ? 1023.4 : 998.4; // 25 m into the block and back
        sim.step(step20, ego.in);
        ego.advance(0.02);
        if (k > 101 && k < 200) {
            EXPECT_FALSE(sim.ego_in_network());
            EXPECT_EQ(sim.outputs().leader_gap, -1.0);
            EXPECT_EQ(sim.outputs().tls_state, 0);
        }
    }
    EXPECT_TRUE(sim.ego_in_network());
    EXPECT_EQ(libsumo::Vehicle::getLaneID("ego"), "n3_5-n4_5_0");
    EXPECT_EQ(sim.outputs().vehicles, libsumo::Vehicle::getIDCount() - 1);
}

TEST(Steps, ManySumoStepsPerCommunicationStep)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5"};
    traffic_simulation sim(o);
    straight_ego ego{east_on_row5(10.0)};
    sim.start(at_seconds(0), ego.in);
    sim.step(std::chrono::milliseconds(100), ego.in); // five SUMO steps, the ego dead-reckoned in each
    EXPECT_DOUBLE_EQ(libsumo::Simulation::getTime(), 0.1);
    EXPECT_NEAR(libsumo::Vehicle::getPosition("ego").x, 651.5, 1e-9);
}

TEST(Errors, AStepThatIsNoMultipleOfTheStepLength)
{
    auto o = options();
    traffic_simulation sim(o);
    sim.start(at_seconds(0), east_on_row5(0));
    try {
        sim.step(std::chrono::milliseconds(30), east_on_row5(0));
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("not a multiple of the SUMO step_length 0.02 s"), std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("stepMultiple"), std::string::npos) << e.what();
    }
}

TEST(Errors, AnUnknownEdgeInTheEgoRoute)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "no_such_edge"};
    traffic_simulation sim(o);
    try {
        sim.start(at_seconds(0), east_on_row5(0));
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("ego_route: edge 'no_such_edge' is not in the network"), std::string::npos) << m;
        EXPECT_NE(m.find("city.net.xml"), std::string::npos) << m;
    }
}

TEST(Errors, AnEgoRouteWhoseEdgesDoNotConnect)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5", "n8_8-n8_9"};
    traffic_simulation sim(o);
    try {
        sim.start(at_seconds(0), east_on_row5(0));
        sim.step(step20, east_on_row5(0));
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("ego_route: edge 'n8_8-n8_9' does not follow 'n3_5-n4_5'"),
                  std::string::npos)
            << e.what();
    }
}

TEST(Errors, AnEgoFarFromEveryRoad)
{
    auto o = options();
    o.ego_route = {"n3_5-n4_5"};
    traffic_simulation sim(o);
    sim.start(at_seconds(0), east_on_row5(0));
    try {
        sim.step(step20, {-5000, -5000, 0, 0});
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("the ego at (-5000, -5000) is 7071 m from the nearest road"), std::string::npos) << m;
        EXPECT_NE(m.find("SUMO net coordinates"), std::string::npos) << m;
    }
}

TEST(Errors, AConfigurationSumoRejects)
{
    // well-formed, every file present, but an option SUMO does not know
    const auto dir = std::filesystem::temp_directory_path() / ("adas-traffic-bad-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    {
        std::ofstream(dir / "bad.sumocfg")
            << "<configuration><input><net-file value=\"" << (nets / "city/city.net.xml").string()
            << "\"/></input><processing><no-such-option value=\"1\"/></processing></configuration>\n";
    }
    auto o = options(dir / "bad.sumocfg");
    o.ego = false;
    traffic_simulation sim(o);
    try {
        sim.start(at_seconds(0), {});
        FAIL() << "no error";
    } catch (const adas::error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("SUMO did not start with"), std::string::npos) << m;
        EXPECT_NE(m.find("bad.sumocfg"), std::string::npos) << m;
    }
    std::filesystem::remove_all(dir);
}

TEST(Outputs, VehicleStatesListEveryBackgroundVehicleAsSumoSeesIt)
{
    auto o = options();
    o.ego_route = {"n1_4-n1_5", "n1_5-n1_6"};
    traffic_simulation sim(o);
    straight_ego ego{{201.5, 925.0, std::numbers::pi / 2, 7.5}};
    sim.start(at_seconds(0), ego.in);
    EXPECT_EQ(sim.vehicle_states(), ""); // no background traffic yet (scale 0), the ego left out
    sim.api().add_route("car_route", {"n0_5-n1_5", "n1_5-n2_5"});
    sim.api().add_vehicle("car", "car_route", "car", "0", "50", "8");
    sim.api().add_vehicle("motorcycle", "car_route", "motorcycle", "0", "20", "5");
    for (int k = 0; k < 50; ++k) {
        sim.step(step20, ego.in);
        ego.advance(0.02);
    }
    const std::string s = sim.vehicle_states();
    std::map<std::string, std::vector<double>> by_type;
    std::size_t start = 0;
    while (start <= s.size()) {
        const auto end = std::min(s.find(';', start), s.size());
        std::istringstream rec(s.substr(start, end - start));
        std::string type, field;
        std::getline(rec, type, ',');
        std::vector<double> v;
        while (std::getline(rec, field, ',')) v.push_back(std::stod(field));
        ASSERT_EQ(v.size(), 4u) << s;
        by_type[type] = v;
        start = end + 1;
    }
    ASSERT_EQ(by_type.size(), 2u) << s;
    for (const char* id : {"car", "motorcycle"}) {
        const auto& v = by_type.at(id); // the vType ids are the vehicle ids here
        const auto p = libsumo::Vehicle::getPosition(id);
        EXPECT_NEAR(v[0], p.x, 0.006);
        EXPECT_NEAR(v[1], p.y, 0.006);
        EXPECT_NEAR(v[2], yaw_from_sumo_angle(libsumo::Vehicle::getAngle(id)), 0.0006);
        EXPECT_NEAR(v[3], libsumo::VehicleType::getLength(id), 0.06);
    }
    EXPECT_GT(by_type.at("car")[3], by_type.at("motorcycle")[3]);
}

TEST(Outputs, TlsStatesListEveryTrafficLightWithSumosStateString)
{
    auto o = options();
    o.ego_route = {"n1_4-n1_5", "n1_5-n1_6"};
    traffic_simulation sim(o);
    const ego_input ego{201.5, 925.0, std::numbers::pi / 2, 0}; // standing
    sim.start(at_seconds(0), ego);
    auto ids = libsumo::TrafficLight::getIDList();
    std::sort(ids.begin(), ids.end());
    ASSERT_FALSE(ids.empty()); // the city's signalled junctions
    std::set<std::string> seen_states;
    for (int round = 0; round < 2; ++round) {
        const std::string s = sim.tls_states();
        seen_states.insert(s);
        std::vector<std::string> got;
        std::size_t start = 0;
        while (start < s.size()) {
            const auto end = std::min(s.find(';', start), s.size());
            const std::string rec = s.substr(start, end - start);
            const auto comma = rec.find(',');
            ASSERT_NE(comma, std::string::npos) << rec;
            const std::string id = rec.substr(0, comma), state = rec.substr(comma + 1);
            EXPECT_EQ(state, libsumo::TrafficLight::getRedYellowGreenState(id)) << id;
            EXPECT_EQ(state.find_first_not_of("rRyYgGsuoO"), std::string::npos) << state;
            got.push_back(id);
            start = end + 1;
        }
        EXPECT_EQ(got, ids); // every light, sorted by id
        // Switch the first light to its next phase (the city's lights all start a 30 s phase at 0 s).
        libsumo::TrafficLight::setPhase(ids.front(), 1);
        sim.step(step20, ego);
    }
    EXPECT_EQ(seen_states.size(), 2u); // the switched light is seen
}
