// The route mode's path (route_path.h) on small nets: the lane plan (lanes that continue the route, lane changes
// placed before the junction, squeezed into a short edge with a note), the lanes joined through the junctions'
// internal lanes, the stations and the monotone projection, the length. Nets: cross (a priority junction, two lanes
// eastbound on w_c), block (a square of two-lane roads with T junctions at its corners).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "adas/core/error.h"
#include "adas/driver/route_path.h"

using namespace adas::driver;
using adas::vehicle::check_route;
using adas::vehicle::road_network;

namespace {

road_network load(const std::string& name) { return road_network::load(std::string(ADAS_DRIVER_TEST_NET_DIR) + "/" + name + ".net.xml"); }

route_path plan(const road_network& net, const std::string& route, int start_lane = 0, double start_pos = 10.0,
                lane_change_rules rules = {})
{
    return route_path::plan(net, check_route(net, split_route(route)), start_lane, start_pos, rules);
}

/// The lateral distance of p from the centre line of lane `id` (positive: left of it).
double left_of_lane(const road_network& net, const std::string& edge, int lane, const vec2& p)
{
    const auto& shape = net.lane(edge, lane).shape;
    double best = 1e9, off = 0;
    for (std::size_t i = 1; i < shape.size(); ++i) {
        const vec2 a = shape[i - 1], d = shape[i] - a;
        const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        const vec2 q = a + t * d;
        if ((p - q).norm() < best) {
            best = (p - q).norm();
            off = (d.x() * (p - q).y() - d.y() * (p - q).x()) / d.norm();
        }
    }
    return off;
}

} // namespace

TEST(RoutePath, SplitRouteTakesSumosSpaceSeparatedIds)
{
    EXPECT_EQ(split_route("a b  c"), (std::vector<std::string>{"a", "b", "c"}));
    EXPECT_EQ(split_route("\ta\n b "), (std::vector<std::string>{"a", "b"}));
    EXPECT_TRUE(split_route("   ").empty());
}

TEST(RoutePath, ALaneThatContinuesTheRouteIsKept)
{
    const auto net = load("cross");
    for (int lane : {0, 1}) {
        const auto path = plan(net, "w_c c_e", lane);
        ASSERT_EQ(path.legs().size(), 2u);
        EXPECT_EQ(path.legs()[0].allowed, (std::vector<int>{0, 1})); // both lanes go straight on
        EXPECT_EQ(path.legs()[0].entry_lane, lane);
        EXPECT_EQ(path.legs()[0].exit_lane, lane);
        EXPECT_EQ(path.legs()[1].entry_lane, lane);
        EXPECT_EQ(path.legs()[0].dir, 's');
        for (const auto& pc : path.pieces()) EXPECT_NE(pc.what, path_piece::kind::lane_change);
        EXPECT_EQ(path.turns(), 0);
        EXPECT_TRUE(path.notes().empty());
    }
}

TEST(RoutePath, TheLaneChangeForATurnIsFinishedBeforeTheStopLine)
{
    // w_c → c_s turns right from lane 0 only: starting in lane 1 the driver changes over before the junction
    const auto net = load("cross");
    const auto path = plan(net, "w_c c_s", 1);
    const leg_plan& leg = path.legs()[0];
    EXPECT_EQ(leg.allowed, (std::vector<int>{0}));
    EXPECT_EQ(leg.entry_lane, 1);
    EXPECT_EQ(leg.exit_lane, 0);
    EXPECT_EQ(leg.dir, 'r');
    EXPECT_FALSE(leg.squeezed);
    const double len = net.lane("w_c", 1).length_m;
    const double change = leg.change_end_m - leg.change_begin_m;
    EXPECT_NEAR(change, std::max(25.0, 3.0 * 13.89), 1e-9);   // 3 s at the lane's speed, at least 25 m
    EXPECT_LE(leg.change_end_m, len - 15.0);                  // finished 15 m before the stop line
    EXPECT_GE(leg.change_begin_m, 10.0);                      // after the start
    // on lane 1 before the change, on lane 0 after it (its centre 3.5 m to the right), smoothly in between
    const path_piece* lc = nullptr;
    for (const auto& pc : path.pieces())
        if (pc.what == path_piece::kind::lane_change) lc = &pc;
    ASSERT_NE(lc, nullptr);
    EXPECT_NEAR(left_of_lane(net, "w_c", 0, path.point_at(lc->begin_m - 1.0)), 3.5, 0.01);
    EXPECT_NEAR(left_of_lane(net, "w_c", 0, path.point_at(lc->end_m + 1.0)), 0.0, 0.01);
    EXPECT_NEAR(left_of_lane(net, "w_c", 0, path.point_at(0.5 * (lc->begin_m + lc->end_m))), 1.75, 0.05);
    double last = 3.6;
    for (double s = lc->begin_m; s <= lc->end_m; s += 0.5) { // monotone towards lane 0, no overshoot
        const double off = left_of_lane(net, "w_c", 0, path.point_at(s));
        EXPECT_LE(off, last + 1e-6);
        EXPECT_GE(off, -1e-6);
        last = off;
    }
    // the curvature of the change stays below what the curve speed would slow for at the lane's speed
    for (double s = lc->begin_m; s <= lc->end_m; s += 1.0) EXPECT_LT(std::abs(path.curvature_at(s)), 2.0 / (13.89 * 13.89));
}

TEST(RoutePath, InternalLanesJoinTheLanesThroughTheJunction)
{
    const auto net = load("cross");
    const auto legs = check_route(net, {"w_c", "c_s"});
    const auto path = route_path::plan(net, legs, 0, 0.0, {});
    // one polyline: stations rise, no gap between points, pieces contiguous from 0 to the length
    for (std::size_t i = 1; i < path.points().size(); ++i) {
        EXPECT_GT(path.stations()[i], path.stations()[i - 1]);
        EXPECT_NEAR(path.stations()[i] - path.stations()[i - 1], (path.points()[i] - path.points()[i - 1]).norm(), 1e-9);
        EXPECT_LT((path.points()[i] - path.points()[i - 1]).norm(), 200.0);
    }
    EXPECT_DOUBLE_EQ(path.pieces().front().begin_m, 0.0);
    EXPECT_DOUBLE_EQ(path.pieces().back().end_m, path.length());
    for (std::size_t k = 1; k < path.pieces().size(); ++k) EXPECT_DOUBLE_EQ(path.pieces()[k].begin_m, path.pieces()[k - 1].end_m);
    // the pieces: w_c_0, the right turn's internal lane(s), c_s_0
    ASSERT_GE(path.pieces().size(), 3u);
    EXPECT_EQ(net.lanes()[path.pieces().front().lane].id, "w_c_0");
    EXPECT_EQ(net.lanes()[path.pieces().back().lane].id, "c_s_0");
    bool internal = false;
    for (const auto& pc : path.pieces())
        if (pc.what == path_piece::kind::internal) {
            internal = true;
            EXPECT_TRUE(pc.turn);
            EXPECT_TRUE(net.edges()[net.lanes()[pc.lane].edge].internal);
            // through the junction the path turns right: negative curvature, about the internal lane's radius
            EXPECT_LT(path.curvature_at(0.5 * (pc.begin_m + pc.end_m)), -0.02);
        }
    EXPECT_TRUE(internal);
    EXPECT_EQ(path.turns(), 1);
    EXPECT_EQ(path.turns_before(path.pieces().front().end_m), 0);
    EXPECT_EQ(path.turns_before(path.length()), 1);
    // it ends where c_s ends and is as long as the route (lanes plus internal lanes)
    EXPECT_LT((path.points().back() - net.lane("c_s", 0).shape.back()).norm(), 1e-6);
    EXPECT_NEAR(path.length(), route_length(net, legs), 0.5);
    // headings: east at the start, south at the end
    EXPECT_NEAR(path.heading_at(5.0), 0.0, 1e-3);
    EXPECT_NEAR(path.heading_at(path.length() - 5.0), -M_PI / 2, 1e-3);
}

TEST(RoutePath, ABlockRoundChangesLanesForEachTurnAndCountsFourTurns)
{
    // w0_sw (lane 0) straight over sw, three left turns (from the left lane, landing in it), a right turn at the
    // end (from the right lane): one change to lane 1 on sw_se, one back to lane 0 on nw_sw.
    const auto net = load("block");
    const auto path = plan(net, "w0_sw sw_se se_ne ne_nw nw_sw sw_w0", 0);
    ASSERT_EQ(path.legs().size(), 6u);
    const int exits[] = {0, 1, 1, 1, 0, 0};
    const char dirs[] = {'s', 'l', 'l', 'l', 'r', 0};
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(path.legs()[i].exit_lane, exits[i]) << i;
        EXPECT_EQ(path.legs()[i].dir, dirs[i]) << i;
    }
    int changes = 0;
    for (const auto& pc : path.pieces()) changes += pc.what == path_piece::kind::lane_change;
    EXPECT_EQ(changes, 2);
    EXPECT_EQ(path.turns(), 4);
    // the 30 km/h side has its speed on the path
    bool slow = false;
    for (const auto& pc : path.pieces())
        if (pc.what == path_piece::kind::lane && net.edges()[net.lanes()[pc.lane].edge].id == "ne_nw") {
            slow = true;
            EXPECT_DOUBLE_EQ(pc.speed_mps, 8.33);
        }
    EXPECT_TRUE(slow);
    EXPECT_NEAR(path.length(), route_length(net, check_route(net, split_route("w0_sw sw_se se_ne ne_nw nw_sw sw_w0"))), 2.0);
}

TEST(RoutePath, AnEdgeTooShortForTheChangeGetsItAsEarlyAsPossibleWithANote)
{
    // changes of at least 300 m do not fit in w_c (about 190 m): it begins at the start position and says so
    const auto net = load("cross");
    lane_change_rules rules;
    rules.min_length_m = 300.0;
    const auto path = plan(net, "w_c c_s", 1, 20.0, rules);
    const leg_plan& leg = path.legs()[0];
    EXPECT_TRUE(leg.squeezed);
    EXPECT_DOUBLE_EQ(leg.change_begin_m, 20.0);
    EXPECT_NEAR(leg.change_end_m, net.lane("w_c", 1).length_m - 15.0, 1e-9); // still 15 m before the stop line
    ASSERT_EQ(path.notes().size(), 1u);
    EXPECT_NE(path.notes()[0].find("edge 'w_c'"), std::string::npos) << path.notes()[0];
    EXPECT_NE(path.notes()[0].find("too short for 1 lane change(s) of 300 m"), std::string::npos) << path.notes()[0];
}

TEST(RoutePath, ProjectionIsMonotoneAndStaysOnItsPassThroughAJunction)
{
    // The block round passes junction sw twice: at the start (w0_sw → sw_se) and at the end (nw_sw → sw_w0). A
    // position there belongs to whichever pass the search window around the last station is in.
    const auto net = load("block");
    const auto path = plan(net, "w0_sw sw_se se_ne ne_nw nw_sw sw_w0", 0, 0.0);
    // walk along the path 0.4 m to the left of it, projecting near the last station only
    double s = 0.0;
    for (double truth = 0.0; truth < path.length(); truth += 0.7) {
        const double h = path.heading_at(truth);
        const vec2 p = path.point_at(truth) + 0.4 * vec2(-std::sin(h), std::cos(h));
        const auto pr = path.project(p, s, s + 10.0);
        EXPECT_GE(pr.station_m, s);
        // the station is where the point came from (corners of the polyline: within centimetres)
        ASSERT_NEAR(pr.station_m, truth, 0.6) << truth;
        EXPECT_NEAR(pr.offset_m, 0.4, 0.05) << truth;
        s = pr.station_m;
    }
    // the junction sw in the first pass and in the last: the same point projects to either, by the window
    const auto first = path.pieces()[1]; // the internal lane of the first pass
    ASSERT_EQ(first.what, path_piece::kind::internal);
    const vec2 p = path.point_at(0.5 * (first.begin_m + first.end_m));
    EXPECT_NEAR(path.project(p, 0.0, first.end_m + 10).station_m, 0.5 * (first.begin_m + first.end_m), 1e-6);
    const double late = path.length() - 150.0; // on nw_sw, before sw
    EXPECT_GT(path.project(p, late, late + 200.0).station_m, late);
    // the position on the lanes of an edge
    const auto lp = locate_on_edge(net, *net.find_edge("w0_sw"), net.lane("w0_sw", 1).shape.front() + vec2(30.0, 0.2));
    EXPECT_EQ(lp.lane, 1);
    EXPECT_NEAR(lp.pos_m, 30.0, 1e-6);
    EXPECT_NEAR(lp.distance_m, 0.2, 1e-6);
}

TEST(RoutePath, ALongCurveHasItsCurvature)
{
    const auto net = load("motorway");
    const auto path = plan(net, "m0_m1 m1_m2 m2_m3", 0);
    // on the arc of radius 1000 m (left): 1/1000 1/m; straight before and after it
    const double arc_mid = net.lane("m0_m1", 0).length_m + 260.0;
    EXPECT_NEAR(path.curvature_at(arc_mid), 1.0 / 1000.0, 2e-4);
    EXPECT_NEAR(path.curvature_at(500.0), 0.0, 1e-9);
    EXPECT_NEAR(path.curvature_at(path.length() - 300.0), 0.0, 1e-9);
    EXPECT_NEAR(path.length(), 2000 + 1000 * M_PI / 6 + 1500, 5.0);
}
