// vp.fmu end to end: the real FMU zip run by the real adas-cosim. Its variable list against adas.dbc, FMI inputs
// packed into residual-bus frames on the CAN trace, statistics, parameter errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "adas/vp/dbc.h"
#include "support/process.h"
#include "support/test_system.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using adas::test::run_command;

namespace {

std::filesystem::path adas_dbc_path() { return std::filesystem::path(ADAS_TEST_SOURCE_DIR) / "ecu_apps/dbc/adas.dbc"; }

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file)
{
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

struct trace_line {
    double t;
    std::uint32_t id;
    dbc::frame_data data;
};

/// Parses "(0000000000.002162) can0 200#C4090000..." lines.
std::vector<trace_line> read_trace(const std::filesystem::path& file)
{
    std::vector<trace_line> out;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
        trace_line l{};
        const auto close = line.find(')');
        l.t = std::stod(line.substr(1, close - 1));
        const auto hash = line.find('#');
        const auto sp = line.rfind(' ', hash);
        l.id = static_cast<std::uint32_t>(std::stoul(line.substr(sp + 1, hash - sp - 1), nullptr, 16));
        const std::string hex = line.substr(hash + 1);
        for (std::size_t i = 0; i + 1 < hex.size() && i / 2 < 8; i += 2)
            l.data[i / 2] = static_cast<std::uint8_t>(std::stoul(hex.substr(i, 2), nullptr, 16));
        out.push_back(l);
    }
    return out;
}

} // namespace

TEST(VpFmu, ModelDescriptionListsTheSignalsOfTheDbc)
{
    // The unpacked FMU next to build/fmus/vp.fmu.
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file((std::string(ADAS_TEST_FMU_DIR) + "/vp/modelDescription.xml").c_str()));
    std::map<std::string, std::pair<std::string, std::string>> vars; // name → causality, type
    for (auto sv : doc.select_nodes("//ModelVariables/ScalarVariable")) {
        const auto n = sv.node();
        vars[n.attribute("name").value()] = {n.attribute("causality").value(), n.first_child().name()};
    }
    const auto db = dbc::load(adas_dbc_path());
    std::size_t signals = 0;
    for (const auto& m : db.messages)
        for (const auto& s : m.signals) {
            ++signals;
            ASSERT_TRUE(vars.contains(s.name)) << s.name;
            EXPECT_EQ(vars[s.name].first, m.transmitter == "RBS" ? "input" : "output") << s.name;
        }
    EXPECT_EQ(signals, 14u);
    // The types the other FMUs use for the same names (vehicle.json, the driver).
    EXPECT_EQ(vars["steer_adas"].second, "Real");
    EXPECT_EQ(vars["adas_steer_active"].second, "Boolean");
    EXPECT_EQ(vars["gear_cmd"].second, "Integer");
    EXPECT_EQ(vars["clutch_released"].second, "Boolean");
    EXPECT_EQ(vars["lka_mode"].second, "Integer");
    EXPECT_EQ(vars["engine_rpm"].second, "Real");
    for (const char* p : {"platform", "quantum", "threads", "strategy", "dbc", "stats_file", "can_trace"})
        EXPECT_EQ(vars[p].first, "parameter") << p;
    EXPECT_EQ(vars.size(), signals + 7);
}

TEST(VpFmu, ToolPrintsTheVariableListOfADbc)
{
    const auto r = run_command(std::string(ADAS_TEST_BIN_DIR) + "/adas-vp-tool --variables " + adas_dbc_path().string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    std::map<std::string, nlohmann::json> by_name;
    for (const auto& v : j["variables"]) by_name[v["name"]] = v;
    EXPECT_EQ(by_name["lane_d_left"]["causality"], "input");
    EXPECT_EQ(by_name["lane_d_left"]["start"], -1.0); // offset −1 m: "no line"
    EXPECT_EQ(by_name["lane_d_left"]["unit"], "m");
    EXPECT_EQ(by_name["steer_adas"]["causality"], "output");
    // A DBC the residual bus cannot use is refused with its location.
    adas::test_support::temp_dir d;
    std::ofstream(d / "dup.dbc") << "BU_: RBS E\nBO_ 1 a: 1 RBS\n SG_ v : 0|8@1+ (1,0) [0|0] \"\" E\n"
                                    "BO_ 2 b: 1 E\n SG_ v : 0|8@1+ (1,0) [0|0] \"\" RBS\n";
    const auto bad = run_command(std::string(ADAS_TEST_BIN_DIR) + "/adas-vp-tool --variables " + (d / "dup.dbc").string());
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.output.find("dup.dbc:5: signal name 'v'"), std::string::npos) << bad.output;
}

TEST(VpFmu, InputsTravelAsResidualBusFramesAtTheirCycle)
{
    adas::test_support::temp_dir d;
    adas::test::ssd_builder b;
    b.name = "vp_inputs";
    b.stop = 0.02;
    b.base_step = "0.002";
    b.component("clock", "clock").component("vp", "vp");
    b.connect("clock.time", "vp.lane_d_left");
    const auto ssd = b.write(d);
    const auto trace = d / "can.log";
    const auto stats = d / "stats.json";
    const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " -q --out " + (d / "out").string() +
                               " --param vp.platform=" + adas::vp::test::firmware("wfi_idle").string() +
                               " --param vp.can_trace=" + trace.string() + " --param vp.stats_file=" + stats.string() +
                               " --param vp.quantum=0.001");
    ASSERT_EQ(r.exit_code, 0) << r.output;

    // Every 2 ms the residual bus requests its four messages; 0x200 wins first, so it ends one frame after the
    // request. Its lane_d_left is the clock's time at the request.
    const auto db = dbc::load(adas_dbc_path());
    const auto* lane = db.find("RBS_LaneGeometry");
    const auto& d_left = *lane->find("lane_d_left");
    std::vector<trace_line> frames;
    for (const auto& l : read_trace(trace))
        if (l.id == 0x200) frames.push_back(l);
    ASSERT_EQ(frames.size(), 10u); // requests at 0, 2, .., 18 ms (the one at 20 ms would go out after the stop)
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const double requested = 0.002 * static_cast<double>(k);
        EXPECT_GT(frames[k].t, requested);
        EXPECT_LT(frames[k].t, requested + 0.0005);
        EXPECT_NEAR(dbc::unpack(d_left, frames[k].data), requested, 1e-9) << k;
        // The unconnected inputs keep their start values: lane_d_right −1 m = raw 0.
        EXPECT_EQ(frames[k].data[2], 0);
        EXPECT_EQ(frames[k].data[3], 0);
    }

    // Statistics: the firmware's vECU, the frames and the bus load.
    std::ifstream sf(stats);
    const auto js = nlohmann::json::parse(sf);
    EXPECT_NEAR(js["simulated_s"].get<double>(), 0.02, 1e-12);
    ASSERT_EQ(js["vecus"].size(), 1u);
    EXPECT_GT(js["vecus"][0]["instructions"].get<std::uint64_t>(), 0u);
    EXPECT_GT(js["vecus"][0]["idle_share"].get<double>(), 0.9);
    EXPECT_EQ(js["can"]["rbs"]["frames_sent"].get<std::uint64_t>(), 40u);
    EXPECT_EQ(js["can"]["frames"].get<std::uint64_t>(), 40u);
    EXPECT_GT(js["can"]["load"].get<double>(), 0.3);
    EXPECT_LT(js["can"]["load"].get<double>(), 0.6);

    // The outputs: nobody sends LKA/ATC frames on this platform, so they keep their initial values.
    const auto rows = read_csv(d / "out" / "results.csv");
    ASSERT_GT(rows.size(), 2u);
    const auto& head = rows[0];
    const auto col = std::find(head.begin(), head.end(), "vp.steer_adas") - head.begin();
    ASSERT_LT(static_cast<std::size_t>(col), head.size());
    EXPECT_EQ(std::stod(rows.back()[static_cast<std::size_t>(col)]), 0.0);
}

TEST(VpFmu, MissingPlatformIsAnErrorThatSaysWhatToSet)
{
    adas::test_support::temp_dir d;
    adas::test::ssd_builder b;
    b.stop = 0.01;
    b.base_step = "0.002";
    b.component("vp", "vp");
    const auto r = run_command(adas::test::cosim() + " run " + b.write(d).string() + " -q --out " + (d / "out").string());
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("parameter 'platform' is empty"), std::string::npos) << r.output;
    const auto r2 = run_command(adas::test::cosim() + " run " + b.write(d).string() + " -q --out " + (d / "out").string() +
                                " --param vp.platform=nope.json");
    EXPECT_NE(r2.exit_code, 0);
    EXPECT_NE(r2.output.find("platform 'nope.json' not found"), std::string::npos) << r2.output;
}
