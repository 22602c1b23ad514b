// adas-cosim report end to end (docs/report.md): real short runs of the country road, SCD on the VP (two vECUs,
// OSEK task traces) and the model-in-the-loop adas FMU, turned into PNGs and report.md, alone and overlaid; the
// notice for signals a run does not have, and the errors for what is not a results directory.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <map>
#include <regex>

#include <nlohmann/json.hpp>

#include "../support/process.h"
#include "../support/results_csv.h"
#include "../support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using adas::test::run_command;
using adas::test_support::temp_dir;

/// The figures of a report with a VP run: the paper-style ones and the overview (tasks.png needs task traces).
const std::array<const char*, 7> figures{"lane_position.png", "lka_steer.png", "engine_speed.png", "gear.png",
                                         "clutch.png", "vp_speed.png", "plot.png"};

/// What makes a PNG file usable: the signature, an IHDR of a plausible picture size, an IEND at the end.
void expect_png(const fs::path& file)
{
    SCOPED_TRACE(file.string());
    ASSERT_TRUE(fs::is_regular_file(file));
    const std::string bytes = adas::test::read_text(file);
    ASSERT_GT(bytes.size(), 5000u) << "a figure with axes and lines";
    EXPECT_LT(bytes.size(), 2'000'000u);
    EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    EXPECT_EQ(bytes.substr(12, 4), "IHDR");
    auto be32 = [&bytes](std::size_t at) {
        std::uint32_t v = 0;
        for (std::size_t i = 0; i < 4; ++i) v = v << 8 | static_cast<unsigned char>(bytes[at + i]);
        return v;
    };
    EXPECT_GE(be32(16), 400u) << "width";
    EXPECT_LE(be32(16), 4000u) << "width";
    EXPECT_GE(be32(20), 200u) << "height";
    EXPECT_LE(be32(20), 4000u) << "height";
    EXPECT_EQ(bytes.substr(bytes.size() - 8, 4), "IEND");
}

/// A row "| heading | a | b |" of report.md's key-number table, split into its cells after the heading.
std::vector<std::string> table_row(const std::string& md, const std::string& heading)
{
    std::vector<std::string> cells;
    const auto at = md.find("| " + heading + " |");
    if (at == std::string::npos) return cells;
    std::string line = md.substr(at, md.find('\n', at) - at);
    std::smatch m;
    for (std::regex cell(R"(\|\s*([^|]*?)\s*(?=\|))"); std::regex_search(line, m, cell); line = m.suffix())
        cells.push_back(m[1]);
    if (!cells.empty()) cells.erase(cells.begin());
    return cells;
}

std::string report_cmd(const std::string& args) { return adas::test::cosim() + " report " + args; }

/// Where country_run's platform file points its task traces: the stand-in for the build tree, which a run must
/// leave alone (its outputs go into its --out).
fs::path platform_dir(const temp_dir& dir) { return dir.path() / "build"; }

/// 3 s of the country drive into its own directory by a plain `adas-cosim run` (no output options): "country_scd"
/// (vp.fmu with the SCD platform file, its task traces pointed at platform_dir) or "country_adas" (MiL). Made on
/// first use in this test process (ctest runs every test in its own), so each test pays only for the runs it reads.
const fs::path& country_run(const std::string& name)
{
    static temp_dir dir;
    static std::map<std::string, fs::path> runs;
    if (auto it = runs.find(name); it != runs.end()) return it->second;
    const auto out = dir.path() / name;
    std::string extra;
    if (name == "country_scd") {
        fs::create_directories(platform_dir(dir));
        const auto platform =
            adas::test::platform_for_build("scd", platform_dir(dir), ADAS_TEST_SOURCE_DIR, ADAS_TEST_FIRMWARE_DIR);
        extra = " --param vp.platform=" + platform.string();
    }
    const auto ssd = adas::test::scenario_for_build(fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / (name + ".ssd"),
                                                    dir.path(), ADAS_TEST_FMU_DIR);
    const auto r = run_command(adas::test::cosim() + " run " + ssd.string() + " --stop 3 -q --out " + out.string() + extra);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    if (name == "country_scd") {
        // What scripts/demo.sh used to add by hand is the run's own: nothing went where the platform file points.
        for (const auto& e : fs::directory_iterator(platform_dir(dir)))
            EXPECT_EQ(e.path().filename(), "scd_platform.json") << "written outside --out: " << e.path();
    }
    return runs[name] = out;
}

/// The chain example (no vehicle signals, no traces): a results directory in a second.
fs::path chain_run(const temp_dir& d)
{
    const auto r = run_command(adas::test::cosim() + " run " + std::string(ADAS_TEST_SOURCE_DIR) +
                               "/scenarios/examples/chain.ssd -q --out " + (d / "chain").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return d / "chain";
}

} // namespace

TEST(Report, OneRunGivesThePaperFiguresAndItsNumbers)
{
    const auto& scd = country_run("country_scd");
    const auto r = run_command(report_cmd(scd.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* f : figures) expect_png(scd / f);
    expect_png(scd / "tasks.png");
    EXPECT_EQ(r.output.find("no steer_adas"), std::string::npos) << r.output;

    const std::string md = adas::test::read_text(scd / "report.md");
    for (const char* s : {"country_scd", "lane_position.png", "tasks.png", "plot.png", "scd_ecu1", "scd_ecu2"})
        EXPECT_NE(md.find(s), std::string::npos) << s << "\n" << md;
    // The task table names the tasks from oil-gen's names: ATC on ecu1, LKA on ecu2, each run every 2 ms.
    EXPECT_TRUE(std::regex_search(md, std::regex(R"(\| scd_ecu1 \| ATC \| [1-9][0-9]+ \|)"))) << md;
    EXPECT_TRUE(std::regex_search(md, std::regex(R"(\| scd_ecu2 \| LKA \| [1-9][0-9]+ \|)"))) << md;
    // The key numbers come from the run: its top gear, its step count.
    const auto csv = adas::test::read_columns(scd / "results.csv");
    const auto& gear = csv.at("vehicle.gear");
    ASSERT_FALSE(gear.empty());
    EXPECT_EQ(table_row(md, "top gear"),
              std::vector<std::string>{std::to_string(static_cast<int>(*std::max_element(gear.begin(), gear.end())))});
    EXPECT_EQ(table_row(md, "steps"), std::vector<std::string>{std::to_string(csv.at("time").size() - 1)});
    for (const char* row : {"ecu1 MIPS", "ecu2 MIPS", "CAN load"}) {
        const auto cells = table_row(md, row);
        ASSERT_EQ(cells.size(), 1u) << row << "\n" << md;
        EXPECT_GT(std::stod(cells[0]), 0.0) << row;
    }
    // The drive events (drive_metrics.py) of the run: the ego's min gap is the smallest leader_gap seen (-1: none).
    const auto& gaps = csv.at("traffic.leader_gap");
    double min_gap = -1;
    for (double g : gaps)
        if (g >= 0 && (min_gap < 0 || g < min_gap)) min_gap = g;
    const auto gap_cells = table_row(md, "ego: min gap to the leader [m]");
    ASSERT_EQ(gap_cells.size(), 1u) << md;
    if (min_gap < 0) EXPECT_EQ(gap_cells[0], "-");
    else EXPECT_NEAR(std::stod(gap_cells[0]), min_gap, 0.005 * min_gap + 0.006); // 3 significant digits
    EXPECT_EQ(table_row(md, "ego: collisions").size(), 1u) << md;
}

// `run` + `report` is the demo (scripts/demo.sh adds nothing): the run leaves the CAN trace, the VP statistics, the
// drive log and the task traces with their names in its folder; the report adds each trace's timing report.
TEST(Report, APlainRunAndTheReportLeaveWhatTheDemoShows)
{
    const auto& scd = country_run("country_scd");
    for (const char* f : {"can0.log", "vp_stats.json", "drive.log", "scd_ecu1.trace.csv", "scd_ecu2.trace.csv",
                          "scd_ecu1.names.json", "scd_ecu2.names.json"})
        EXPECT_GT(fs::file_size(scd / f), 0u) << f;
    EXPECT_EQ(adas::test::read_text(scd / "scd_ecu1.names.json"),
              adas::test::read_text(fs::path(ADAS_TEST_FIRMWARE_DIR) / "osek" / "sc_scd_ecu1" / "os_cfg-names.json"));

    const auto r = run_command(report_cmd(scd.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const auto& [ecu, task] : {std::pair{"scd_ecu1", "ATC"}, std::pair{"scd_ecu2", "LKA"}}) {
        std::ifstream in(scd / (std::string(ecu) + ".tasks.json"));
        ASSERT_TRUE(in) << ecu;
        const auto js = nlohmann::json::parse(in);
        const std::string name = task;
        const auto it = std::find_if(js["tasks"].begin(), js["tasks"].end(),
                                     [&name](const auto& t) { return t["name"] == name; });
        ASSERT_NE(it, js["tasks"].end()) << ecu << ": " << js.dump();
        EXPECT_GT((*it)["jobs"].get<int>(), 1400) << ecu << ": every 2 ms for 3 s";
        const auto txt = adas::test::read_text(scd / (std::string(ecu) + ".tasks.txt"));
        EXPECT_NE(txt.find(std::string("\n") + task + " "), std::string::npos) << txt;
        EXPECT_NE(txt.find("idle"), std::string::npos) << txt;
    }
}

TEST(Report, TwoRunsAreOverlaidWithTheirLabels)
{
    const auto& scd = country_run("country_scd");
    const auto& mil = country_run("country_adas");
    temp_dir out;
    const auto r = run_command(report_cmd(scd.string() + " " + mil.string() + " --label SCD MiL --out " +
                                          out.path().string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* f : figures) expect_png(out / f);
    expect_png(out / "tasks.png"); // SCD's vECUs
    // adas.steer_adas / adas.gear_cmd are found by variable name like vp.*; MiL has no task trace.
    EXPECT_EQ(r.output.find("MiL: no steer_adas"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("MiL: no gear_cmd"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("MiL: no <ecu>.trace.csv"), std::string::npos) << r.output;

    const std::string md = adas::test::read_text(out / "report.md");
    EXPECT_NE(md.find(scd.string()), std::string::npos) << md;
    EXPECT_NE(md.find(mil.string()), std::string::npos) << md;
    EXPECT_EQ(table_row(md, "status"), (std::vector<std::string>{"ok", "ok"})) << md;
    EXPECT_EQ(table_row(md, "top gear").size(), 2u) << md;
}

TEST(Report, SignalsARunDoesNotHaveAreSkippedWithANotice)
{
    // The chain example has none of the vehicle's signals and no VP: every paper figure is skipped, plot.png shows
    // its columns.
    temp_dir d;
    const auto chain = chain_run(d);
    const auto r = run_command(report_cmd(chain.string()));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("lane_position.png skipped"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("gear.png skipped"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(chain / "lane_position.png"));
    EXPECT_FALSE(fs::exists(chain / "tasks.png"));
    EXPECT_FALSE(fs::exists(chain / "vp_speed.png"));
    expect_png(chain / "plot.png");
    EXPECT_NE(adas::test::read_text(chain / "report.md").find("plot.png"), std::string::npos);
}

TEST(Report, WhatIsNotAResultsDirectoryIsAClearError)
{
    temp_dir d;
    const auto chain = chain_run(d);
    {
        const auto r = run_command(report_cmd((d / "missing").string()));
        EXPECT_NE(r.exit_code, 0);
        EXPECT_NE(r.output.find((d / "missing").string()), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("adas-cosim run"), std::string::npos) << r.output;
    }
    {
        fs::create_directories(d / "empty");
        const auto r = run_command(report_cmd(chain.string() + " " + (d / "empty").string()));
        EXPECT_NE(r.exit_code, 0);
        EXPECT_NE(r.output.find((d / "empty" / "results.csv").string()), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("adas-cosim run"), std::string::npos) << r.output;
    }
    {
        const auto r = run_command(report_cmd(chain.string() + " --label a b"));
        EXPECT_NE(r.exit_code, 0);
        EXPECT_NE(r.output.find("--label"), std::string::npos) << r.output;
    }
}

TEST(ReportHelp, BothTheCommandAndTheScriptExplainThemselves)
{
    const auto cmd = run_command(adas::test::cosim() + " report --help");
    EXPECT_EQ(cmd.exit_code, 0) << cmd.output;
    EXPECT_NE(cmd.output.find("--label"), std::string::npos) << cmd.output;
    const auto top = run_command(adas::test::cosim() + " --help");
    EXPECT_NE(top.output.find("report"), std::string::npos) << top.output;
    const auto script = run_command("/usr/bin/python3 " + std::string(ADAS_TEST_SOURCE_DIR) + "/scripts/report.py --help");
    EXPECT_EQ(script.exit_code, 0) << script.output;
    EXPECT_NE(script.output.find("--label"), std::string::npos) << script.output;
}
