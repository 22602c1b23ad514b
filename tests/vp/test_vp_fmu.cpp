// vp.fmu end to end: the real FMU zip run by the real adas-cosim. Its variable list against adas.dbc, FMI inputs
// packed into residual-bus frames on the CAN trace, statistics, parameter errors.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "adas/vp/dbc.h"
#include "support/process.h"
#include "support/results_csv.h"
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
    EXPECT_EQ(signals, 16u); // 14 of the signal contract + ATC_Status's two (SCC/SCD inter-vECU)
    // The types the other FMUs use for the same names (vehicle.json, the driver).
    EXPECT_EQ(vars["steer_adas"].second, "Real");
    EXPECT_EQ(vars["adas_steer_active"].second, "Boolean");
    EXPECT_EQ(vars["gear_cmd"].second, "Integer");
    EXPECT_EQ(vars["clutch_released"].second, "Boolean");
    EXPECT_EQ(vars["lka_mode"].second, "Integer");
    EXPECT_EQ(vars["engine_rpm"].second, "Real");
    EXPECT_EQ(vars["fwd_lka_mode"].second, "Integer");
    for (const char* p : {"platform", "quantum", "threads", "strategy", "dbc", "can_bus", "stats_file", "can_trace",
                          "calibration", "can_replay", "load_period"})
        EXPECT_EQ(vars[p].first, "parameter") << p;
    // The live view's vECU load: locals (never connected, not in results.csv by default), eight slots.
    for (int i = 1; i <= 8; ++i)
        for (const char* what : {"_mips", "_idle"}) {
            const std::string n = "ecu" + std::to_string(i) + what;
            EXPECT_EQ(vars[n].first, "local") << n;
            EXPECT_EQ(vars[n].second, "Real") << n;
        }
    EXPECT_EQ(vars.size(), signals + 11 + 16);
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
    // Types by rule (1 bit → Boolean, factor 1 → Integer, else Real) unless the signal attribute FmiType says.
    std::ofstream(d / "types.dbc") << "BU_: RBS E\nBO_ 1 a: 8 RBS\n"
                                      " SG_ flag : 0|1@1+ (1,0) [0|1] \"\" E\n"
                                      " SG_ count : 8|8@1- (1,0) [0|0] \"\" E\n"
                                      " SG_ level : 16|8@1+ (0.5,0) [0|0] \"\" E\n"
                                      " SG_ raw : 24|8@1+ (1,0) [0|0] \"\" E\n"
                                      "BA_DEF_ SG_ \"FmiType\" STRING ;\nBA_ \"FmiType\" SG_ 1 raw \"Real\";\n";
    const auto types = run_command(std::string(ADAS_TEST_BIN_DIR) + "/adas-vp-tool --variables " + (d / "types.dbc").string());
    ASSERT_EQ(types.exit_code, 0) << types.output;
    std::map<std::string, std::string> type_of;
    const auto list = nlohmann::json::parse(types.output);
    for (const auto& v : list["variables"]) type_of[v["name"].get<std::string>()] = v["type"].get<std::string>();
    EXPECT_EQ(type_of["flag"], "Boolean");
    EXPECT_EQ(type_of["count"], "Integer");
    EXPECT_EQ(type_of["level"], "Real");
    EXPECT_EQ(type_of["raw"], "Real");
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
    // The wall-clock load variables are locals: results.csv stays deterministic.
    for (const auto& h : head) EXPECT_EQ(h.find("ecu"), std::string::npos) << h;
}

TEST(VpFmu, LoadLocalsGiveEachVecusMipsAndIdleShare)
{
    adas::test_support::temp_dir d;
    adas::test::ssd_builder b;
    b.name = "vp_load";
    b.stop = 0.1;
    b.base_step = "0.002";
    b.component("vp", "vp");
    const auto ssd = b.write(d);
    auto run = [&](const std::string& period, const std::string& out) {
        const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " -q --out " + (d / out).string() +
                                   " --param vp.platform=" + adas::vp::test::firmware("wfi_idle").string() +
                                   " --param vp.load_period=" + period +
                                   " --record vp.ecu1_mips --record vp.ecu1_idle --record vp.ecu2_mips --record vp.ecu2_idle");
        EXPECT_EQ(r.exit_code, 0) << r.output;
        const auto rows = read_csv(d / out / "results.csv");
        EXPECT_EQ(rows.size(), 52u); // header, t = 0 and 50 steps
        return rows;
    };
    // Measured at every step (any period shorter than a step).
    const auto rows = run("1e-9", "every_step");
    ASSERT_GE(rows.size(), 3u);
    const std::vector<std::string> head = {"time", "vp.ecu1_mips", "vp.ecu1_idle", "vp.ecu2_mips", "vp.ecu2_idle"};
    ASSERT_EQ(rows[0], head);
    EXPECT_EQ(std::stod(rows[1][1]), -1.0); // nothing measured before the first step
    // A step spent entirely in WFI executes nothing (0 MIPS, idle 1); over the run the vECU does execute.
    double most = 0;
    for (std::size_t k = 2; k < rows.size(); ++k) {
        EXPECT_GE(std::stod(rows[k][1]), 0.0) << k;
        most = std::max(most, std::stod(rows[k][1]));
        EXPECT_GE(std::stod(rows[k][2]), 0.0) << k;
        EXPECT_LE(std::stod(rows[k][2]), 1.0) << k;
        EXPECT_EQ(std::stod(rows[k][3]), -1.0) << k; // the platform has no second vECU
        EXPECT_EQ(std::stod(rows[k][4]), -1.0) << k;
    }
    EXPECT_GT(most, 0.0);
    // load_period 0 (the default): never measured.
    for (const auto& row : run("0", "never"))
        if (row[0] != "time") {
            EXPECT_EQ(std::stod(row[1]), -1.0);
        }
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
    EXPECT_NE(r2.output.find("/nope.json' not found"), std::string::npos) << r2.output; // relative to the working directory
}

TEST(VpFmu, ARelativePlatformIsRelativeToTheFileThatNamesIt)
{
    // docs/paths.md: a platform named in the .ssd is found next to it whatever the working directory (here /); one
    // given with --param is relative to the working directory; a missing one names the path it was looked for at.
    adas::test_support::temp_dir d;
    std::filesystem::create_directories(d / "scen");
    std::filesystem::copy_file(adas::vp::test::firmware("wfi_idle"), d / "scen" / "idle.elf");
    adas::test::ssd_builder b;
    b.stop = 0.01;
    b.base_step = "0.002";
    b.component("vp", "vp");
    b.comps[0].strings = {{"platform", "idle.elf"}};
    const auto ssd = b.write(d, "scen/relative.ssd");
    const std::string out = " -q --out " + (d / "out").string();
    const auto ok = run_command("cd / && " + adas::test::cosim() + " run " + ssd.string() + out);
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    const auto from_cwd = run_command("cd " + (d / "scen").string() + " && " + adas::test::cosim() + " run " +
                                      ssd.string() + out + " --param vp.platform=idle.elf");
    EXPECT_EQ(from_cwd.exit_code, 0) << from_cwd.output;
    const auto not_in_cwd = run_command("cd / && " + adas::test::cosim() + " run " + ssd.string() + out +
                                        " --param vp.platform=idle.elf");
    EXPECT_EQ(not_in_cwd.exit_code, 1) << not_in_cwd.output;
    EXPECT_NE(not_in_cwd.output.find("platform '/idle.elf' not found"), std::string::npos) << not_in_cwd.output;

    b.comps[0].strings = {{"platform", "missing.elf"}};
    const auto missing = b.write(d, "scen/missing.ssd");
    const auto bad = run_command("cd / && " + adas::test::cosim() + " run " + missing.string() + out);
    EXPECT_EQ(bad.exit_code, 1) << bad.output;
    EXPECT_NE(bad.output.find("platform '" + (d / "scen" / "missing.elf").string() + "' not found"), std::string::npos)
        << bad.output;
}

namespace {

/// The 0x200 frames (RBS_LaneGeometry, one per 2 ms) of a candump log.
std::size_t lane_frames(const std::filesystem::path& log)
{
    std::size_t n = 0;
    for (const auto& l : read_trace(log)) n += l.id == 0x200;
    return n;
}

/// The files directly in `dir`, by name.
std::set<std::string> files_in(const std::filesystem::path& dir)
{
    std::set<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

} // namespace

// A plain run writes the VP's outputs into its --out (docs/vp-residual-bus.md "Outputs"): the CAN trace, vp_stats.json,
// the vECU's task trace and UART file under the platform file's names and the trace's names beside it; nothing where
// the platform file points. Runs into two folders keep their own files; an explicit can_trace still wins.
TEST(VpFmu, APlainRunWritesItsOutputsIntoItsFolder)
{
    adas::test_support::temp_dir d;
    std::filesystem::create_directories(d / "build");
    std::filesystem::create_directories(d / "platforms");
    const std::string names = R"({"tasks": [{"id": 0, "name": "Idle"}], "isrs": []})";
    std::ofstream(d / "build" / "os_cfg-names.json") << names;
    std::ofstream(d / "platforms" / "p.json") << R"({"vecus": [{"name": "lka", "firmware": ")"
                                              << adas::vp::test::firmware("wfi_idle").string()
                                              << R"(", "uart": "lka.uart.log", "trace_file": "../build/x_lka.trace.csv",
      "trace_names": "../build/os_cfg-names.json"}]})";
    adas::test::ssd_builder b;
    b.name = "vp_outputs";
    b.base_step = "0.002";
    b.component("clock", "clock").component("vp", "vp");
    b.connect("clock.time", "vp.lane_d_left");
    const auto ssd = b.write(d);
    const auto run = [&](const std::string& out, double stop, const std::string& extra = "") {
        const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " -q --out " + (d / out).string() +
                                   " --stop " + std::to_string(stop) + " --param vp.platform=" +
                                   (d / "platforms" / "p.json").string() + extra);
        EXPECT_EQ(r.exit_code, 0) << r.output;
    };
    const auto simulated = [&](const std::string& out) {
        std::ifstream f(d / out / "vp_stats.json");
        return nlohmann::json::parse(f)["simulated_s"].get<double>();
    };
    run("a", 0.02);
    run("b", 0.04, " --param vp.can_trace=" + (d / "explicit.log").string());
    run("c", 0.02, " --param vp.can_trace=none");

    EXPECT_EQ(files_in(d / "a"), (std::set<std::string>{"results.csv", "summary.json", "can0.log", "vp_stats.json",
                                                         "x_lka.trace.csv", "x_lka.names.json", "lka.uart.log"}));
    EXPECT_EQ(lane_frames(d / "a" / "can0.log"), 10u) << "0, 2, .., 18 ms";
    EXPECT_NEAR(simulated("a"), 0.02, 1e-12) << "run b, into another folder, left run a's files alone";
    EXPECT_EQ(adas::test::read_text(d / "a" / "x_lka.trace.csv").substr(0, 14), "time_ns,value\n");
    EXPECT_EQ(adas::test::read_text(d / "a" / "x_lka.names.json"), names);
    EXPECT_EQ(files_in(d / "build"), std::set<std::string>{"os_cfg-names.json"}) << "nothing where the platform points";
    EXPECT_EQ(files_in(d / "platforms"), std::set<std::string>{"p.json"});

    EXPECT_FALSE(std::filesystem::exists(d / "b" / "can0.log")) << "can_trace wins";
    EXPECT_EQ(lane_frames(d / "explicit.log"), 20u);
    EXPECT_NEAR(simulated("b"), 0.04, 1e-12);
    EXPECT_TRUE(std::filesystem::is_regular_file(d / "b" / "x_lka.trace.csv"));
    EXPECT_FALSE(std::filesystem::exists(d / "c" / "can0.log")) << "can_trace=none";
    EXPECT_TRUE(std::filesystem::is_regular_file(d / "c" / "vp_stats.json"));
}

// Files of the platform that would meet in the run's folder under one name are an error naming both.
TEST(VpFmu, TwoOutputsOfOneNameInTheRunFolderAreAnError)
{
    adas::test_support::temp_dir d;
    const auto fw = adas::vp::test::firmware("wfi_idle").string();
    std::ofstream(d / "p.json") << R"({"vecus": [
  {"name": "lka", "firmware": ")" << fw << R"(", "uart": "none", "trace_file": "lka/ecu.trace.csv"},
  {"name": "atc", "firmware": ")" << fw << R"(", "uart": "none", "trace_file": "atc/ecu.trace.csv"}]})";
    adas::test::ssd_builder b;
    b.stop = 0.01;
    b.base_step = "0.002";
    b.component("vp", "vp");
    const auto r = run_command(adas::test::cosim() + " run " + b.write(d).string() + " -q --out " +
                               (d / "out").string() + " --param vp.platform=" + (d / "p.json").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("vECU atc's trace_file and vECU lka's trace_file would both be " +
                            (d / "out" / "ecu.trace.csv").string() + " in the run's folder"),
              std::string::npos) << r.output;
}

namespace {

/// Runs clock → vp.lane_d_left with the echo firmware (LKA on ecu0, ATC on ecu1) for `stop` seconds; returns
/// results.csv's rows.
std::vector<std::vector<std::string>> run_echo(const adas::test_support::temp_dir& d, const std::string& tag,
                                               int threads, const std::string& strategy = "per-vecu-threads")
{
    const auto platform = d / ("echo_" + tag + ".json");
    std::ofstream(platform) << R"({"quantum": "1ms", "vecus": [
  {"name": "lka", "firmware": ")" << adas::vp::test::firmware("can_echo_lka").string() << R"(", "uart": "none"},
  {"name": "atc", "firmware": ")" << adas::vp::test::firmware("can_echo_atc").string() << R"(", "uart": "none"}]})";
    adas::test::ssd_builder b;
    b.name = "vp_echo";
    b.stop = 0.1;
    b.base_step = "0.002";
    b.component("clock", "clock").component("vp", "vp");
    b.connect("clock.time", "vp.lane_d_left");
    const auto ssd = b.write(d, "echo_" + tag + ".ssd");
    const auto out = d / ("out_" + tag);
    const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " -q --out " + out.string() +
                               " --param vp.platform=" + platform.string() + " --param vp.lane_d_right=0.75" +
                               " --param vp.lka_mode=2 --param vp.threads=" + std::to_string(threads) +
                               " --param vp.strategy=" + strategy + " --param vp.stats_file=" +
                               (d / ("stats_" + tag + ".json")).string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return read_csv(out / "results.csv");
}

std::size_t column(const std::vector<std::string>& head, const std::string& name)
{
    const auto it = std::find(head.begin(), head.end(), name);
    EXPECT_NE(it, head.end()) << name;
    return static_cast<std::size_t>(it - head.begin());
}

} // namespace

TEST(VpFmu, FirmwareAnswersTheResidualBusOneStepLater)
{
    adas::test_support::temp_dir d;
    const auto rows = run_echo(d, "t2", 2);
    ASSERT_EQ(rows.size(), 52u); // header, t = 0 .. 0.1 s
    const auto& head = rows[0];
    const auto t_col = column(head, "time"), steer = column(head, "vp.steer_adas"),
               active = column(head, "vp.adas_steer_active"), gear = column(head, "vp.gear_cmd");
    // Step [T, T+2ms], quantum 1 ms: the frame requested at T (lane_d_left = clock time T) is decided at T+1ms
    // and seen by the firmware then; its answer goes out in the next quantum and is an output at T+2ms. So the
    // output at t is the function of the input at t − 2 ms: steer_adas = 0.1 · ((t − 0.002) − 0.75).
    EXPECT_EQ(std::stod(rows[1][steer]), 0.0); // t = 0: nothing received yet
    EXPECT_EQ(rows[1][active], "0");
    for (std::size_t i = 2; i < rows.size(); ++i) {
        const double t = std::stod(rows[i][t_col]);
        const double input = t - 0.002;
        EXPECT_NEAR(std::stod(rows[i][steer]), 0.1 * (input - 0.75), 1e-9) << "t = " << t;
        EXPECT_EQ(rows[i][active], "1") << "t = " << t;
        EXPECT_EQ(rows[i][gear], "1") << "t = " << t; // lka_mode 2 − 1
    }
    std::ifstream sf(d / "stats_t2.json");
    const auto js = nlohmann::json::parse(sf);
    EXPECT_EQ(js["threads"], 2);
    // Requests at 0, 2, .., 98 ms (50), each answered by both vECUs within 2 ms: the last answers arrive at 100 ms.
    EXPECT_EQ(js["can"]["rbs"]["frames_sent"].get<std::uint64_t>(), 4u * 50u);
    EXPECT_EQ(js["can"]["rbs"]["frames_received"].get<std::uint64_t>(), 2u * 50u);
    EXPECT_EQ(js["can"]["rbs"]["overruns"], 0);
}

TEST(VpFmu, ResultsAreIdenticalForOneAndTwoThreads)
{
    adas::test_support::temp_dir d;
    const auto one = run_echo(d, "t1", 1, "single-thread");
    const auto two = run_echo(d, "t2", 2, "per-vecu-threads");
    ASSERT_GT(one.size(), 50u);
    EXPECT_EQ(one, two);
}

TEST(VpFmu, AnotherDbcWithTheSameSignalsMovesTheFrames)
{
    adas::test_support::temp_dir d;
    // adas.dbc with RBS_LaneGeometry at 0x300 instead of 0x200 (512 → 768).
    std::ifstream in(adas_dbc_path());
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (std::size_t p; (p = text.find(" 512 ")) != std::string::npos;) text.replace(p, 5, " 768 ");
    std::ofstream(d / "moved.dbc") << text;
    // And one that lacks a signal of the FMU.
    std::string missing = text;
    missing.erase(missing.find(" SG_ road_width"), missing.find('\n', missing.find(" SG_ road_width")) -
                                                      missing.find(" SG_ road_width") + 1);
    std::ofstream(d / "missing.dbc") << missing;

    adas::test::ssd_builder b;
    b.stop = 0.004;
    b.base_step = "0.002";
    b.component("vp", "vp");
    const std::string run = adas::test::cosim() + " run " + b.write(d).string() + " -q --out " + (d / "out").string() +
                            " --param vp.platform=" + adas::vp::test::firmware("wfi_idle").string();
    const auto trace = d / "moved.log";
    const auto r = run_command(run + " --param vp.dbc=" + (d / "moved.dbc").string() + " --param vp.can_trace=" + trace.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::set<std::uint32_t> ids;
    for (const auto& l : read_trace(trace)) ids.insert(l.id);
    EXPECT_EQ(ids, (std::set<std::uint32_t>{0x201, 0x210, 0x220, 0x300}));

    const auto bad = run_command(run + " --param vp.dbc=" + (d / "missing.dbc").string());
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.output.find("no signal 'road_width'"), std::string::npos) << bad.output;
}

TEST(VpFmu, ExampleScenarioRuns)
{
    // scenarios/examples/vp_echo.ssd with this build's FMUs (ADAS_FMU_PATH) and firmware (a copy of its platform
    // file pointing at ADAS_FIRMWARE_DIR).
    adas::test_support::temp_dir d;
    const auto src = std::filesystem::path(ADAS_TEST_SOURCE_DIR) / "scenarios/examples";
    std::ifstream in(src / "vp_echo.json");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "../../build/firmware/";
    for (std::size_t p; (p = text.find(from)) != std::string::npos;) text.replace(p, from.size(), std::string(ADAS_FIRMWARE_DIR) + "/");
    std::ofstream(d / "vp_echo.json") << text;
    const auto r = run_command("cd " + d.path().string() + " && ADAS_FMU_PATH=" + ADAS_TEST_FMU_DIR + " " +
                               adas::test::cosim() + " run " + (src / "vp_echo.ssd").string() +
                               " -q --stop 0.1 --out out --param vp.platform=vp_echo.json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rows = read_csv(d / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 52u);
    const auto steer = column(rows[0], "vp.steer_adas");
    EXPECT_NEAR(std::stod(rows.back()[steer]), 0.1 * (0.1 - 0.002 - 0.75), 1e-9);
}
