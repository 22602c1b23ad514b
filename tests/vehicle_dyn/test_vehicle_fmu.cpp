// The vehicle FMU (FIP tool adas-vehicle-tool behind the generic adapter) end to end through adas-cosim: a scripted
// input (clock → gain → throttle), the scripted lane-following driver on a test net, bit-identical reruns, a
// clear error for a missing net, and the acceptance drive scenarios/vehicle_country.ssd (traffic + vehicle +
// scripted driver, 60 s on the country road in lane) when the traffic FMU and the country net are built.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/process.h"
#include "support/results_csv.h"
#include "support/test_system.h"
#include "vehicle_test_support.h"

namespace {

using adas::test::temp_dir;

std::string fmu(const std::string& name) { return std::string(ADAS_TEST_FMU_DIR) + "/" + name + ".fmu"; }

/// A component of a test system with typed parameter values.
struct component {
    component(std::string n, std::string f) : name(std::move(n)), fmu(std::move(f)) {}
    std::string name, fmu;
    std::vector<std::pair<std::string, std::string>> params; ///< name → "<ssv:Type value=.../>" element
    int step_multiple = 1;
    component& real(const std::string& n, double v)
    {
        std::ostringstream s;
        s.precision(17);
        s << v;
        params.emplace_back(n, "<ssv:Real value=\"" + s.str() + "\"/>");
        return *this;
    }
    component& integer(const std::string& n, int v)
    {
        params.emplace_back(n, "<ssv:Integer value=\"" + std::to_string(v) + "\"/>");
        return *this;
    }
    component& text(const std::string& n, const std::string& v)
    {
        params.emplace_back(n, "<ssv:String value=\"" + v + "\"/>");
        return *this;
    }
};

std::string ssd(const std::vector<component>& comps, const std::vector<std::pair<std::string, std::string>>& links,
                double stop, const std::string& base_step = "0.002")
{
    std::string s = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="vehicle_test"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  xmlns:adas="http://adas-cosim.org/SSP/1">
  <ssd:System name="vehicle_test">
    <ssd:Elements>
)";
    for (const auto& c : comps) {
        s += "      <ssd:Component name=\"" + c.name + "\" source=\"" + c.fmu + "\">\n";
        if (!c.params.empty()) {
            s += "        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version=\"1.0\" "
                 "name=\"p\"><ssv:Parameters>\n";
            for (const auto& [n, v] : c.params) s += "          <ssv:Parameter name=\"" + n + "\">" + v + "</ssv:Parameter>\n";
            s += "        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>\n";
        }
        if (c.step_multiple != 1)
            s += "        <ssd:Annotations><ssc:Annotation type=\"org.adas-cosim.component\"><adas:Component stepMultiple=\"" +
                 std::to_string(c.step_multiple) + "\"/></ssc:Annotation></ssd:Annotations>\n";
        s += "      </ssd:Component>\n";
    }
    s += "    </ssd:Elements>\n    <ssd:Connections>\n";
    for (const auto& [from, to] : links) {
        const auto a = from.find('.'), b = to.find('.');
        s += "      <ssd:Connection startElement=\"" + from.substr(0, a) + "\" startConnector=\"" + from.substr(a + 1) +
             "\" endElement=\"" + to.substr(0, b) + "\" endConnector=\"" + to.substr(b + 1) + "\"/>\n";
    }
    s += "    </ssd:Connections>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"0\" stopTime=\"" +
         std::to_string(stop) + "\">\n    <ssd:Annotations><ssc:Annotation type=\"org.adas-cosim.master\"><adas:Master baseStep=\"" +
         base_step + "\"/></ssc:Annotation></ssd:Annotations>\n  </ssd:DefaultExperiment>\n</ssd:SystemStructureDescription>\n";
    return s;
}

/// results.csv as columns by name.
std::map<std::string, std::vector<double>> read_csv(const std::filesystem::path& file) { return adas::test::read_columns(file); }

adas::test::command_result run_system(const temp_dir& dir, const std::string& text, const std::string& extra = "")
{
    std::ofstream(dir / "system.ssd") << text;
    return adas::test::run_command(adas::test::cosim() + " run " + (dir / "system.ssd").string() + " --out " +
                                   (dir / "out").string() + " -q " + extra);
}

/// Vehicle + scripted driver on the straight test net, the driver's inputs from the vehicle's outputs.
std::string lane_following_system(double stop)
{
    component vehicle{"vehicle", fmu("vehicle")};
    vehicle.text("vehicle", "car").text("net", adas::vehicle::test::test_net("straight")).text("start_edge", "east")
        .integer("start_lane", 0).real("start_pos", 20);
    component driver{"driver", fmu("scripted_driver")};
    driver.real("target_speed", 15).real("wheelbase", 2.65).real("preview", 10).real("shift_up_rpm", 4000);
    driver.step_multiple = 5;
    std::vector<std::pair<std::string, std::string>> links = {
        {"vehicle.speed", "driver.speed"},           {"vehicle.lane_d_left", "driver.lane_d_left"},
        {"vehicle.lane_d_right", "driver.lane_d_right"}, {"vehicle.veh_road_angle", "driver.veh_road_angle"},
        {"vehicle.road_angle_valid", "driver.road_angle_valid"}, {"vehicle.engine_rpm", "driver.engine_rpm"},
        {"vehicle.gear", "driver.gear"},             {"vehicle.clutch_released", "driver.clutch_released"},
        {"driver.throttle", "vehicle.throttle"},     {"driver.brake", "vehicle.brake"},
        {"driver.steer_driver", "vehicle.steer_driver"}, {"driver.gear_cmd", "vehicle.gear_cmd"},
    };
    return ssd({vehicle, driver}, links, stop);
}

} // namespace

TEST(VehicleFmu, InspectListsTheContractVariables)
{
    const auto r = adas::test::run_command(adas::test::cosim() + " inspect " + fmu("vehicle"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* v : {"throttle", "brake", "steer_driver", "steer_adas", "adas_steer_active", "gear_cmd", "x", "y", "yaw",
                          "speed", "yaw_rate", "engine_rpm", "gear", "clutch_released", "lane_d_left", "lane_d_right",
                          "lane_width", "road_width", "veh_road_angle", "seg_rel_yaw", "lane_index"})
        EXPECT_NE(r.output.find(v), std::string::npos) << v << "\n" << r.output;
}

TEST(VehicleFmu, ScriptedThrottleFromClockAndGain)
{
    temp_dir dir;
    component clock{"clock", fmu("clock")};
    component gain{"gain", fmu("gain")};
    gain.real("k", 0.2); // throttle = 0.2·t
    component vehicle{"vehicle", fmu("vehicle")};
    vehicle.integer("start_gear", 1); // gear_cmd unconnected: the start gear stays
    const auto r = run_system(dir, ssd({clock, gain, vehicle}, {{"clock.time", "gain.u"}, {"gain.y", "vehicle.throttle"}}, 4.0));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto csv = read_csv(dir / "out" / "results.csv");
    ASSERT_FALSE(csv["vehicle.speed"].empty()) << r.output;
    EXPECT_GT(csv["vehicle.speed"].back(), 2.0);
    EXPECT_GT(csv["vehicle.x"].back(), 2.0);
    EXPECT_EQ(csv["vehicle.gear"].back(), 1);
    EXPECT_EQ(csv["vehicle.lane_d_left"].back(), -1); // no net: no lines
}

TEST(VehicleFmu, ScriptedDriverKeepsTheLaneOnATestNet)
{
    temp_dir dir;
    const auto r = run_system(dir, lane_following_system(20.0));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto csv = read_csv(dir / "out" / "results.csv");
    const auto& y = csv["vehicle.y"];
    ASSERT_GT(y.size(), 1000u) << r.output;
    for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(y[i], -5.25, 0.3) << "row " << i; // lane east_0's centre
    EXPECT_NEAR(csv["vehicle.speed"].back(), 15, 1.0);
    EXPECT_NEAR(csv["vehicle.lane_width"].back(), 3.5, 0.01);
    EXPECT_EQ(csv["vehicle.lane_index"].back(), 0);
    EXPECT_GE(csv["vehicle.gear"].back(), 2);
    // Plot-ready sensor columns are in the CSV.
    for (const char* c : {"vehicle.lane_d_left", "vehicle.lane_d_right", "vehicle.road_width", "vehicle.veh_road_angle",
                          "vehicle.seg_rel_yaw"})
        EXPECT_EQ(csv[c].size(), y.size()) << c;
}

TEST(VehicleFmu, RerunsAreBitIdentical)
{
    temp_dir a, b;
    const auto ra = run_system(a, lane_following_system(5.0)), rb = run_system(b, lane_following_system(5.0));
    ASSERT_EQ(ra.exit_code, 0) << ra.output;
    ASSERT_EQ(rb.exit_code, 0) << rb.output;
    std::ifstream fa(a / "out" / "results.csv"), fb(b / "out" / "results.csv");
    std::stringstream sa, sb;
    sa << fa.rdbuf();
    sb << fb.rdbuf();
    EXPECT_GT(sa.str().size(), 10000u);
    EXPECT_TRUE(sa.str() == sb.str());
}

TEST(VehicleFmu, MissingNetIsAClearError)
{
    temp_dir dir;
    component vehicle{"vehicle", fmu("vehicle")};
    vehicle.text("net", "/nonexistent/nowhere.net.xml");
    const auto r = run_system(dir, ssd({vehicle}, {}, 1.0));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("/nonexistent/nowhere.net.xml"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("not found"), std::string::npos) << r.output;
}

#ifdef ADAS_VEHICLE_TEST_TRAFFIC
TEST(VehicleFmu, AcceptanceCountryRoad60sInLaneWithTraffic)
{
    // The scenario as shipped, with its FMUs taken from this build (its sources point at build/fmus).
    std::ifstream in(std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/vehicle_country.ssd");
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    for (std::size_t p; (p = s.find("../build/fmus/")) != std::string::npos;)
        s.replace(p, std::string("../build/fmus/").size(), std::string(ADAS_TEST_FMU_DIR) + "/");
    temp_dir dir;
    const auto r = run_system(dir, s);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto csv = read_csv(dir / "out" / "results.csv");
    const auto& t = csv["time"];
    ASSERT_FALSE(t.empty());
    EXPECT_NEAR(t.back(), 60.0, 1e-9);
    const auto &dl = csv["vehicle.lane_d_left"], &dr = csv["vehicle.lane_d_right"], &idx = csv["vehicle.lane_index"];
    const double half_gap = 0.5 * (3.5 - 1.8); // lane width minus the car's width, halved: room on each side
    for (std::size_t i = 0; i < t.size(); ++i) {
        ASSERT_GE(dl[i], 0) << "t " << t[i]; // a line seen on both sides all the time ...
        ASSERT_GE(dr[i], 0) << "t " << t[i];
        ASSERT_LT(std::abs(0.5 * (dl[i] - dr[i])), half_gap) << "t " << t[i]; // ... and the car inside them
        ASSERT_EQ(idx[i], 0) << "t " << t[i];
    }
    EXPECT_GT(csv["vehicle.x"].back() - csv["vehicle.x"].front(), 1000); // it really drove
    EXPECT_EQ(csv["traffic.collisions"].back(), 0);
}
#endif
