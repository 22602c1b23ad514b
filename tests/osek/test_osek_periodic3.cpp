// Acceptance: the OIL-configured example (ecu_apps/osek/examples/periodic3) runs 10 s of simulated time under
// vp-run; scripts/task_trace.py turns its trace into per-task periods and execution times.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "support/process.h"
#include "vp_test_support.h"

TEST(OsekPeriodic3, ThreeTasksAt1msFor10sWithTraceReport)
{
    adas::vp::test::temp_dir dir;
    const auto platform = dir / "platform.json";
    {
        nlohmann::json p{{"quantum", "1ms"},
                         {"vecus",
                          {{{"name", "ecu0"},
                            {"firmware", adas::vp::test::firmware("osek_periodic3").string()},
                            {"uart", (dir / "uart.log").string()},
                            {"trace_file", (dir / "trace.csv").string()}},
                           {{"name", "sender"},
                            {"firmware", adas::vp::test::firmware("osek_periodic3_sender").string()},
                            {"uart", "none"}}}},
                         {"can", {{{"name", "can0"}, {"bitrate", 500000}, {"trace", (dir / "can0.log").string()}}}}};
        std::ofstream(platform) << p.dump(2);
    }
    const auto run = adas::test::run_command(std::string(ADAS_TEST_BIN_DIR) + "/vp-run " + platform.string() +
                                             " --time 10s --stats-json " + (dir / "stats.json").string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
    std::ifstream uart(dir / "uart.log");
    const std::string out((std::istreambuf_iterator<char>(uart)), std::istreambuf_iterator<char>());
    // The sender queues a frame every 2 ms from t = 2 ms; at the 9000th Slow job (t = 9.00075 s) 4500 were sent,
    // but the last one (queued just after 9.000 s, ~150 µs on the wire) is decided at the 9.001 s quantum boundary
    // (docs/vp-can.md, time model) and reaches the ISR only then: 4499 frames.
    EXPECT_NE(out.find("periodic3: 9 s, 4499 frames"), std::string::npos) << out;
    const std::string can_log = [&] {
        std::ifstream f(dir / "can0.log");
        return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    }();
    EXPECT_NE(can_log.find(") can0 300#"), std::string::npos) << "the frames are on the bus";

    const auto names = std::filesystem::path(ADAS_FIRMWARE_DIR) / "osek" / "osek_periodic3" / "os_cfg-names.json";
    const auto rep_run = adas::test::run_command("/usr/bin/python3 " + std::string(ADAS_TEST_SOURCE_DIR) + "/scripts/task_trace.py " +
                                                 (dir / "trace.csv").string() + " --names " + names.string() + " --json " +
                                                 (dir / "report.json").string());
    ASSERT_EQ(rep_run.exit_code, 0) << rep_run.output;
    std::cout << rep_run.output;
    std::ifstream in(dir / "report.json");
    const auto rep = nlohmann::json::parse(in);
    std::map<std::string, nlohmann::json> task;
    for (const auto& t : rep["tasks"]) task[t["name"]] = t;
    // Each task every 1 ms: ~10 000 jobs in 10 s (minus its offset), period 1 ms on average exactly; a single
    // period may shift by the receive ISR (5 µs body, higher priority than the counter's tick) delaying the tick.
    const std::map<std::string, double> work{{"Fast", 20e3}, {"Medium", 50e3}, {"Slow", 300e3}};
    for (const auto& [name, exec] : work) {
        const auto& t = task.at(name);
        EXPECT_GE(t["jobs"].get<int>(), 9998) << name;
        EXPECT_LE(t["jobs"].get<int>(), 10000) << name;
        EXPECT_NEAR(t["period_ns"]["mean"].get<double>(), 1e6, 1.0) << name;
        EXPECT_GE(t["period_ns"]["min"].get<double>(), 1e6 - 10e3) << name;
        EXPECT_LE(t["period_ns"]["max"].get<double>(), 1e6 + 10e3) << name;
        // Known work plus kernel and interrupt-entry overhead (< 10 µs; ISR bodies are excluded); Slow's maximum
        // also holds its progress printf (once a second).
        EXPECT_GE(t["exec_ns"]["min"].get<double>(), exec) << name;
        EXPECT_LE(t["exec_ns"]["mean"].get<double>(), exec + 10e3) << name;
        EXPECT_LE(t["exec_ns"]["max"].get<double>(), exec + (name == "Slow" ? 40e3 : 10e3)) << name;
    }
    // Slow is preempted by Fast in every period, so its response time exceeds its execution time by Fast's job.
    EXPECT_GE(task.at("Slow")["response_ns"]["min"].get<double>(), 320e3);
    EXPECT_GE(task.at("Slow")["preemptions"].get<int>(), 9990);
    bool found = false;
    for (const auto& i : rep["isrs"])
        if (i["name"] == "CanRx") {
            found = true;
            EXPECT_GE(i["count"].get<int>(), 4999);
            EXPECT_GE(i["exec_ns"]["min"].get<double>(), 5e3);
        }
    EXPECT_TRUE(found);
    std::ifstream st(dir / "stats.json");
    const auto stats = nlohmann::json::parse(st);
    std::cout << "10 s simulated in " << stats["wall_s"] << " s wall\n";
}
