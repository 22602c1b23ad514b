// adas-cosim scenario (docs/own-network.md): the .ssd it writes from a SUMO network, an OpenStreetMap and an
// OpenDRIVE file, the import cache, and its errors for bad input. The drives on such scenarios are the end-to-end
// tests of tests/nets (test_own_network.py).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "../support/process.h"
#include "../support/temp_dir.h"

namespace fs = std::filesystem;
using adas::test::cosim;
using adas::test::run_command;
using adas::test_support::temp_dir;

namespace {

const fs::path cross_net = ADAS_TEST_CROSS_NET;
const fs::path nets = std::string(ADAS_TEST_SOURCE_DIR) + "/tests/nets";

/// The value of parameter `name` of component `comp` in an .ssd.
std::string parameter(const fs::path& ssd, const std::string& comp, const std::string& name)
{
    pugi::xml_document doc;
    EXPECT_TRUE(doc.load_file(ssd.c_str())) << ssd;
    const auto c = doc.child("ssd:SystemStructureDescription").child("ssd:System").child("ssd:Elements")
                       .find_child_by_attribute("ssd:Component", "name", comp.c_str());
    const auto p = c.child("ssd:ParameterBindings").child("ssd:ParameterBinding").child("ssd:ParameterValues")
                       .child("ssv:ParameterSet").child("ssv:Parameters")
                       .find_child_by_attribute("ssv:Parameter", "name", name.c_str());
    return p.first_child().attribute("value").value();
}

nlohmann::json record(const fs::path& dir) { return nlohmann::json::parse(std::ifstream(dir / "scenario.json")); }

} // namespace

TEST(Scenario, FromANetWithAGivenRouteEveryPathIsRelativeToTheSsd)
{
    temp_dir d;
    const auto r = run_command("cd / && " + cosim() + " scenario --net " + cross_net.string() +
                               " --ego-route w_c,c_s --ego-start w_c:0:20 --random-traffic 0 --sc scd --out " +
                               (d / "sc").string() + " --name cross_scd");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const fs::path ssd = d / "sc" / "cross_scd.ssd";
    EXPECT_NE(r.output.find(ssd.string()), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("1 junction turns"), std::string::npos) << r.output;
    // SUMO's router: the right turn w_c → c_s
    EXPECT_EQ(parameter(ssd, "traffic", "ego_route"), "w_c c_s");
    EXPECT_EQ(parameter(ssd, "driver", "route"), "w_c c_s");
    EXPECT_EQ(parameter(ssd, "traffic", "sumocfg"), "cross_scd.sumocfg");
    EXPECT_EQ(parameter(ssd, "traffic", "scale"), "1");
    EXPECT_EQ(parameter(ssd, "vehicle", "net"), fs::path(cross_net).lexically_relative(d / "sc").string());
    EXPECT_EQ(parameter(ssd, "vehicle", "start_edge"), "w_c");
    EXPECT_EQ(parameter(ssd, "vehicle", "start_lane"), "0");
    EXPECT_EQ(parameter(ssd, "vehicle", "start_pos"), "20");
    // the vECUs' platform and the FMUs, relative to the .ssd
    EXPECT_TRUE(fs::is_regular_file(d / "sc" / parameter(ssd, "vp", "platform")));
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file(ssd.c_str()));
    int components = 0;
    for (auto c : doc.child("ssd:SystemStructureDescription").child("ssd:System").child("ssd:Elements").children()) {
        ++components;
        const fs::path source = c.attribute("source").value();
        EXPECT_TRUE(source.is_relative()) << source;
        EXPECT_TRUE(fs::is_regular_file(d / "sc" / source)) << source;
    }
    EXPECT_EQ(components, 4); // traffic, vehicle, driver, vp
    // the generated .sumocfg names the net relative to itself
    std::ifstream cfg(d / "sc" / "cross_scd.sumocfg");
    const std::string text((std::istreambuf_iterator<char>(cfg)), {});
    EXPECT_NE(text.find("<net-file value=\"" + fs::path(cross_net).lexically_relative(d / "sc").string() + "\"/>"),
              std::string::npos) << text;
    const auto j = record(d / "sc");
    EXPECT_EQ(j["turns"], 1);
    EXPECT_GT(j["route_length_m"].get<double>(), 380);
}

TEST(Scenario, AnOpenStreetMapIsImportedOnceAndGetsAnAutomaticRoute)
{
    temp_dir d;
    // run in a folder of its own: nothing may be written into the working directory
    std::filesystem::create_directories(d / "cwd");
    const std::string cmd = "cd " + (d / "cwd").string() + " && " + cosim() + " scenario --osm " +
                            (nets / "small_town.osm").string() + " --out " + (d / "town").string();
    const auto first = run_command(cmd);
    ASSERT_EQ(first.exit_code, 0) << first.output;
    EXPECT_NE(first.output.find("imported by `"), std::string::npos) << first.output;
    EXPECT_NE(first.output.find("random trips per hour"), std::string::npos) << first.output;
    const auto j = record(d / "town");
    EXPECT_GE(j["route_length_m"].get<double>(), 1000);
    EXPECT_GE(j["turns"].get<int>(), 3);
    EXPECT_TRUE(fs::is_regular_file(d / "town" / "small_town.trips.xml"));
    const auto second = run_command(cmd);
    ASSERT_EQ(second.exit_code, 0) << second.output;
    EXPECT_NE(second.output.find("imported before from the same"), std::string::npos) << second.output;
    // the same seed, the same route
    EXPECT_EQ(record(d / "town")["route"], j["route"]);
    EXPECT_TRUE(std::filesystem::is_empty(d / "cwd"));
}

TEST(Scenario, AnOpenDriveFileIsImported)
{
    temp_dir d;
    const auto r = run_command(cosim() + " scenario --opendrive " + (nets / "small_roads.xodr").string() +
                               " --random-traffic 0 --out " + (d / "roads").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = record(d / "roads");
    EXPECT_GE(j["route_length_m"].get<double>(), 1000);
    EXPECT_GE(j["turns"].get<int>(), 3);
}

TEST(Scenario, BadInputGetsAnErrorNamingTheFileAndWhatToDo)
{
    temp_dir d;
    auto fails = [&](const std::string& args, const std::string& expected) {
        const auto r = run_command(cosim() + " scenario " + args + " --random-traffic 0 --out " + (d / "x").string());
        EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\nexpected: " << expected << "\n" << r.output;
    };
    fails("--osm " + (d / "missing.osm").string(), "--osm " + (d / "missing.osm").string() + ": no such file");
    std::ofstream(d / "broken.osm") << "<osm version=\"0.6\"><node id=\"1\" lat=\"x\"";
    fails("--osm " + (d / "broken.osm").string(), (d / "broken.osm").string() + ": netconvert could not import it");
    // no way from the main road back west without a turnaround
    fails("--net " + cross_net.string() + " --ego-route w_c,c_w", "SUMO's router found no route");
    fails("--net " + cross_net.string() + " --ego-route w_c,c_n", "SUMO's router found no route"); // buses only
    fails("--net " + cross_net.string() + " --ego-route w_c,c_s,s_c", "from edge 'c_s' to 's_c'");
    fails("--net " + cross_net.string() + " --ego-route w_c,c_e --ego-start w_c:1:5000", "outside the lane");
    fails("--net " + cross_net.string() + " --ego-route w_c,c_e --ego-start s_c", "not on the ego's route");
    fails("--net " + cross_net.string() + " --ego-route w_c,c_e --ego-start w_c:7", "has no lane 7");
    fails("--net " + cross_net.string() + " --ego-route w_c,c_e --ego-start n_c:0", "is closed to a passenger car");
    fails("--net " + cross_net.string() + " --min-route-length 5000", "no route of at least 5000 m");
    std::ofstream(d / "bad.sumocfg") << "<configuration><input><net-file value=\"nowhere.net.xml\"/></input></configuration>";
    fails("--sumocfg " + (d / "bad.sumocfg").string(), "net-file 'nowhere.net.xml' not found");
    fails("--net " + cross_net.string() + " --osm x.osm", "give exactly one of");
}
