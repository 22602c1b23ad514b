// Tool FMUs run by adas-cosim: the example scenario (mass tool against its in-process twin, bit for bit), tools
// failing mid-run (clear error, complete CSV, nothing left running), four asynchronous tools in one system, and the
// master killed with SIGKILL while its tools run (they exit by themselves).
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "adapter_support.h"
#include "support/process.h"
#include "support/test_system.h"

using namespace adas;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> read_csv(const fs::path& file)
{
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream s(line);
        std::string cell;
        while (std::getline(s, cell, ',')) cells.push_back(cell);
        rows.push_back(cells);
    }
    return rows;
}

std::size_t column(const std::vector<std::vector<std::string>>& csv, const std::string& name)
{
    for (std::size_t i = 0; i < csv.at(0).size(); ++i)
        if (csv[0][i] == name) return i;
    throw std::runtime_error("no column " + name);
}

/// scenarios/examples/<name>.ssd with its FMU paths pointing at this build's FMUs.
fs::path scenario_for_this_build(const std::string& name, const test::temp_dir& dir)
{
    std::ifstream in(fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / "examples" / (name + ".ssd"));
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "../../build/fmus/", to = std::string(ADAS_TEST_FMU_DIR) + "/";
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    const auto out = dir / (name + ".ssd");
    std::ofstream(out) << text;
    return out;
}

std::string run_cosim(const std::string& env, const fs::path& ssd, const fs::path& out, const std::string& args = {})
{
    return env + " " + test::cosim() + " run " + ssd.string() + " --out " + out.string() + " -q " + args;
}

} // namespace

TEST(EndToEnd, MassScenarioMatchesTheNativeFmuBitForBit)
{
    test::temp_dir dir;
    const auto ssd = scenario_for_this_build("mass", dir);
    const auto r = test::run_command(run_cosim("", ssd, dir / "out"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto csv = read_csv(dir / "out" / "results.csv");
    ASSERT_EQ(csv.size(), 2002u) << "a row after initialisation and one per 1 ms step over 2 s";
    const std::size_t tool = column(csv, "mass.position"), native = column(csv, "mass_native.position");
    for (const char* var : {"position", "velocity", "steps", "moving", "state"}) {
        const std::size_t a = column(csv, std::string("mass.") + var), b = column(csv, std::string("mass_native.") + var);
        for (std::size_t row = 1; row < csv.size(); ++row)
            ASSERT_EQ(csv[row][a], csv[row][b]) << var << " at row " << row; // shortest round-trip text: same bits
    }
    EXPECT_NE(csv.back()[tool], "0");
    EXPECT_EQ(csv.back()[native], csv.back()[tool]);
    std::ifstream summary(dir / "out" / "summary.json");
    const auto j = nlohmann::json::parse(summary);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["fmus"]["mass"]["asynchronous"], true);
}

TEST(EndToEnd, CrashingToolStopsTheRunWithAClearErrorAndACompleteCsv)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock").component("crasher", "echo_crash").connect("clock.time", "crasher.u");
    b.stop = 1.0;
    b.base_step = "0.01";
    const auto r = test::run_command(run_cosim("", b.write(dir), dir / "out", "--fmu-log"));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("FMU 'crasher': fmi2DoStep failed at t=0.5 s with fmi2Error"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("crashing on purpose at t=0.5"), std::string::npos) << r.output;
    // Every completed step is in the CSV: the initial row and the steps ending at 0.01 … 0.5.
    const auto csv = read_csv(dir / "out" / "results.csv");
    ASSERT_EQ(csv.size(), 1u + 1u + 50u) << "header, initial row, 50 steps";
    EXPECT_EQ(csv.back()[0], "0.5");
    std::ifstream summary(dir / "out" / "summary.json");
    EXPECT_EQ(nlohmann::json::parse(summary)["status"], "error");
    for (pid_t pid : test::logged_tool_pids(r.output)) EXPECT_FALSE(test::alive(pid)) << pid;
    EXPECT_EQ(test::logged_tool_pids(r.output).size(), 1u);
}

TEST(EndToEnd, AToolCrashingInProcessTakesTheMasterDownAndSaysHowToIsolateIt)
{
    // The trade-off of in-process tools (docs/fip.md): no isolation. adas-cosim dies of the tool's signal, after
    // saying how to run the tools as processes; with --isolate the same crash is a reported error.
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock").component("crasher", "echo_crash_inproc").connect("clock.time", "crasher.u");
    b.stop = 1.0;
    b.base_step = "0.01";
    const auto ssd = b.write(dir);
    const auto in_process = test::run_command(run_cosim("", ssd, dir / "in_process"));
    EXPECT_EQ(in_process.exit_code, 128 + SIGABRT) << in_process.output;
    EXPECT_NE(in_process.output.find("crashing on purpose at t=0.5"), std::string::npos) << in_process.output;
    EXPECT_NE(in_process.output.find("adas-cosim: fatal signal in this process"), std::string::npos) << in_process.output;
    EXPECT_NE(in_process.output.find("--isolate all"), std::string::npos) << in_process.output;

    const auto isolated = test::run_command(run_cosim("", ssd, dir / "isolated", "--isolate crasher --fmu-log"));
    EXPECT_EQ(isolated.exit_code, 1) << isolated.output;
    EXPECT_NE(isolated.output.find("FMU 'crasher': fmi2DoStep failed at t=0.5 s with fmi2Error"), std::string::npos)
        << isolated.output;
    EXPECT_EQ(read_csv(dir / "isolated" / "results.csv").size(), 1u + 1u + 50u) << "header, initial row, 50 steps";
    EXPECT_EQ(test::logged_tool_pids(isolated.output).size(), 1u);
}

TEST(EndToEnd, HungToolStopsTheRunAfterTheTimeout)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock").component("sleeper", "echo_hang").component("other", "echo");
    b.connect("clock.time", "sleeper.u").connect("clock.time", "other.u");
    b.stop = 1.0;
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = test::run_command(run_cosim("FIP_TIMEOUT=2", b.write(dir), dir / "out", "--fmu-log"));
    const auto took = std::chrono::steady_clock::now() - t0;
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_GE(took, 2s);
    EXPECT_LT(took, 8s);
    EXPECT_NE(r.output.find("FMU 'sleeper': fmi2DoStep failed at t=0.5 s with fmi2Error"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("did not answer within 2 s"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("hanging on purpose"), std::string::npos) << r.output;
    const auto csv = read_csv(dir / "out" / "results.csv");
    EXPECT_EQ(csv.back()[0], "0.5");
    const auto pids = test::logged_tool_pids(r.output);
    EXPECT_EQ(pids.size(), 2u);
    for (pid_t pid : pids) EXPECT_FALSE(test::alive(pid)) << pid;
}

TEST(EndToEnd, FourAsynchronousToolsGiveTheSameResultsAsSynchronousOnes)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock");
    for (int i = 0; i < 4; ++i) {
        const std::string n = "e" + std::to_string(i);
        b.component(n, i % 2 ? "echo" : "echo_tcp", 1, {{"gain", std::to_string(i + 1)}});
        b.connect("clock.time", n + ".u");
    }
    b.stop = 0.5;
    const auto ssd = b.write(dir);
    const auto async = test::run_command(run_cosim("", ssd, dir / "async"));
    ASSERT_EQ(async.exit_code, 0) << async.output;
    const auto sync = test::run_command(run_cosim("FIP_ASYNC=off", ssd, dir / "sync"));
    ASSERT_EQ(sync.exit_code, 0) << sync.output;
    const auto a = read_csv(dir / "async" / "results.csv"), s = read_csv(dir / "sync" / "results.csv");
    EXPECT_EQ(a, s);
    ASSERT_EQ(a.size(), 52u);
    // e3.y = 4 · (the clock's time published before the step) — Jacobi: one step behind.
    EXPECT_EQ(a.back()[column(a, "e3.y")], "1.96");
    std::ifstream summary(dir / "async" / "summary.json");
    const auto j = nlohmann::json::parse(summary);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(j["fmus"]["e" + std::to_string(i)]["asynchronous"], true);
}

TEST(EndToEnd, ToolsExitWhenTheMasterIsKilled)
{
    // Orphans are re-parented to us (not to init), so they can be watched and reaped here.
    ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
    test::temp_dir dir;
    const auto ssd = scenario_for_this_build("mass", dir);
    const std::string out = (dir / "out").string();
    const pid_t master = ::fork();
    if (master == 0) {
        // A killed master cannot clean up: keep its extraction and the adapter's directory inside ours.
        ::setenv("TMPDIR", dir.path().c_str(), 1);
        const std::string exe = test::cosim();
        ::execl(exe.c_str(), exe.c_str(), "run", ssd.c_str(), "--out", out.c_str(), "-q", "--stop", "100000",
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    // The mass tool is the master's only child process.
    std::vector<test::proc_stat> tools;
    ASSERT_TRUE(test::eventually([&] { return (tools = test::children_of(master)).size() == 1; }, 10s));
    const pid_t tool = tools.front().pid;
    std::this_thread::sleep_for(200ms); // let it step
    ASSERT_TRUE(test::alive(tool));
    ASSERT_EQ(::kill(master, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(master, &status, 0), master);
    // EOF at the tool: it exits by itself.
    EXPECT_TRUE(test::eventually([&] { return ::waitpid(tool, &status, WNOHANG) == tool; }, 5s))
        << "tool " << tool << " outlived the master";
    EXPECT_FALSE(test::alive(tool));
    ::kill(tool, SIGKILL); // should it still run, do not leave it behind
}

TEST(EndToEnd, CityScdIsTheSameInProcessAndInProcessesWhateverTheSchedule)
{
    // The product's own tools (traffic, vehicle, vp) loaded into adas-cosim, as processes, and under every schedule
    // of the master: the same results.csv, byte for byte (docs/fip.md "In-process tools", docs/master.md
    // "Scheduling by cost").
    test::temp_dir dir;
    const fs::path ssd = fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / "city_scd.ssd";
    const std::string args = "--stop 3 --param traffic.scale=0.04 --fmu-log";
    struct variant {
        const char* name;
        const char* env;
        const char* extra;
    };
    const variant variants[] = {{"in_process", "", ""},
                                {"processes", "FIP_TRANSPORT=unix", ""},
                                {"inline", "", "--schedule inline"},
                                {"overlap_isolated_traffic", "", "--schedule overlap --isolate traffic"}};
    std::string reference;
    for (const auto& v : variants) {
        const auto r = test::run_command(run_cosim(v.env, ssd, dir / v.name, args + " " + v.extra));
        ASSERT_EQ(r.exit_code, 0) << v.name << ":\n" << r.output;
        const std::size_t processes = test::logged_tool_pids(r.output).size();
        const std::string name = v.name;
        const std::size_t expected = name == "processes" ? 3u : name == "overlap_isolated_traffic" ? 1u : 0u;
        EXPECT_EQ(processes, expected) << name << ": tool processes (traffic, vehicle and vp; traffic only; none)";
        std::ifstream in(dir / v.name / "results.csv", std::ios::binary);
        const std::string csv((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        ASSERT_GT(csv.size(), 10000u) << v.name;
        if (reference.empty()) {
            reference = csv;
        } else {
            EXPECT_TRUE(csv == reference) << v.name << " differs from in_process";
        }
    }
}
