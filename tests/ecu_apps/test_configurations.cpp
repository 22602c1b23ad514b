// The ADAS functions driving the ODE car on the country road through adas-cosim, once per system configuration
// (docs/adas-apps.md "Tests"): the same 15 s drive, starting 0.8 m right of the lane centre and 0.03 rad off the
// road direction, must show LKA bringing the car back into the lane centre (|lateral offset| < 0.5 m once settled)
// and ATC reaching at least 4th gear with legal shifts only (one gear at a time, at least atc_min_gear_time apart,
// never back to neutral). MilAndVpAgree compares the model-in-the-loop run with the bare-metal VP runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/results_csv.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using adas::test_support::temp_dir;

/// The ADAS component of a configuration: the native FMU "adas" (MiL) or "vp".
std::string adas_component(const std::string& name)
{
    return name.size() > 5 && name.substr(name.size() - 5) == "_adas" ? "adas" : "vp";
}

/// For a vp configuration (<net>_<sc>): a copy of ecu_apps/sc/<sc>/platform.json in `dir` with the firmware paths
/// pointing at this build's firmware and the OSEK task traces (SCB, SCD) in `dir`; returns the --param that
/// selects it.
std::string platform_param(const std::string& name, const temp_dir& dir)
{
    if (adas_component(name) != "vp") return "";
    const auto sc = name.substr(name.rfind('_') + 1);
    const auto copy = adas::test::platform_for_build(sc, dir.path(), ADAS_TEST_SOURCE_DIR, ADAS_TEST_FIRMWARE_DIR);
    EXPECT_FALSE(copy.empty()) << "no platform file for " << sc;
    return " --param vp.platform=" + copy.string();
}

/// Runs scenarios/<name>.ssd for `seconds` (15) with the start offset (and `extra` options); returns the result columns.
std::map<std::string, std::vector<double>> drive(const std::string& name, const temp_dir& dir, int seconds = 15,
                                                 const std::string& extra = "")
{
    const auto ssd = adas::test::scenario_for_build(fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / (name + ".ssd"),
                                                    dir.path(), ADAS_TEST_FMU_DIR);
    const auto out = dir.path() / ("out_" + name);
    const auto r = adas::test::run_command(
        adas::test::cosim() + " run " + ssd.string() + " --stop " + std::to_string(seconds) + " -q --out " + out.string() +
        " --param vehicle.start_edge= --param vehicle.start_x=20 --param vehicle.start_y=-2.55"
        " --param vehicle.start_yaw=0.03" + platform_param(name, dir) + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return adas::test::read_columns(out / "results.csv");
}

/// The gear command's changes: (time, new gear).
std::vector<std::pair<double, double>> gear_changes(const std::vector<double>& t, const std::vector<double>& cmd)
{
    std::vector<std::pair<double, double>> c;
    for (std::size_t i = 1; i < t.size() && i < cmd.size(); ++i)
        if (cmd[i] != cmd[i - 1]) c.emplace_back(t[i], cmd[i]);
    return c;
}

class Configuration : public testing::TestWithParam<std::string> {};

TEST_P(Configuration, KeepsTheLaneAndShiftsUpLegally)
{
    temp_dir dir;
    auto csv = drive(GetParam(), dir);
    const auto& t = csv["time"];
    ASSERT_GT(t.size(), 7000u) << "15 s at 2 ms";
    const auto& dl = csv["vehicle.lane_d_left"];
    const auto& dr = csv["vehicle.lane_d_right"];
    ASSERT_EQ(dl.size(), t.size());
    // Settling: the start offset must be gone after 6 s (LKA's closed loop at 0..15 m/s takes ~5 s on this car).
    double worst = 0, first = std::fabs((dl[0] - dr[0]) / 2);
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < 6.0) continue;
        ASSERT_GE(dl[i], 0) << "left line lost at t = " << t[i];
        ASSERT_GE(dr[i], 0) << "right line lost at t = " << t[i];
        worst = std::max(worst, std::fabs((dl[i] - dr[i]) / 2));
    }
    EXPECT_NEAR(first, 0.8, 0.1) << "the drive starts off-centre";
    EXPECT_LT(worst, 0.5) << "lateral offset after settling";

    // Gears: the command sequence is legal and the vehicle follows it to at least 4th.
    const auto& cmd = csv[adas_component(GetParam()) + ".gear_cmd"];
    const auto& gear = csv["vehicle.gear"];
    ASSERT_EQ(cmd.size(), t.size());
    double last_change = -1e9, top = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
        top = std::max(top, gear[i]);
        if (cmd[i] == cmd[i - 1]) continue;
        EXPECT_EQ(std::fabs(cmd[i] - cmd[i - 1]), 1.0) << "one gear at a time, t = " << t[i];
        EXPECT_GE(cmd[i], 1.0) << "no neutral once started, t = " << t[i];
        if (cmd[i - 1] >= 1) {
            EXPECT_GE(t[i] - last_change, 1.0 - 1e-9) << "time in gear, t = " << t[i];
        }
        last_change = t[i];
    }
    EXPECT_GE(top, 4.0) << "ATC reaches 4th gear in 15 s";
}

INSTANTIATE_TEST_SUITE_P(Country, Configuration, testing::Values(std::string("country_adas")),
                         [](const auto& info) { return info.param; });
// Bare metal on the VP: SCA (one vECU), SCC (two vECUs, the LKA mode through ATC_Status).
INSTANTIATE_TEST_SUITE_P(CountryBareMetal, Configuration,
                         testing::Values(std::string("country_sca"), std::string("country_scc")),
                         [](const auto& info) { return info.param; });
// OSEK tasks on the VP: SCB (one vECU), SCD (two vECUs, the LKA mode through ATC_Status).
INSTANTIATE_TEST_SUITE_P(CountryOsek, Configuration,
                         testing::Values(std::string("country_scb"), std::string("country_scd")),
                         [](const auto& info) { return info.param; });

// SCB's task execution times from its task trace (docs/adas-apps.md "SCB and SCD"): 3 s of the country drive, the
// vECU's trace through scripts/task_trace.py. Both tasks run every 2 ms (adas.dbc's cycle of the frames they send);
// their execution times (net of preemption and ISR bodies) must be positive and far below the period (paper: ~2 µs
// ATC, ~8 µs LKA).
TEST(ScbTaskTrace, AtcAndLkaExecutionTimesFromTheTaskTrace)
{
    temp_dir dir;
    const auto csv = drive("country_scb", dir, 3);
    ASSERT_GT(csv.at("time").size(), 1400u) << "3 s at 2 ms";
    // The run wrote the trace into its folder with its names beside it (oil-gen's os_cfg-names.json).
    const auto out = dir.path() / "out_country_scb";
    const auto report = dir.path() / "report.json";
    const auto r = adas::test::run_command("/usr/bin/python3 " + std::string(ADAS_TEST_SOURCE_DIR) +
                                           "/scripts/task_trace.py " + (out / "scb.trace.csv").string() +
                                           " --names " + (out / "scb.names.json").string() +
                                           " --json " + report.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::cout << r.output;
    std::ifstream in(report);
    const auto rep = nlohmann::json::parse(in);
    std::map<std::string, nlohmann::json> task;
    for (const auto& t : rep["tasks"]) task[t["name"]] = t;
    for (const std::string name : {"ATC", "LKA"}) {
        ASSERT_TRUE(task.contains(name)) << r.output;
        const auto& t = task.at(name);
        EXPECT_GE(t["jobs"].get<int>(), 1495) << name << ": every 2 ms for 3 s";
        EXPECT_LE(t["jobs"].get<int>(), 1501) << name << ": every 2 ms for 3 s";
        EXPECT_NEAR(t["period_ns"]["mean"].get<double>(), 2e6, 1e3) << name;
        EXPECT_GT(t["exec_ns"]["min"].get<double>(), 0) << name;
        EXPECT_LT(t["exec_ns"]["max"].get<double>(), 100e3) << name;
        RecordProperty(name + "_exec_mean_ns", std::to_string(t["exec_ns"]["mean"].get<double>()));
    }
    // ATC has the higher priority: both are activated at the same tick, ATC runs first, so LKA's response time
    // holds ATC's job as well as its own.
    EXPECT_GT(task.at("LKA")["response_ns"]["min"].get<double>(),
              task.at("ATC")["exec_ns"]["min"].get<double>() + task.at("LKA")["exec_ns"]["min"].get<double>());
    // The receive ISR ran for the residual bus's frames (four every 2 ms, possibly several per interrupt).
    int rx_interrupts = 0;
    for (const auto& i : rep["isrs"])
        if (i["name"] == "CanRx") rx_interrupts = i["count"].get<int>();
    EXPECT_GT(rx_interrupts, 1000);
}

// MiL against the bare-metal VP configurations: the same C code, so the runs differ only by what the VP adds:
//  - signal quantisation by adas.dbc (0.001 m, 0.0001 rad, 0.25 1/min): far below a centimetre;
//  - time: the adas FMU computes its outputs from the inputs at the start of its 2 ms step, and they take effect
//    at the step's end. On the VP the residual bus sends the inputs at the step's start t; their frames end by
//    t + 0.74 ms (0.1..0.3 ms each at 500 kbit/s), the firmware sees them at the quantum boundary t + 1 ms, its
//    answers end by t + 1.6 ms and are outputs at the next 2 ms step boundary. So both paths have the same one-step latency; what differs
//    is the ATC's clock (the firmware reads the simulated time at the quantum boundary where it sees the frame,
//    ~1 ms after t in every cycle, so the 1 s minimum gear time is met at the same cycle or one cycle later) and
//    the LKA mode: SCA's lka_step (on 0x201) runs before 0x210 of the same cycle is read, SCC's ecu2 gets it
//    through ATC_Status at the next quantum; both use the previous cycle's mode and start steering one cycle late.
// Tolerances: the lateral offset traces within 3 cm RMS and 10 cm at any time (a 2 ms shift of a trace that moves
// at most ~0.3 m/s laterally is < 1 mm; the few cm allow for the closed loop amplifying small differences once
// throttle/gears differ by a cycle); the same gear sequence, each change at most 3 cycles = 6 ms apart (one cycle
// for the ATC clock offset, one for an rpm threshold crossing moved by the 0.25 1/min quantisation, one for the
// quantum in which a frame near a boundary ends).
TEST(MilAndVp, AgreeOnLaneOffsetAndGearChanges)
{
    temp_dir dir;
    const auto mil = drive("country_adas", dir);
    const auto mil_gears = gear_changes(mil.at("time"), mil.at("adas.gear_cmd"));
    ASSERT_GE(mil_gears.size(), 4u) << "the MiL run shifts up to 4th";
    for (const std::string name : {"country_sca", "country_scb", "country_scc", "country_scd"}) {
        SCOPED_TRACE(name);
        const auto vp = drive(name, dir);
        const auto& t = vp.at("time");
        ASSERT_EQ(t.size(), mil.at("time").size());
        double sum = 0, worst = 0;
        std::size_t n = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double a = (mil.at("vehicle.lane_d_left")[i] - mil.at("vehicle.lane_d_right")[i]) / 2;
            const double b = (vp.at("vehicle.lane_d_left")[i] - vp.at("vehicle.lane_d_right")[i]) / 2;
            sum += (a - b) * (a - b);
            worst = std::max(worst, std::fabs(a - b));
            ++n;
        }
        const double rms = std::sqrt(sum / static_cast<double>(n));
        RecordProperty(name + "_lateral_rms_m", std::to_string(rms));
        EXPECT_LT(rms, 0.03) << "lateral offset RMS difference, m";
        EXPECT_LT(worst, 0.10) << "largest lateral offset difference, m";
        const auto gears = gear_changes(t, vp.at("vp.gear_cmd"));
        ASSERT_EQ(gears.size(), mil_gears.size()) << "the same number of gear commands";
        double shift = 0;
        for (std::size_t k = 0; k < gears.size(); ++k) {
            EXPECT_EQ(gears[k].second, mil_gears[k].second) << "command " << k;
            EXPECT_LE(std::fabs(gears[k].first - mil_gears[k].first), 0.006 + 1e-9)
                << "command " << k << " to gear " << gears[k].second << ": MiL at " << mil_gears[k].first
                << " s, VP at " << gears[k].first << " s";
            shift = std::max(shift, std::fabs(gears[k].first - mil_gears[k].first));
        }
        RecordProperty(name + "_max_gear_shift_s", std::to_string(shift));
        std::printf("%s: lateral offset vs MiL: RMS %.4f m, max %.4f m; gear commands %zu, max time shift %.3f s\n",
                    name.c_str(), rms, worst, gears.size(), shift);
    }
}

// Issue 9's replay across configurations: a drive recorded with the model in the loop (country_adas) replays
// under every VP configuration with the driver's outputs bit-identical (the replayed driver ignores its inputs),
// so the runs differ only by the ADAS implementation; the test prints where the ADAS outputs differ.
TEST(ReplayedDrive, SameDriverUnderEveryConfiguration)
{
    temp_dir dir;
    const auto log = dir.path() / "drive.log";
    const auto mil = drive("country_adas", dir, 15, " --record-drive " + log.string());
    ASSERT_TRUE(fs::exists(log));
    const char* driver_outputs[] = {"driver.throttle", "driver.brake", "driver.steer_driver", "driver.lka_mode",
                                    "driver.lane_select"};
    for (const std::string name : {"country_sca", "country_scb", "country_scc", "country_scd"}) {
        SCOPED_TRACE(name);
        const auto vp = drive(name, dir, 15, " --replay " + log.string());
        for (const char* c : driver_outputs) {
            ASSERT_TRUE(vp.count(c) && mil.count(c)) << c;
            EXPECT_EQ(vp.at(c), mil.at(c)) << c << " replayed exactly";
        }
        // Where the ADAS differs: the first time and the largest difference of the steering and gear commands.
        const auto& t = vp.at("time");
        double first = -1, worst_steer = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            const double d = std::fabs(vp.at("vp.steer_adas")[i] - mil.at("adas.steer_adas")[i]);
            if (d > 0 && first < 0) first = t[i];
            worst_steer = std::max(worst_steer, d);
        }
        const auto g_vp = gear_changes(t, vp.at("vp.gear_cmd")), g_mil = gear_changes(t, mil.at("adas.gear_cmd"));
        EXPECT_LT(worst_steer, 0.05) << "the same algorithm: steering commands stay close";
        EXPECT_EQ(g_vp.size(), g_mil.size()) << "the same gear sequence";
        std::printf("%s vs MiL under the same replayed driver: steer_adas first differs at %.3f s, by at most %.5f rad; "
                    "gear commands %zu vs %zu\n",
                    name.c_str(), first, worst_steer, g_vp.size(), g_mil.size());
    }
}

} // namespace
