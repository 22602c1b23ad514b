// The SUMO network reader's connections and route checks (road_network.h) on the test net "cross": a priority
// junction c with arms w, e, s (and n, for buses only).
#include <gtest/gtest.h>

#include "adas/core/error.h"
#include "adas/vehicle/road_network.h"

using namespace adas::vehicle;

namespace {

road_network cross() { return road_network::load(std::string(ADAS_VEHICLE_TEST_NET_DIR) + "/cross.net.xml"); }

std::string error_of(const road_network& net, const std::vector<std::string>& route)
{
    try {
        check_route(net, route);
    } catch (const adas::error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(RoadNetwork, ConnectionsGoThroughTheJunctionsInternalLanes)
{
    const auto net = cross();
    const auto cons = net.connections_between(*net.find_edge("w_c"), *net.find_edge("c_s"));
    ASSERT_EQ(cons.size(), 1u);
    EXPECT_EQ(cons[0]->dir, 'r');
    EXPECT_EQ(net.lanes()[cons[0]->from_lane].id, "w_c_0"); // the right turn leaves from the right lane
    EXPECT_EQ(net.lanes()[cons[0]->to_lane].id, "c_s_0");
    ASSERT_FALSE(cons[0]->via.empty());
    const net_lane& via = net.lanes()[cons[0]->via.front()];
    EXPECT_TRUE(net.edges()[via.edge].internal);
    // the internal lane starts where the approach ends and ends where the exit starts
    EXPECT_LT((via.shape.front() - net.lanes()[cons[0]->from_lane].shape.back()).norm(), 0.1);
    EXPECT_LT((net.lanes()[cons[0]->via.back()].shape.back() - net.lanes()[cons[0]->to_lane].shape.front()).norm(), 0.1);
    // the main road is major, the side road yields
    const auto straight = net.connections_between(*net.find_edge("w_c"), *net.find_edge("c_e"));
    ASSERT_FALSE(straight.empty());
    EXPECT_EQ(straight[0]->dir, 's');
    EXPECT_EQ(straight[0]->state, 'M');
    const auto minor = net.connections_between(*net.find_edge("s_c"), *net.find_edge("c_e"));
    ASSERT_EQ(minor.size(), 1u);
    EXPECT_EQ(minor[0]->dir, 'r');
    EXPECT_EQ(minor[0]->state, 'm');
    EXPECT_DOUBLE_EQ(net.lanes()[minor[0]->from_lane].speed_mps, 8.33);
}

TEST(RoadNetwork, LanesClosedToTheVehicleClassDoNotConnect)
{
    const auto net = cross();
    EXPECT_FALSE(net.connected(*net.find_edge("w_c"), *net.find_edge("c_n")));
    EXPECT_TRUE(net.connected(*net.find_edge("w_c"), *net.find_edge("c_s")));
    const auto bus = road_network::load(net.file(), "bus");
    EXPECT_TRUE(bus.connected(*bus.find_edge("w_c"), *bus.find_edge("c_n")));
}

TEST(RoadNetwork, ARouteIsCheckedWithItsTurnsAndLength)
{
    const auto net = cross();
    const auto legs = check_route(net, {"w_c", "c_s"});
    ASSERT_EQ(legs.size(), 2u);
    EXPECT_EQ(legs[0].dir, 'r');
    EXPECT_EQ(legs[1].dir, 0);
    EXPECT_EQ(route_turns(legs), 1);
    EXPECT_EQ(route_turns(check_route(net, {"w_c", "c_e"})), 0);
    // two arms of about 200 m less the junction, plus the turn through it
    const double len = route_length(net, legs);
    EXPECT_GT(len, 380);
    EXPECT_LT(len, 410);
}

TEST(RoadNetwork, ABrokenRouteNamesTheEdgePairAndWhereTheEdgeLeads)
{
    const auto net = cross();
    const std::string gap = error_of(net, {"w_c", "e_c"});
    EXPECT_NE(gap.find("from edge 'w_c' to 'e_c'"), std::string::npos) << gap;
    EXPECT_NE(gap.find("c_e"), std::string::npos) << gap;  // where w_c does lead
    EXPECT_NE(gap.find("c_s"), std::string::npos) << gap;
    EXPECT_EQ(gap.find("c_n"), std::string::npos) << gap;  // buses only
    EXPECT_NE(error_of(net, {"w_c", "nowhere"}).find("'nowhere' is not an edge"), std::string::npos);
    EXPECT_NE(error_of(net, {"n_c", "c_e"}).find("no lane the ego's vehicle class may use"), std::string::npos);
    EXPECT_NE(error_of(net, {}).find("no edges"), std::string::npos);
}
