// driver.fmu through the real adas-cosim binary: the acceptance drive (record 20 s of the city with SUMO traffic,
// replay it, whole results.csv byte for byte), replay as a scenario swap (another vehicle behind the same recorded
// driver), and every replay error: another step, a log that ends early, corrupt and truncated rows, another format
// version, another start time, no or two driver components, missing parameters, a bad manoeuvre file. Route mode:
// its parameters, its errors at initialisation, and a 1.56 km route through the city with the ODE vehicle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/driver/driver_model.h"
#include "support/process.h"
#include "support/results_csv.h"
#include "support/temp_dir.h"

namespace {

using adas::test::cosim;
using adas::test::run_command;
using adas::test_support::temp_dir;

std::string fmu(const std::string& name) { return std::string(ADAS_TEST_FMU_DIR) + "/" + name + ".fmu"; }

std::string slurp(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

void spit(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// A system of driver components alone (their inputs keep their start values), base step 10 ms (or 2 ms with the
/// driver stepping every 5 base steps).
std::filesystem::path driver_only(const temp_dir& dir, double start = 0.0, int drivers = 1, bool multirate = false)
{
    std::string s = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="driver_only"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  xmlns:adas="http://adas-cosim.org/SSP/1">
  <ssd:System name="driver_only">
    <ssd:Elements>
)";
    for (int k = 0; k < drivers; ++k)
        s += "      <ssd:Component name=\"driver" + std::string(k ? std::to_string(k) : "") + "\" source=\"" + fmu("driver") +
             "\">" + (multirate ? "<ssd:Annotations><ssc:Annotation type=\"org.adas-cosim.component\"><adas:Component "
                                   "stepMultiple=\"5\"/></ssc:Annotation></ssd:Annotations>" : "") + "</ssd:Component>\n";
    s += "    </ssd:Elements>\n  </ssd:System>\n  <ssd:DefaultExperiment startTime=\"" + std::to_string(start) +
         "\" stopTime=\"" + std::to_string(start + 1.0) + "\">\n    <ssd:Annotations><ssc:Annotation type=\"org.adas-cosim.master\">"
         "<adas:Master baseStep=\"" + (multirate ? "2ms" : "10ms") + "\"/></ssc:Annotation></ssd:Annotations>\n  </ssd:DefaultExperiment>\n"
         "</ssd:SystemStructureDescription>\n";
    const auto path = dir / (drivers > 1 ? "drivers.ssd" : multirate ? "multirate.ssd" : "driver_only.ssd");
    spit(path, s);
    return path;
}

/// adas-cosim run SSD ARGS --out DIR/OUT -q
adas::test::command_result run(const std::filesystem::path& ssd, const temp_dir& dir, const std::string& out,
                               const std::string& args)
{
    return run_command(cosim() + " run " + ssd.string() + " --out " + (dir / out).string() + " -q " + args);
}

/// Records one second of the driver alone into DIR/drive.log; returns the log's text.
std::string record_driver_only(const temp_dir& dir)
{
    const auto r = run(driver_only(dir), dir, "rec", "--record-drive " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return slurp(dir / "drive.log");
}

/// The lines of `text`.
std::vector<std::string> lines(const std::string& text)
{
    std::vector<std::string> v;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
}

/// The columns of a results.csv by name (the values as text).
std::map<std::string, std::vector<std::string>> columns(const std::filesystem::path& csv)
{
    const auto rows = lines(slurp(csv));
    std::map<std::string, std::vector<std::string>> out;
    std::vector<std::string> names;
    std::istringstream h(rows.at(0));
    for (std::string n; std::getline(h, n, ',');) names.push_back(n);
    for (std::size_t k = 1; k < rows.size(); ++k) {
        std::istringstream r(rows[k]);
        std::size_t c = 0;
        for (std::string v; std::getline(r, v, ',') && c < names.size(); ++c) out[names[c]].push_back(v);
    }
    return out;
}

} // namespace

TEST(DriverFmu, InspectListsTheContractVariables)
{
    const auto r = run_command(cosim() + " inspect " + fmu("driver"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* v : {"speed ", "speed_limit", "leader_gap", "leader_speed", "tls_state", "tls_dist", "lane_d_left",
                          "lane_d_right", "throttle", "brake", "steer_driver", "lka_mode", "lane_select", "gear_cmd",
                          "mode", "drive_log", "manoeuvres", "seed", "reaction_delay", "drift_amplitude", "noise_std"})
        EXPECT_NE(r.output.find(v), std::string::npos) << v;
}

TEST(DriverFmu, ParameterStartsAreTheModelDefaults)
{
    const auto r = run_command(cosim() + " inspect " + fmu("driver"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::map<std::string, std::string> start; // name → start column
    for (const auto& l : lines(r.output)) {
        std::istringstream in(l);
        std::vector<std::string> w;
        for (std::string t; in >> t;) w.push_back(t);
        if (w.size() > 6 && w[3] == "parameter") start[w[0]] = w[6];
    }
    const adas::driver::driver_params d;
    const std::map<std::string, double> want = {
        {"speed_factor", d.speed_factor}, {"default_speed", d.default_speed}, {"time_headway", d.time_headway},
        {"min_gap", d.min_gap}, {"max_accel", d.max_accel}, {"comfort_decel", d.comfort_decel},
        {"accel_exponent", d.accel_exponent}, {"stop_margin", d.stop_margin}, {"throttle_accel", d.throttle_accel},
        {"route_end_margin", d.route_end_margin},
        {"brake_decel", d.brake_decel}, {"speed_kp", d.speed_kp}, {"wheelbase", d.wheelbase}, {"preview", d.preview},
        {"steer_gain", d.steer_gain}, {"heading_gain", d.heading_gain}, {"max_steer", d.max_steer},
        {"lane_width_default", d.lane_width}, {"reaction_delay", d.reaction_delay},
        {"drift_amplitude", d.drift_amplitude}, {"drift_period", d.drift_period}, {"noise_std", d.noise_std},
        {"noise_time", d.noise_time}, {"shift_up_rpm", d.shift_up_rpm}, {"shift_down_rpm", d.shift_down_rpm},
        {"min_gear_time", d.min_gear_time}, {"seed", static_cast<double>(d.seed)},
        {"max_gear", static_cast<double>(d.max_gear)}, {"lka_mode_default", static_cast<double>(d.lka_mode)}};
    for (const auto& [name, value] : want) {
        ASSERT_TRUE(start.count(name)) << name << " is not a parameter of driver.fmu";
        EXPECT_DOUBLE_EQ(std::stod(start[name]), value) << name;
    }
    EXPECT_EQ(start["auto_shift"], d.auto_shift ? "true" : "false");
}

TEST(DriverFmu, RecordWritesTheHeaderAndOneRowPerStep)
{
    temp_dir dir;
    const auto log = lines(record_driver_only(dir));
    ASSERT_EQ(log.size(), 6u + 101u); // header, t = 0 and 100 steps of 10 ms
    EXPECT_EQ(log[0], "# adas-drive-log 1");
    EXPECT_EQ(log[1], "# step_ns 10000000");
    EXPECT_EQ(log[2], "# scenario driver_only");
    EXPECT_EQ(log[3], "# seed 42");
    EXPECT_EQ(log[4].rfind("# fmu driver ", 0), 0u);
    EXPECT_EQ(log[6], "0 0 0 0 1 0 0");
    EXPECT_EQ(log.back().rfind("1000000000 ", 0), 0u);
    // standing with the road free: it pulls away (throttle, first gear)
    EXPECT_NE(log[7].find(" 1 0 1"), std::string::npos) << log[7];
}

TEST(DriverFmu, ExternalSourceIsPassedOnRecordedAndReplayed)
{
    // source = external: the outputs are the ext_* inputs (here a clock: throttle = 0.1 t, steer = −0.01 t), recorded
    // like the model's and replayed without the clock's influence.
    temp_dir dir;
    const std::string ssd = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="external"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  xmlns:adas="http://adas-cosim.org/SSP/1">
  <ssd:System name="external">
    <ssd:Elements>
      <ssd:Component name="clock" source=")" + fmu("clock") + R"("/>
      <ssd:Component name="driver" source=")" + fmu("driver") + R"(">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p">
          <ssv:Parameters><ssv:Parameter name="source"><ssv:String value="external"/></ssv:Parameter></ssv:Parameters>
        </ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="clock" startConnector="time" endElement="driver" endConnector="ext_throttle">
        <ssc:LinearTransformation factor="0.1" offset="0"/></ssd:Connection>
      <ssd:Connection startElement="clock" startConnector="time" endElement="driver" endConnector="ext_steer">
        <ssc:LinearTransformation factor="-0.01" offset="0"/></ssd:Connection>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="1">
    <ssd:Annotations><ssc:Annotation type="org.adas-cosim.master"><adas:Master baseStep="10ms"/></ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
)";
    spit(dir / "external.ssd", ssd);
    auto r = run(dir / "external.ssd", dir, "rec", "--record-drive " + (dir / "ext.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rec = columns(dir / "rec" / "results.csv");
    ASSERT_EQ(rec.at("driver.throttle").size(), 101u);
    for (std::size_t k = 1; k < 101; ++k) {
        // what the driver saw of the clock at the start of its step is its output at the end (Jacobi)
        EXPECT_DOUBLE_EQ(std::stod(rec.at("driver.throttle")[k]), 0.1 * std::stod(rec.at("clock.time")[k - 1])) << k;
        EXPECT_DOUBLE_EQ(std::stod(rec.at("driver.steer_driver")[k]), -0.01 * std::stod(rec.at("clock.time")[k - 1])) << k;
    }
    r = run(dir / "external.ssd", dir, "rep", "--replay " + (dir / "ext.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(slurp(dir / "rec" / "results.csv") == slurp(dir / "rep" / "results.csv"));
}

TEST(DriverFmu, AStopBetweenDriverStepsRecordsWholeStepsOnly)
{
    // The driver steps every 10 ms on a 2 ms base step; a stop at 1.004 s ends between its steps. It declares no
    // variable step size, so the master skips its last, partial step: the log holds whole steps only and replays.
    temp_dir dir;
    const auto ssd = driver_only(dir, 0.0, 1, true);
    auto r = run(ssd, dir, "rec", "--stop 1.004 --record-drive " + (dir / "drive.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto log = lines(slurp(dir / "drive.log"));
    ASSERT_EQ(log.size(), 6u + 101u);
    EXPECT_EQ(log.back().rfind("1000000000 ", 0), 0u);
    r = run(ssd, dir, "rep", "--stop 1.004 --replay " + (dir / "drive.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(slurp(dir / "rec" / "results.csv") == slurp(dir / "rep" / "results.csv"));
}

TEST(DriverFmu, AnUnwritableLogFailsBeforeTheFirstStep)
{
    temp_dir dir;
    const auto r = run(driver_only(dir), dir, "rec", "--record-drive " + (dir / "no" / "dir" / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot create drive log"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("at t=0 s"), std::string::npos) << r.output; // during initialisation
}

TEST(DriverFmu, ReplayWithAnotherStepIsAnError)
{
    temp_dir dir;
    record_driver_only(dir);
    const auto r = run(driver_only(dir), dir, "rep", "--step 5ms --replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("recorded with a step of 10000000 ns, but the driver is stepped with 5000000 ns"),
              std::string::npos)
        << r.output;
}

TEST(DriverFmu, LogEndingBeforeTheStopIsAnError)
{
    temp_dir dir;
    record_driver_only(dir);
    const auto r = run(driver_only(dir), dir, "rep", "--stop 2 --replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("the drive log ends at 1 s (row 100), before this step to 1.01 s"), std::string::npos) << r.output;
}

TEST(DriverFmu, CorruptRowIsAnErrorNamingIt)
{
    temp_dir dir;
    auto log = lines(record_driver_only(dir));
    const std::size_t row = 50, line = 6 + row; // 0-based line index of row 50
    log[line] = log[line].substr(0, log[line].find(' ')) + " abc" + log[line].substr(log[line].find(' ', log[line].find(' ') + 1));
    std::string text;
    for (const auto& l : log) text += l + "\n";
    spit(dir / "drive.log", text);
    const auto r = run(driver_only(dir), dir, "rep", "--replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("drive.log:57: row 50: throttle 'abc' is not a finite number"), std::string::npos) << r.output;
}

TEST(DriverFmu, BinaryByteInTheLogIsShownEscapedAndTheSummaryIsWritten)
{
    // A 0xFF byte (not UTF-8) in a row: the error quotes it as \xFF, and summary.json, which carries the error
    // as JSON text, is still written (it was left at 0 bytes when the JSON writer refused the raw byte).
    temp_dir dir;
    auto log = lines(record_driver_only(dir));
    const std::size_t line = 6 + 40; // row 40
    log[line].replace(log[line].find(' ') + 1, 1, "\xFF");
    std::string text;
    for (const auto& l : log) text += l + "\n";
    spit(dir / "drive.log", text);
    const auto r = run(driver_only(dir), dir, "rep", "--replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("drive.log:47: row 40: throttle '\\xFF"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("json.exception"), std::string::npos) << r.output;
    const auto summary = nlohmann::json::parse(slurp(dir / "rep" / "summary.json"));
    EXPECT_EQ(summary["status"], "error");
    EXPECT_NE(summary["error"].get<std::string>().find("row 40: throttle '\\xFF"), std::string::npos) << summary.dump();
}

TEST(DriverFmu, TruncatedLogStopsTheReplayNamingTheRow)
{
    temp_dir dir;
    std::string text = record_driver_only(dir);
    // cut inside row 60 (line 67): as if the recording had been killed while writing it
    std::size_t pos = 0;
    for (int k = 0; k < 66; ++k) pos = text.find('\n', pos) + 1;
    text.resize(pos + 12);
    spit(dir / "drive.log", text);
    const auto r = run(driver_only(dir), dir, "rep", "--replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("drive.log:67: row 60: the last row has no newline: the log is truncated"), std::string::npos)
        << r.output;
    EXPECT_TRUE(std::filesystem::exists(dir / "rep" / "summary.json"));
}

TEST(DriverFmu, WrongFormatVersionIsAnError)
{
    temp_dir dir;
    std::string text = record_driver_only(dir);
    text.replace(0, std::string("# adas-drive-log 1").size(), "# adas-drive-log 9");
    spit(dir / "drive.log", text);
    const auto r = run(driver_only(dir), dir, "rep", "--replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("drive.log:1: drive log format version 9 is not supported"), std::string::npos) << r.output;
}

TEST(DriverFmu, AnotherStartTimeIsAnError)
{
    temp_dir dir;
    record_driver_only(dir);
    const auto r = run(driver_only(dir, 0.5), dir, "rep", "--replay " + (dir / "drive.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("row 0: the drive log starts at 0 s but this run starts at 0.5 s"), std::string::npos) << r.output;
}

TEST(DriverFmu, ReplayNeedsExactlyOneDriverComponent)
{
    temp_dir dir;
    const std::string chain = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/examples/chain.ssd";
    spit(dir / "x.log", "");
    auto r = run(chain, dir, "a", "--replay " + (dir / "x.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("no component is a driver with drive record/replay"), std::string::npos) << r.output;
    r = run(driver_only(dir, 0.0, 2), dir, "b", "--replay " + (dir / "x.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("several components can record or replay a drive (driver, driver1)"), std::string::npos) << r.output;
    r = run(driver_only(dir), dir, "c", "--replay " + (dir / "x.log").string() + " --record-drive " + (dir / "y.log").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("--replay and --record-drive exclude each other"), std::string::npos) << r.output;
}

// A plain run records its drive into its folder (docs/master.md "Outputs"), so every run can be replayed; a mode
// or log the user chose is left alone.
TEST(DriverFmu, APlainRunRecordsTheDriveIntoItsFolder)
{
    temp_dir dir;
    auto r = run(driver_only(dir), dir, "plain", "");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto log = slurp(dir / "plain" / "drive.log");
    ASSERT_FALSE(log.empty());
    EXPECT_EQ(lines(log).at(0), "# adas-drive-log 1");
    EXPECT_NE(log.find("# scenario driver_only"), std::string::npos) << log;
    r = run(driver_only(dir), dir, "rep", "--replay " + (dir / "plain" / "drive.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(slurp(dir / "rep" / "results.csv"), slurp(dir / "plain" / "results.csv"));
    EXPECT_FALSE(std::filesystem::exists(dir / "rep" / "drive.log")) << "a replay writes no log";

    r = run(driver_only(dir), dir, "model", "--param driver.mode=model");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "model" / "drive.log")) << "--param driver.mode=model: no recording";
    r = run(driver_only(dir), dir, "own", "--param driver.drive_log=" + (dir / "own.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "own" / "drive.log"));
    r = run(driver_only(dir), dir, "rec", "--record-drive " + (dir / "rec.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "rec" / "drive.log"));
    EXPECT_EQ(slurp(dir / "rec.log"), log) << "the same drive, recorded where it was asked for";
    // Two drivers: which one is "the" drive is the user's choice, so none is recorded, and the run is no error.
    r = run(driver_only(dir, 0.0, 2), dir, "two", "");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "two" / "drive.log"));
}

TEST(DriverFmu, RecordWithoutALogAndABadManoeuvreFileAreErrors)
{
    temp_dir dir;
    auto r = run(driver_only(dir), dir, "a", "--param driver.mode=record");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("mode record needs the parameter drive_log"), std::string::npos) << r.output;
    r = run(driver_only(dir), dir, "b", "--param driver.mode=drive");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("parameter mode is 'drive': use model, record or replay"), std::string::npos) << r.output;
    spit(dir / "m.txt", "t=1 lka_mode 2\nt=2 wave\n");
    r = run(driver_only(dir), dir, "c", "--param driver.manoeuvres=" + (dir / "m.txt").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("m.txt:2: unknown action 'wave'"), std::string::npos) << r.output;
}

TEST(DriverFmu, AFailedInitialisationShowsItsCauseFirstAndNoTerminateComplaint)
{
    // driver1's bad manoeuvre file fails the initialisation while driver is in initialisation mode: driver must
    // only be freed (fmi2Terminate is illegal there and the driver would log "not allowed in this state").
    temp_dir dir;
    spit(dir / "m.txt", "t=1 lka_mode 2\nt=2 wave\n");
    const auto r = run(driver_only(dir, 0.0, 2), dir, "o", "--param driver1.manoeuvres=" + (dir / "m.txt").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_EQ(r.output.find("not allowed in this state"), std::string::npos) << r.output;
    const auto first_error = r.output.find("rror");
    ASSERT_NE(first_error, std::string::npos) << r.output;
    EXPECT_NE(r.output.substr(first_error, r.output.find('\n', first_error) - first_error).find("m.txt:2: unknown action 'wave'"),
              std::string::npos)
        << r.output;
}

TEST(DriverFmu, RouteModeParametersStartAtTheModelDefaults)
{
    const auto r = run_command(cosim() + " inspect " + fmu("driver"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::map<std::string, std::vector<std::string>> vars; // name → words of its line
    for (const auto& l : lines(r.output)) {
        std::istringstream in(l);
        std::vector<std::string> w;
        for (std::string t; in >> t;) w.push_back(t);
        if (!w.empty()) vars[w[0]] = w;
    }
    const adas::driver::driver_params d;
    const std::map<std::string, double> want = {
        {"front_axle_offset", d.front_axle_offset}, {"max_lateral_accel", d.max_lateral_accel},
        {"look_ahead_base", d.look_ahead_base}, {"look_ahead_time", d.look_ahead_time},
        {"look_ahead_min", d.look_ahead_min}, {"look_ahead_max", d.look_ahead_max},
        {"lane_change_time", d.lane_change_time}, {"lane_change_min_length", d.lane_change_min_length},
        {"lane_change_margin", d.lane_change_margin}, {"lka_off_before_turn", d.lka_off_before_turn},
        {"lka_on_after", d.lka_on_after}};
    for (const auto& [name, value] : want) {
        ASSERT_TRUE(vars.count(name) && vars[name].size() > 6 && vars[name][3] == "parameter") << name;
        EXPECT_DOUBLE_EQ(std::stod(vars[name][6]), value) << name;
    }
    EXPECT_EQ(vars["vclass"].at(6), d.vclass);
    for (const char* s : {"net", "route", "vclass"}) EXPECT_EQ(vars[s].at(2), "String") << s;
    for (const char* in : {"x", "y", "yield_dist"}) EXPECT_EQ(vars[in].at(3), "input") << in;
    EXPECT_EQ(vars["yield_dist"].at(6), "-1.0");
    for (const char* l : {"path_offset", "route_length", "route_progress", "route_done", "lane_changing", "turns_done",
                          "curve_speed"})
        EXPECT_EQ(vars[l].at(3), "local") << l;
    // appended: the value references of the variables before route mode kept theirs
    EXPECT_EQ(vars["route_end_margin"].at(1), "48");
    EXPECT_EQ(vars["x"].at(1), "49");
    EXPECT_EQ(vars["stopping_for_route_end"].at(1), "5");
}

TEST(DriverFmu, AMissingNetFailsTheInitialisationNamingTheFile)
{
    temp_dir dir;
    const auto r = run(driver_only(dir), dir, "a", "--param driver.net=" + (dir / "nowhere.net.xml").string() +
                                                       " --param 'driver.route=a b'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("driver parameter net: " + (dir / "nowhere.net.xml").string() + ": cannot open the SUMO network"),
              std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fmi2EnterInitializationMode failed at t=0 s"), std::string::npos) << r.output;
}

#ifdef ADAS_DRIVER_TEST_CITY
namespace {

const std::string city = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/city_driver.ssd";

/// Records `seconds` of the city drive with a manoeuvre script into DIR/city.log and DIR/rec/results.csv.
void record_city(const temp_dir& dir, int seconds)
{
    spit(dir / "city.man", "t=5 lka_mode 2\nt=12 throttle 0.5 1\n");
    const auto r = run(city, dir, "rec", "--stop " + std::to_string(seconds) + " --record-drive " + (dir / "city.log").string() +
                                             " --param driver.manoeuvres=" + (dir / "city.man").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
}

} // namespace

TEST(CityDrive, RecordedDriveWithTrafficReplaysBitIdentically)
{
    temp_dir dir;
    record_city(dir, 20);
    const auto log = lines(slurp(dir / "city.log"));
    ASSERT_EQ(log.size(), 6u + 2001u); // 20 s of 10 ms driver steps, and t = 0
    EXPECT_EQ(log[2], "# scenario city_driver");
    const auto r = run(city, dir, "rep", "--stop 20 --replay " + (dir / "city.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string a = slurp(dir / "rec" / "results.csv"), b = slurp(dir / "rep" / "results.csv");
    EXPECT_GT(a.size(), 100000u);
    EXPECT_TRUE(a == b) << "record and replay results.csv differ";
    // and it was a drive: moving off, traffic around, the scripted LKA mode change
    auto c = columns(dir / "rec" / "results.csv");
    ASSERT_EQ(c["time"].size(), 10001u);
    EXPECT_GT(std::stod(c["vehicle.speed"].back()), 5.0);
    EXPECT_GT(std::stoi(c["traffic.vehicles"].back()), 0);
    EXPECT_EQ(c["driver.lka_mode"][2000], "1"); // 4 s
    EXPECT_EQ(c["driver.lka_mode"][3000], "2"); // 6 s
    EXPECT_EQ(c["driver.throttle"][6250], "0.5"); // 12.5 s: the pulse
    for (const auto& d : c["vehicle.lane_d_left"]) EXPECT_NE(d, "-1"); // in lane all the way (no junction yet)
}

TEST(CityDrive, ReplayKeepsTheDriverWhateverElseChanges)
{
    // The scenario swap of replay: the same recorded driver in front of another vehicle (the truck) gives the
    // same driver outputs, step by step, while the vehicle's response differs. Replaying under another system
    // configuration (SCA vs SCD) is the same swap.
    temp_dir dir;
    record_city(dir, 10);
    const auto r = run(city, dir, "truck", "--stop 10 --replay " + (dir / "city.log").string() + " --param vehicle.vehicle=truck");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto a = columns(dir / "rec" / "results.csv"), b = columns(dir / "truck" / "results.csv");
    for (const char* out : {"driver.throttle", "driver.brake", "driver.steer_driver", "driver.lka_mode", "driver.lane_select"})
        EXPECT_TRUE(a[out] == b[out]) << out;
    EXPECT_FALSE(a["vehicle.speed"] == b["vehicle.speed"]);
}

namespace {

/// The route of RouteDrive: east on the 50 km/h street n3_5 … n7_5, right onto the arterial (landing in its right
/// lane), a change to the left lane for the left turn at n7_3, a change back to the right lane for the right turn
/// at n8_3 into the local street n8_3-n8_2: 1.56 km, 3 turns, 2 lane changes; no traffic, so no lights.
const std::string city_route = "n3_5-n4_5 n4_5-n5_5 n5_5-n6_5 n6_5-n7_5 n7_5-n7_4 n7_4-n7_3 n7_3-n8_3 n8_3-n8_2";

/// The ODE car on the route's first edge and the driver in route mode, driver-only (no traffic); the driver's
/// measuring point is the car's front axle (its camera, 1.05 m ahead of the centre of gravity).
std::filesystem::path city_route_system(const temp_dir& dir, const std::string& route = city_route)
{
    const std::string net = ADAS_DRIVER_TEST_CITY_NET;
    std::string s = R"(<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="city_route"
  xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"
  xmlns:adas="http://adas-cosim.org/SSP/1">
  <ssd:System name="city_route">
    <ssd:Elements>
      <ssd:Component name="vehicle" source=")" + fmu("vehicle") + R"(">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="v"><ssv:Parameters>
          <ssv:Parameter name="vehicle"><ssv:String value="car"/></ssv:Parameter>
          <ssv:Parameter name="net"><ssv:String value=")" + net + R"("/></ssv:Parameter>
          <ssv:Parameter name="start_edge"><ssv:String value="n3_5-n4_5"/></ssv:Parameter>
          <ssv:Parameter name="start_pos"><ssv:Real value="10"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="driver" source=")" + fmu("driver") + R"(">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="d"><ssv:Parameters>
          <ssv:Parameter name="net"><ssv:String value=")" + net + R"("/></ssv:Parameter>
          <ssv:Parameter name="route"><ssv:String value=")" + route + R"("/></ssv:Parameter>
          <ssv:Parameter name="front_axle_offset"><ssv:Real value="1.05"/></ssv:Parameter>
        </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
        <ssd:Annotations><ssc:Annotation type="org.adas-cosim.component"><adas:Component stepMultiple="5"/></ssc:Annotation></ssd:Annotations>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
)";
    for (const char* v : {"x", "y", "yaw", "speed", "engine_rpm", "gear", "clutch_released", "lane_d_left", "lane_d_right", "lane_width"})
        s += std::string("      <ssd:Connection startElement=\"vehicle\" startConnector=\"") + v +
             "\" endElement=\"driver\" endConnector=\"" + v + "\"/>\n";
    for (const char* d : {"throttle", "brake", "steer_driver", "gear_cmd"})
        s += std::string("      <ssd:Connection startElement=\"driver\" startConnector=\"") + d +
             "\" endElement=\"vehicle\" endConnector=\"" + d + "\"/>\n";
    s += R"(    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="160">
    <ssd:Annotations><ssc:Annotation type="org.adas-cosim.master"><adas:Master baseStep="2ms"/></ssc:Annotation></ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
)";
    const auto path = dir / "city_route.ssd";
    spit(path, s);
    return path;
}

const std::string route_columns = "--decimate 5 --record 'driver.*' --record 'vehicle.on_road' --record 'vehicle.speed' "
                                  "--record 'vehicle.x' --record 'vehicle.y' --record 'vehicle.yaw'";

} // namespace

TEST(RouteDrive, TheOdeCarDrivesACityRouteWithThreeTurnsToItsEnd)
{
    // Driver only: the driver knows the end of the route from its path (no traffic, no route_left).
    temp_dir dir;
    const auto r = run(city_route_system(dir), dir, "rec", route_columns);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto c = adas::test::read_columns(dir / "rec" / "results.csv");
    const auto& t = c["time"];
    ASSERT_GT(t.size(), 15000u);
    EXPECT_GE(c["driver.route_length"].back(), 1000.0);
    EXPECT_EQ(c["driver.turns_done"].back(), 3.0);
    ASSERT_EQ(c["driver.route_done"].back(), 1.0) << "not at the end after 160 s: progress " << c["driver.route_progress"].back()
                                                  << " of " << c["driver.route_length"].back() << " m";
    EXPECT_NEAR(c["driver.route_length"].back() - c["driver.route_progress"].back(), 5.0, 2.0); // route_end_margin
    EXPECT_LT(std::abs(c["vehicle.speed"].back()), 0.05);
    double max_off = 0, sum2 = 0;
    std::size_t n = 0, done_at = t.size();
    for (std::size_t k = 0; k < t.size(); ++k) {
        ASSERT_EQ(c["vehicle.on_road"][k], 1.0) << "off the road at " << t[k] << " s";
        if (done_at == t.size() && c["driver.route_done"][k] == 1.0) done_at = k;
        if (k >= done_at) continue; // the drive; then it stands
        max_off = std::max(max_off, std::abs(c["driver.path_offset"][k]));
        sum2 += c["driver.path_offset"][k] * c["driver.path_offset"][k];
        ++n;
    }
    const double rms = std::sqrt(sum2 / static_cast<double>(n));
    std::printf("[ figures  ] city route with the ODE car: %.2f km in %.1f s, offset RMS %.3f m, max %.3f m\n",
                c["driver.route_length"].back() / 1000, t[done_at], rms, max_off);
    EXPECT_LE(rms, 0.25);
    EXPECT_LE(max_off, 0.5);
    // two lane changes, the LKA handed over and back
    int changes = 0, lka_off = 0;
    for (std::size_t k = 1; k < t.size(); ++k) {
        changes += c["driver.lane_changing"][k] == 1.0 && c["driver.lane_changing"][k - 1] == 0.0;
        lka_off += c["driver.lka_mode"][k] == 0.0 && c["driver.lka_mode"][k - 1] == 1.0;
    }
    EXPECT_EQ(changes, 2);
    EXPECT_GE(lka_off, 3); // junction turns, lane changes
    EXPECT_EQ(c["driver.lka_mode"].back(), 1.0);
    // it drove the city's 50 km/h and slowed for the turns
    EXPECT_GT(*std::max_element(c["vehicle.speed"].begin(), c["vehicle.speed"].end()), 13.0);
}

TEST(RouteDrive, ARouteDriveReplaysFromItsDriveLog)
{
    // The drive log format is unchanged by route mode: the recorded drive replays, and the vehicle moves exactly as
    // in the recording (the route locals are 0 in replay like the other locals).
    temp_dir dir;
    auto r = run(city_route_system(dir), dir, "rec", "--stop 30 " + route_columns + " --record-drive " + (dir / "route.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    r = run(city_route_system(dir), dir, "rep", "--stop 30 " + route_columns + " --replay " + (dir / "route.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto a = columns(dir / "rec" / "results.csv"), b = columns(dir / "rep" / "results.csv");
    for (const char* v : {"vehicle.x", "vehicle.y", "vehicle.yaw", "vehicle.speed", "driver.steer_driver", "driver.lka_mode"})
        EXPECT_TRUE(a[v] == b[v]) << v;
    EXPECT_NE(a["driver.route_progress"].back(), "0");
    EXPECT_EQ(b["driver.route_progress"].back(), "0");
}

TEST(RouteDrive, AnUnknownEdgeOrABrokenRouteFailsTheInitialisation)
{
    temp_dir dir;
    auto r = run(city_route_system(dir, "n3_5-n4_5 bogus"), dir, "a", "");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("driver parameter route: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("the route's edge 'bogus' is not an edge of the network"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fmi2EnterInitializationMode failed at t=0 s"), std::string::npos) << r.output;
    r = run(city_route_system(dir, "n3_5-n4_5 n8_3-n8_2"), dir, "b", "");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("from edge 'n3_5-n4_5' to 'n8_3-n8_2'"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("n4_5-n5_5"), std::string::npos) << r.output; // where it does lead
}

#endif
