// bench/run and scripts/quantum_accuracy.py (docs/benchmarks.md).
//  - QuantumAccuracy: the lane-position and gear-trace comparison on two small hand-made results.csv files, checked
//    against the differences computed here;
//  - BenchRun.QuickFillsEveryRow: `bench/run --quick` end to end on this build (every section's rows are there and
//    consistent with their own raw numbers, SCD gives the same results on 1 and 2 threads, the markdown table has no
//    empty cell). No timing assertions: the numbers are whatever this machine measures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "support/process.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using adas::test_support::temp_dir;
using json = nlohmann::json;

std::string python() { return std::string(ADAS_PYTHON3); }
std::string source(const std::string& rel) { return (fs::path(ADAS_TEST_SOURCE_DIR) / rel).string(); }

std::string read_text(const fs::path& p)
{
    std::ifstream in(p);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct sample {
    double t, left, right, gear;
};

void write_csv(const fs::path& p, const std::vector<sample>& s)
{
    std::ofstream out(p);
    out << "time,vehicle.gear,vehicle.lane_d_left,vehicle.speed,vehicle.lane_d_right\n";
    for (const auto& x : s) out << x.t << "," << x.gear << "," << x.left << ",10," << x.right << "\n";
}

TEST(QuantumAccuracy, LaneRmsAndGearDifferencesOnCommonSamples)
{
    temp_dir dir;
    std::vector<sample> ref, run;
    for (int i = 0; i <= 10; ++i) {
        const double t = 0.002 * i, y = 0.1 * std::sin(i);
        ref.push_back({t, 1.5 - y, 1.5 + y, i < 5 ? 1.0 : 2.0});
        // The run: 0.01·i m further left, its gear change one sample later, one sample with no line seen.
        const double d = 0.01 * i;
        run.push_back({t, 1.5 - y + d, 1.5 + y - d, i < 6 ? 1.0 : 2.0});
    }
    run[3].left = -1;
    run.push_back({0.1, 1, 1, 3}); // a time the reference does not have: ignored
    write_csv(dir / "ref.csv", ref);
    write_csv(dir / "run.csv", run);
    const auto r = adas::test::run_command(python() + " " + source("scripts/quantum_accuracy.py") + " " +
                                           (dir / "ref.csv").string() + " " + (dir / "run.csv").string() + " --json 2>/dev/null");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto out = json::parse(r.output).at(0);
    // The offset (left - right)/2 differs by d = 0.01·i, except at i = 3 (excluded).
    double sq = 0, worst = 0;
    int n = 0;
    for (int i = 0; i <= 10; ++i) {
        if (i == 3) continue;
        sq += std::pow(0.01 * i, 2);
        worst = std::max(worst, 0.01 * i);
        ++n;
    }
    EXPECT_EQ(out["samples"], 11);
    EXPECT_EQ(out["lane_samples"], n);
    EXPECT_NEAR(out["lane_rms_m"].get<double>(), std::sqrt(sq / n), 1e-9);
    EXPECT_NEAR(out["lane_max_abs_m"].get<double>(), worst, 1e-9);
    EXPECT_EQ(out["gear_samples_differing"], 1);
    EXPECT_NEAR(out["gear_first_difference_s"].get<double>(), 0.010, 1e-12);

    // Identical runs: no difference at all, and "no gear difference" is null.
    const auto same = adas::test::run_command(python() + " " + source("scripts/quantum_accuracy.py") + " " +
                                              (dir / "ref.csv").string() + " " + (dir / "ref.csv").string() + " --json 2>/dev/null");
    ASSERT_EQ(same.exit_code, 0) << same.output;
    const auto s = json::parse(same.output).at(0);
    EXPECT_EQ(s["lane_rms_m"].get<double>(), 0.0);
    EXPECT_EQ(s["gear_samples_differing"], 0);
    EXPECT_TRUE(s["gear_first_difference_s"].is_null());
}

TEST(QuantumAccuracy, MissingColumnIsAnErrorNamingIt)
{
    temp_dir dir;
    std::ofstream(dir / "bad.csv") << "time,vehicle.gear\n0,1\n";
    write_csv(dir / "ref.csv", {{0, 1.5, 1.5, 1}});
    const auto r = adas::test::run_command(python() + " " + source("scripts/quantum_accuracy.py") + " " +
                                           (dir / "ref.csv").string() + " " + (dir / "bad.csv").string());
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("vehicle.lane_d_left"), std::string::npos) << r.output;
}

/// Cells of a markdown table line "| a | b |".
std::vector<std::string> cells(const std::string& line)
{
    std::vector<std::string> c;
    std::string cur;
    for (std::size_t i = 1; i < line.size(); ++i) {
        if (line[i] == '|') {
            const auto b = cur.find_first_not_of(' '), e = cur.find_last_not_of(' ');
            c.push_back(b == std::string::npos ? "" : cur.substr(b, e - b + 1));
            cur.clear();
        } else {
            cur += line[i];
        }
    }
    return c;
}

TEST(BenchRun, QuickFillsEveryRow)
{
    temp_dir dir;
    const auto r = adas::test::run_command(python() + " " + source("bench/run") + " --quick --no-build --build-dir " +
                                           ADAS_TEST_BUILD_DIR + " --out " + dir.path().string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    fs::path json_file, md_file;
    for (const auto& e : fs::directory_iterator(dir.path())) {
        if (e.path().extension() == ".json") json_file = e.path();
        if (e.path().extension() == ".md") md_file = e.path();
    }
    ASSERT_FALSE(json_file.empty()) << r.output;
    ASSERT_FALSE(md_file.empty()) << r.output;
    EXPECT_EQ(json_file.stem(), md_file.stem());
    const auto doc = json::parse(read_text(json_file));

    const auto& m = doc["machine"];
    EXPECT_FALSE(m["cpu_model"].get<std::string>().empty());
    EXPECT_GT(m["cores"].get<int>(), 0);
    EXPECT_EQ(m["git_commit"].get<std::string>().size(), 40u);
    EXPECT_FALSE(m["libunicorn_api"].get<std::string>().empty());
    EXPECT_EQ(m["load_average_at_end"].size(), 3u);

    const auto& s = doc["sections"];
    // a: bench_vp's quick quanta, every MIPS positive; the four configurations with per-vECU numbers.
    ASSERT_EQ(s["a_mips"]["firmware"].size(), 2u);
    for (const auto& row : s["a_mips"]["firmware"])
        for (const char* k : {"compute_1_vecu", "compute_2_vecus_2_threads", "mixed_1_vecu", "mixed_2_vecus_2_threads"})
            EXPECT_GT(row[k].get<double>(), 0) << k;
    if (fs::exists("/usr/bin/qemu-system-arm")) {
        for (const auto& row : s["a_mips"]["qemu_reference"]) EXPECT_GT(row["qemu_mips"].get<double>(), 0);
    }
    std::set<std::string> scs;
    for (const auto& row : s["a_mips"]["configurations"]) {
        scs.insert(row["sc"].get<std::string>());
        ASSERT_EQ(row["vecus"].size(), row["instructions"].size());
        for (std::size_t i = 0; i < row["vecus"].size(); ++i) {
            EXPECT_GT(row["instructions"][i].get<double>(), 0);
            EXPECT_GE(row["idle_share"][i].get<double>(), 0);
            EXPECT_LE(row["idle_share"][i].get<double>(), 1);
        }
        EXPECT_EQ(row["vecus"].size(), row["sc"] == "SCC" || row["sc"] == "SCD" ? 2u : 1u) << row["sc"];
    }
    EXPECT_EQ(scs, (std::set<std::string>{"SCA", "SCB", "SCC", "SCD"}));

    // b: one row per SC, steps/s consistent with steps and wall time, 1 s at 2 ms = 500 steps.
    ASSERT_EQ(s["b_cosim_speed"].size(), 4u);
    for (const auto& row : s["b_cosim_speed"]) {
        EXPECT_EQ(row["steps"], 500);
        EXPECT_NEAR(row["steps_per_s"].get<double>(), 500 / row["wall_s"].get<double>(), 1e-6);
        EXPECT_GT(row["paper_frames_per_s"].get<double>(), 0);
    }

    // c: the speedups are the ratios of their wall times; SCD's results do not depend on the thread count.
    bool scd_rows = false;
    for (const auto& row : s["c_speedup"]) {
        EXPECT_NEAR(row["speedup"].get<double>(), row["wall_1_thread_s"].get<double>() / row["wall_2_threads_s"].get<double>(), 1e-9);
        if (row.contains("same_results")) {
            scd_rows = true;
            EXPECT_TRUE(row["same_results"].get<bool>()) << row["case"];
        }
    }
    EXPECT_TRUE(scd_rows);

    // d: more traffic, more vehicles; the 200-vehicle co-simulation row carries the target.
    const auto& tr = s["d_traffic"]["bench_traffic"];
    ASSERT_EQ(tr.size(), 2u);
    EXPECT_GT(tr[1]["vehicles_mean"].get<double>(), 2 * tr[0]["vehicles_mean"].get<double>());
    // Two settings of the 200-vehicle run: the scenario's own, and SUMO at 100 ms with a single-thread VP.
    const auto& cs = s["d_traffic"]["cosim"];
    ASSERT_EQ(cs.size(), 2u);
    for (const auto& row : cs) {
        EXPECT_GT(row["vehicles_mean"].get<double>(), 100) << row["setting"];
        EXPECT_TRUE(row["met"].is_boolean()) << row["setting"];
    }
    EXPECT_NE(cs[0]["setting"], cs[1]["setting"]);

    // e: every quantum compared on all 501 samples of the 1 s runs.
    ASSERT_EQ(s["e_accuracy"]["rows"].size(), 2u);
    for (const auto& row : s["e_accuracy"]["rows"]) {
        EXPECT_EQ(row["samples"], 501);
        EXPECT_GE(row["lane_rms_m"].get<double>(), 0);
        EXPECT_LE(row["gear_samples_differing"].get<int>(), 501);
    }
    // f: the 200-vehicle runs in-process and as processes under each schedule give the same results.csv; the other
    // sections of issue 24 have their numbers.
    const auto& f = s["f_coupling"];
    ASSERT_EQ(f["city_scd"].size(), 5u);
    int compared = 0;
    for (const auto& row : f["city_scd"]) {
        EXPECT_GT(row["vehicles_mean"].get<double>(), 100) << row["setting"];
        if (row["same_results_as_default"].is_string()) continue; // another setting
        ++compared;
        EXPECT_TRUE(row["same_results_as_default"].get<bool>()) << row["setting"];
    }
    EXPECT_EQ(compared, 4);
    EXPECT_EQ(f["city_scd"][0]["schedules"]["traffic"], "asynchronous") << "tools as processes";
    EXPECT_NE(f["city_scd"][2]["schedules"]["traffic"], "asynchronous") << "in-process, inline";
    EXPECT_GT(f["vp_cost"]["us_per_simulated_ms"].get<double>(), 0);
    EXPECT_NEAR(f["vp_cost"]["us_per_simulated_ms"].get<double>(), f["vp_cost"]["mean_do_step_us"].get<double>() / 2, 1e-9);
    ASSERT_EQ(f["own_network"].size(), 4u);
    for (const auto& row : f["own_network"])
        EXPECT_NEAR(row["cosim_over_sumo"].get<double>(), row["cosim_wall_s"].get<double>() / row["sumo_wall_s"].get<double>(), 1e-9);
    EXPECT_GT(f["stress"]["vehicles_mean"].get<double>(), 1000);
    EXPECT_GE(doc["targets"].size(), 12u);

    // The markdown: every table row as wide as its header, no empty cell.
    std::istringstream md(read_text(md_file));
    std::string line;
    std::size_t width = 0, rows = 0;
    while (std::getline(md, line)) {
        if (line.empty() || line[0] != '|') {
            width = 0;
            continue;
        }
        const auto c = cells(line);
        if (width == 0) {
            width = c.size();
            continue;
        }
        if (c.size() > 0 && c[0] == "---") continue;
        ++rows;
        EXPECT_EQ(c.size(), width) << line;
        for (const auto& x : c) EXPECT_FALSE(x.empty()) << line;
    }
    EXPECT_GT(rows, 20u);
}

} // namespace
