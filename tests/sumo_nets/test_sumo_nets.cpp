// The built networks (build/sumo_nets/<net>/) have what docs/sumo-nets.md promises: grid size, junction types,
// lane counts, speed zones, buildings, the country road's length and curvature, the village junctions, the demand's
// vehicle types, and coordinates in the frame of the sources.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include "adas/traffic/sumo_config.h"

namespace {

const std::filesystem::path nets = ADAS_TEST_NETS_DIR;

struct point {
    double x, y;
};

std::vector<point> shape(const char* text)
{
    std::vector<point> out;
    std::istringstream in(text);
    std::string p;
    while (in >> p) {
        const auto comma = p.find(',');
        out.push_back({std::stod(p.substr(0, comma)), std::stod(p.substr(comma + 1))});
    }
    return out;
}

pugi::xml_document load(const std::filesystem::path& file)
{
    pugi::xml_document doc;
    const auto r = doc.load_file(file.c_str());
    EXPECT_TRUE(r) << file << ": " << r.description();
    return doc;
}

std::map<std::string, int> junction_types(const pugi::xml_document& net)
{
    std::map<std::string, int> types;
    for (const auto& j : net.child("net").children("junction")) {
        const std::string t = j.attribute("type").value();
        if (t != "internal") ++types[t];
    }
    return types;
}

bool is_internal(const pugi::xml_node& edge) { return std::string(edge.attribute("function").value()) == "internal"; }

constexpr double kmh(double v) { return v / 3.6; }

} // namespace

TEST(City, IsAGridOfAtLeastFiveByFiveBlocksInTheSourceFrame)
{
    const auto net = load(nets / "city/city.net.xml");
    std::set<std::string> nodes;
    for (const auto& j : net.child("net").children("junction")) nodes.insert(j.attribute("id").value());
    for (int i = 0; i <= 10; ++i)
        for (int j = 0; j <= 10; ++j)
            EXPECT_TRUE(nodes.count("n" + std::to_string(i) + "_" + std::to_string(j))) << i << "," << j;
    // --offset.disable-normalization: net coordinates are those of city.nod.xml
    EXPECT_STREQ(net.child("net").child("location").attribute("netOffset").value(), "0.00,0.00");
    const auto corner = net.child("net").find_child_by_attribute("junction", "id", "n10_10");
    EXPECT_DOUBLE_EQ(corner.attribute("x").as_double(), 2000.0);
    EXPECT_DOUBLE_EQ(corner.attribute("y").as_double(), 2000.0);
}

TEST(City, HasTrafficLightPriorityAndRightBeforeLeftJunctions)
{
    const auto types = junction_types(load(nets / "city/city.net.xml"));
    EXPECT_EQ(types.at("traffic_light"), 8);
    EXPECT_GE(types.at("priority"), 20);
    EXPECT_GE(types.at("right_before_left"), 20);
}

TEST(City, ArterialsHaveTwoLanesPerDirectionLocalStreetsOne)
{
    const auto net = load(nets / "city/city.net.xml");
    std::map<std::string, int> edges_of_type;
    for (const auto& e : net.child("net").children("edge")) {
        if (is_internal(e)) continue;
        const std::string type = e.attribute("type").value();
        const auto lanes = std::distance(e.children("lane").begin(), e.children("lane").end());
        ++edges_of_type[type];
        EXPECT_EQ(lanes, type == "arterial" ? 2 : 1) << e.attribute("id").value();
    }
    EXPECT_GE(edges_of_type["arterial"], 4 * 10 * 2);
    EXPECT_GE(edges_of_type["local30"], 50);
    EXPECT_GE(edges_of_type["local50"], 50);
    // both directions of a street: n3_5 -> n4_5 and back
    EXPECT_TRUE(net.child("net").find_child_by_attribute("edge", "id", "n3_5-n4_5"));
    EXPECT_TRUE(net.child("net").find_child_by_attribute("edge", "id", "n4_5-n3_5"));
}

TEST(City, HasThirtyAndFiftyZonesAndRightBeforeLeftOnlyInsideThirty)
{
    const auto net = load(nets / "city/city.net.xml");
    std::set<long> speeds;
    std::map<std::string, double> edge_speed;
    for (const auto& e : net.child("net").children("edge")) {
        if (is_internal(e)) continue;
        const double v = e.child("lane").attribute("speed").as_double();
        speeds.insert(std::lround(v * 3.6));
        edge_speed[e.attribute("id").value()] = v;
    }
    EXPECT_EQ(speeds, (std::set<long>{30, 50}));
    for (const auto& j : net.child("net").children("junction")) {
        if (std::string(j.attribute("type").value()) != "right_before_left") continue;
        std::istringstream lanes(j.attribute("incLanes").value());
        for (std::string lane; lanes >> lane;) {
            const std::string edge = lane.substr(0, lane.rfind('_'));
            EXPECT_NEAR(edge_speed.at(edge), kmh(30), 0.01) << j.attribute("id").value() << " " << edge;
        }
    }
}

TEST(City, TrafficLightProgramsCoverEveryControlledLink)
{
    const auto net = load(nets / "city/city.net.xml");
    std::map<std::string, int> links;
    for (const auto& c : net.child("net").children("connection"))
        if (c.attribute("tl")) links[c.attribute("tl").value()] = std::max(links[c.attribute("tl").value()],
                                                                            c.attribute("linkIndex").as_int() + 1);
    int programs = 0;
    for (const auto& tl : net.child("net").children("tlLogic")) {
        ++programs;
        int cycle = 0;
        for (const auto& ph : tl.children("phase")) {
            EXPECT_EQ(std::string(ph.attribute("state").value()).size(), std::size_t(links[tl.attribute("id").value()]));
            cycle += ph.attribute("duration").as_int();
        }
        EXPECT_EQ(cycle, 70) << tl.attribute("id").value();
    }
    EXPECT_EQ(programs, 8);
}

TEST(City, HasBuildings)
{
    const auto poly = load(nets / "city/city.poly.xml");
    int buildings = 0;
    for (const auto& p : poly.child("additional").children("poly"))
        if (std::string(p.attribute("type").value()) == "building") ++buildings;
    EXPECT_GE(buildings, 1000);
}

TEST(Country, MainRoadIsLongCurvyAndTwoWay)
{
    const auto net = load(nets / "country/country.net.xml");
    double length_east = 0, length_west = 0, min_radius = 1e9;
    std::set<long> speeds;
    for (const auto& e : net.child("net").children("edge")) {
        const std::string id = e.attribute("id").value();
        if (is_internal(e) || !id.starts_with("main_")) continue;
        ASSERT_EQ(std::distance(e.children("lane").begin(), e.children("lane").end()), 1) << id;
        const auto lane = e.child("lane");
        (id.starts_with("main_e") ? length_east : length_west) += lane.attribute("length").as_double();
        speeds.insert(std::lround(lane.attribute("speed").as_double() * 3.6));
        // radius of the circle through points 20 m apart (arcs are sampled every 5 m; coordinates have 1 cm, too
        // coarse for the sagitta of 5 m chords)
        const auto pts = shape(lane.attribute("shape").value());
        for (std::size_t i = 4; i + 4 < pts.size(); ++i) {
            bool on_arc = true;
            for (std::size_t k = i - 4; k < i + 4; ++k) {
                const double d = std::hypot(pts[k + 1].x - pts[k].x, pts[k + 1].y - pts[k].y);
                on_arc = on_arc && d > 3 && d < 8;
            }
            if (!on_arc) continue;
            const point a = pts[i - 4], b = pts[i], c = pts[i + 4];
            const double ab = std::hypot(b.x - a.x, b.y - a.y), bc = std::hypot(c.x - b.x, c.y - b.y),
                         ca = std::hypot(a.x - c.x, a.y - c.y);
            const double area2 = std::abs((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
            if (area2 < 1e-9) continue;
            min_radius = std::min(min_radius, ab * bc * ca / (2 * area2));
        }
    }
    EXPECT_GE(length_east, 5000.0);
    EXPECT_NEAR(length_west, length_east, 50.0);
    // the tightest curves are about 150 m (the lane is offset from the centre line by half a lane width)
    EXPECT_GT(min_radius, 140.0);
    EXPECT_LT(min_radius, 170.0);
    EXPECT_EQ(speeds, (std::set<long>{50, 70, 80, 100}));
}

TEST(Country, VillageHasASignalisedCrossingAndAJunction)
{
    const auto net = load(nets / "country/country.net.xml");
    const auto tls = net.child("net").find_child_by_attribute("junction", "id", "village_tls");
    ASSERT_TRUE(tls);
    EXPECT_STREQ(tls.attribute("type").value(), "traffic_light");
    const auto jct = net.child("net").find_child_by_attribute("junction", "id", "village_jct");
    ASSERT_TRUE(jct);
    EXPECT_STREQ(jct.attribute("type").value(), "priority");
    auto incoming = [](const pugi::xml_node& j) {
        std::istringstream in(j.attribute("incLanes").value());
        int n = 0;
        for (std::string l; in >> l;) ++n;
        return n;
    };
    EXPECT_EQ(incoming(tls), 4);
    EXPECT_EQ(incoming(jct), 3);
    // village speed 50 km/h on the edges around them
    const auto e = net.child("net").find_child_by_attribute("edge", "to", "village_tls");
    ASSERT_TRUE(e);
    EXPECT_NEAR(e.child("lane").attribute("speed").as_double(), kmh(50), 0.01);
    const auto poly = load(nets / "country/country.poly.xml");
    const auto polys = poly.child("additional").children("poly");
    EXPECT_GE(std::distance(polys.begin(), polys.end()), 30); // village houses and farms
}

TEST(Demand, MixedTrafficOfFiveVehicleClasses)
{
    const auto vt = load(nets / "city/vtypes.add.xml");
    std::map<std::string, std::string> vclass;
    for (const auto& t : vt.child("additional").children("vType"))
        vclass[t.attribute("id").value()] = t.attribute("vClass").value();
    EXPECT_EQ(vclass.at("car"), "passenger");
    EXPECT_EQ(vclass.at("truck"), "truck");
    EXPECT_EQ(vclass.at("bus"), "bus");
    EXPECT_EQ(vclass.at("motorcycle"), "motorcycle");
    EXPECT_EQ(vclass.at("bicycle"), "bicycle");
    EXPECT_TRUE(vclass.count("ego"));

    for (const char* net : {"city", "country"}) {
        const auto rou = load(nets / net / (std::string(net) + ".rou.xml"));
        std::set<std::string> used;
        int population = 0, flows = 0;
        for (const auto& v : rou.child("routes").children("vehicle")) {
            used.insert(v.attribute("type").value());
            ++population;
        }
        for (const auto& f : rou.child("routes").children("flow")) {
            used.insert(f.attribute("type").value());
            ++flows;
        }
        EXPECT_EQ(used, (std::set<std::string>{"car", "truck", "bus", "motorcycle", "bicycle"})) << net;
        EXPECT_GT(flows, 10) << net;
        // the file holds the stress level (SUMO --scale 1): at least 5000 vehicles in the city
        if (std::string(net) == "city") {
            EXPECT_GE(population, 5000);
        }
    }
}

TEST(Demand, HeavyVehiclesAvoidTheThirtyZones)
{
    const auto net = load(nets / "city/city.net.xml");
    std::set<std::string> zone30;
    for (const auto& e : net.child("net").children("edge"))
        if (std::string(e.attribute("type").value()) == "local30") zone30.insert(e.attribute("id").value());
    const auto rou = load(nets / "city/city.rou.xml");
    for (const auto& r : rou.child("routes").children("route")) {
        const std::string id = r.attribute("id").value();
        if (!id.starts_with("truck_") && !id.starts_with("bus_")) continue;
        std::istringstream edges(r.attribute("edges").value());
        for (std::string e; edges >> e;) EXPECT_FALSE(zone30.count(e)) << id << " uses " << e;
    }
}

TEST(Configs, NameOnlyExistingFiles)
{
    for (const char* net : {"city", "country"}) {
        const auto cfg = adas::traffic::read_sumo_config(nets / net / (std::string(net) + ".sumocfg"));
        EXPECT_EQ(cfg.net_file.filename(), std::string(net) + ".net.xml");
        EXPECT_EQ(cfg.route_files.size(), 2u);
        EXPECT_EQ(cfg.additional_files.size(), 2u);
    }
}

TEST(EgoPaths, FollowTheEgoRoutes)
{
    for (auto [net, min_length] : {std::pair{"city", 2000.0}, std::pair{"country", 5000.0}}) {
        std::ifstream in(nets / net / (std::string(net) + ".ego_path.csv"));
        ASSERT_TRUE(in) << net;
        std::string line;
        double s = 0, prev_x = 0, prev_y = 0, max_step = 0;
        int n = 0;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#') continue;
            double x, y, v;
            ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &s, &x, &y, &v), 4) << line;
            if (n++ > 0) max_step = std::max(max_step, std::hypot(x - prev_x, y - prev_y));
            prev_x = x, prev_y = y;
            EXPECT_GT(v, 0.0);
        }
        EXPECT_GE(s, min_length) << net;
        EXPECT_LE(max_step, 2.05) << net;
    }
}
