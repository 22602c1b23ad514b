// scripts/task_trace.py on a hand-made trace: execution times net of preemption and ISRs, response times,
// periods, ISR times, names, foreign records ignored.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/temp_dir.h"

namespace {
constexpr unsigned rec(unsigned kind, unsigned id) { return kind << 24 | id; }
enum : unsigned { run = 1, preempt = 2, isr_in = 3, isr_out = 4, activate = 5, waits = 6, terminate = 7, release = 8 };

/// Writes the records as dir/trace.csv, and dir/names.json (tasks A, B; ISR Rx).
void write_trace(const std::vector<std::pair<long, unsigned>>& records, adas::test_support::temp_dir& dir)
{
    std::ofstream csv(dir / "trace.csv");
    csv << "time_ns,value\n";
    for (const auto& [t, v] : records) csv << t << "," << v << "\n";
    std::ofstream(dir / "names.json") << R"({"tasks": [{"id": 0, "name": "A"}, {"id": 1, "name": "B"}],
                                            "isrs": [{"id": 0, "name": "Rx"}]})";
}

nlohmann::json analyse(const std::vector<std::pair<long, unsigned>>& records, adas::test_support::temp_dir& dir)
{
    write_trace(records, dir);
    const auto r = adas::test::run_command("/usr/bin/python3 " + std::string(ADAS_TEST_SOURCE_DIR) + "/scripts/task_trace.py " +
                                           (dir / "trace.csv").string() + " --names " + (dir / "names.json").string() +
                                           " --json " + (dir / "report.json").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    std::ifstream in(dir / "report.json");
    return nlohmann::json::parse(in);
}
} // namespace

TEST(TaskTrace, ExecutionIsNetOfPreemptionAndIsrs)
{
    adas::test_support::temp_dir dir;
    const auto rep = analyse({{0, rec(activate, 0)},
                              {100, rec(run, 0)},
                              {300, rec(isr_in, 0)},
                              {350, rec(activate, 1)},
                              {360, 0x42},  // the application's own trace write: ignored
                              {400, rec(isr_out, 0)},
                              {500, rec(preempt, 0)},
                              {500, rec(run, 1)},
                              {550, rec(waits, 1)},
                              {560, rec(release, 1)},
                              {600, rec(run, 1)},
                              {750, rec(terminate, 1)},
                              {800, rec(run, 0)},
                              {1000, rec(terminate, 0)},
                              {10000, rec(activate, 0)},
                              {10100, rec(run, 0)},
                              {10300, rec(terminate, 0)}},
                             dir);
    ASSERT_EQ(rep["tasks"].size(), 2u);
    const auto& a = rep["tasks"][0];
    const auto& b = rep["tasks"][1];
    EXPECT_EQ(a["name"], "A");
    EXPECT_EQ(a["jobs"], 2);
    EXPECT_EQ(a["preemptions"], 1);
    // Job 1 of A: 100–300 and 400–500 (the ISR's 100 ns excluded) and 800–1000 = 500 ns; job 2: 200 ns.
    EXPECT_EQ(a["exec_ns"]["min"], 200);
    EXPECT_EQ(a["exec_ns"]["max"], 500);
    EXPECT_EQ(a["response_ns"]["max"], 1000);
    EXPECT_EQ(a["response_ns"]["min"], 300);
    EXPECT_EQ(a["period_ns"]["mean"], 10000);
    // B: activated in the ISR at 350, runs 500–550 and 600–750 (waiting in between): 200 ns, response 400 ns.
    EXPECT_EQ(b["name"], "B");
    EXPECT_EQ(b["waits"], 1);
    EXPECT_EQ(b["exec_ns"]["mean"], 200);
    EXPECT_EQ(b["response_ns"]["mean"], 400);
    ASSERT_EQ(rep["isrs"].size(), 1u);
    EXPECT_EQ(rep["isrs"][0]["name"], "Rx");
    EXPECT_EQ(rep["isrs"][0]["exec_ns"]["mean"], 100);
    EXPECT_EQ(rep["span_ns"], 10300);
}

TEST(TaskTrace, SegmentsSayWhoHadTheCpuWhen)
{
    // The trace of ExecutionIsNetOfPreemptionAndIsrs through the module's segments(), as adas-cosim report draws its
    // task timeline (docs/report.md): owners by the same rule, same-owner pieces merged, clipped to [250, 900).
    adas::test_support::temp_dir dir;
    write_trace({{0, rec(activate, 0)}, {100, rec(run, 0)}, {300, rec(isr_in, 0)}, {350, rec(activate, 1)}, {360, 0x42},
                 {400, rec(isr_out, 0)}, {500, rec(preempt, 0)}, {500, rec(run, 1)}, {550, rec(waits, 1)},
                 {560, rec(release, 1)}, {600, rec(run, 1)}, {750, rec(terminate, 1)}, {800, rec(run, 0)},
                 {1000, rec(terminate, 0)}},
                dir);
    const auto r = adas::test::run_command(
        "/usr/bin/python3 -c \"import sys, json; sys.path.insert(0, '" + std::string(ADAS_TEST_SOURCE_DIR) +
        "/scripts'); import task_trace; print(json.dumps(task_trace.segments(task_trace.read_trace('" +
        (dir / "trace.csv").string() + "'), 250, 900)))\"");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto expected = nlohmann::json::parse(R"([[250, 300, "task", 0], [300, 400, "isr", 0], [400, 500, "task", 0],
        [500, 550, "task", 1], [550, 600, "idle", null], [600, 750, "task", 1], [750, 800, "idle", null],
        [800, 900, "task", 0]])");
    EXPECT_EQ(nlohmann::json::parse(r.output), expected) << r.output;
}

TEST(TaskTrace, NestedIsrsCountOnlyTheirOwnTime)
{
    adas::test_support::temp_dir dir;
    const auto rep = analyse({{0, rec(isr_in, 0)}, {100, rec(isr_in, 1)}, {130, rec(isr_out, 1)}, {200, rec(isr_out, 0)}}, dir);
    ASSERT_EQ(rep["isrs"].size(), 2u);
    EXPECT_EQ(rep["isrs"][0]["exec_ns"]["mean"], 170); // 0–100 and 130–200
    EXPECT_EQ(rep["isrs"][1]["exec_ns"]["mean"], 30);
    EXPECT_EQ(rep["isrs"][1]["name"], "isr1") << "no name in the names file";
}

TEST(TaskTrace, HelpAndBadInput)
{
    const std::string script = "/usr/bin/python3 " + std::string(ADAS_TEST_SOURCE_DIR) + "/scripts/task_trace.py";
    const auto help = adas::test::run_command(script + " --help");
    EXPECT_EQ(help.exit_code, 0);
    EXPECT_NE(help.output.find("--names"), std::string::npos) << help.output;
    const auto missing = adas::test::run_command(script + " /nonexistent/trace.csv");
    EXPECT_NE(missing.exit_code, 0);
    EXPECT_NE(missing.output.find("/nonexistent/trace.csv"), std::string::npos) << missing.output;
}
