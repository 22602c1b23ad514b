// Fault injection through the real adas-cosim with tool FMUs (docs/failure.md): a tool killed with SIGKILL from
// outside mid-run, a tool writing garbage on its socket, and the disk filling up (a file size limit) while
// results.csv is recorded. Each run must end within seconds with exit code 1 and a clear message, keep a
// results.csv of complete, consecutive rows and a summary.json saying "error", and leave no process behind: the
// test is a child sub-reaper, so a tool orphaned by the master would become its child and be seen in /proc.
// (Crashing and hung tools: test_e2e.cpp; the adapter alone: test_adapter_failures.cpp.)
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <regex>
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
using clock_type = std::chrono::steady_clock;

namespace {

std::string read_text(const fs::path& file)
{
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Checks that results.csv is a header and complete rows with the same number of cells, one per base step `h`
/// from t = 0 without a gap, and returns the number of rows after the header.
std::size_t expect_complete_rows(const fs::path& csv, double h)
{
    const std::string text = read_text(csv);
    EXPECT_FALSE(text.empty()) << csv;
    if (text.empty()) return 0;
    EXPECT_EQ(text.back(), '\n') << "the file ends in half a row";
    std::stringstream in(text);
    std::string line;
    std::getline(in, line);
    const auto cells = [](const std::string& l) { return std::count(l.begin(), l.end(), ',') + 1; };
    const auto columns = cells(line);
    EXPECT_EQ(line.rfind("time,", 0), 0u) << line;
    std::size_t rows = 0;
    while (std::getline(in, line)) {
        EXPECT_EQ(cells(line), columns) << "row " << rows << ": " << line;
        const double t = std::stod(line.substr(0, line.find(',')));
        EXPECT_NEAR(t, static_cast<double>(rows) * h, 1e-9) << "row " << rows;
        ++rows;
    }
    return rows;
}

nlohmann::json read_summary(const fs::path& out)
{
    std::ifstream in(out / "summary.json");
    return nlohmann::json::parse(in);
}

/// Nothing is left running: the tools are gone and no orphan was re-parented to this (sub-reaper) process.
void expect_nothing_left(const std::vector<pid_t>& tools)
{
    for (pid_t pid : tools) EXPECT_FALSE(test::alive(pid)) << "tool " << pid << " still runs";
    // An orphan re-parented to us may need a moment to show; wait briefly for none to appear.
    std::this_thread::sleep_for(50ms);
    for (const auto& child : test::children_of()) {
#if ADAS_SANITIZE_ADDRESS
        // LeakSanitizer checks a tool's leaks at exit from a tracer task it clones off the tool. When the adapter
        // stops the tool's process group during that check (the tool exits on the closed connection while the
        // adapter's SIGTERM comes), the tracer ends as a zombie re-parented here. It has ended: reap it. A running
        // orphan, or a tool the master did not reap, still fails.
        const bool tool = std::find(tools.begin(), tools.end(), child.pid) != tools.end();
        if (child.state == 'Z' && !tool) {
            ::waitpid(child.pid, nullptr, 0);
            continue;
        }
#endif
        ADD_FAILURE() << "orphan process " << child.pid << " (state " << child.state << ") outlived the master";
        ::kill(child.pid, SIGKILL);
        ::waitpid(child.pid, nullptr, 0);
    }
}

class FaultInjection : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0); }
};

} // namespace

TEST_F(FaultInjection, ToolKilledWithSigkillMidRunStopsTheRunWithAClearError)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock").component("a", "echo").component("b", "echo");
    b.connect("clock.time", "a.u").connect("clock.time", "b.u");
    b.stop = 100000; // runs until the kill
    const auto ssd = b.write(dir);
    const fs::path out = dir / "out", log = dir / "cosim.log";
    const auto t0 = clock_type::now();
    const pid_t master = ::fork();
    if (master == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        ::dup2(fd, 1);
        ::dup2(fd, 2);
        const std::string exe = test::cosim();
        ::execl(exe.c_str(), exe.c_str(), "run", ssd.c_str(), "--out", out.c_str(), "-q", "--fmu-log",
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    std::vector<test::proc_stat> tools;
    ASSERT_TRUE(test::eventually([&] { return (tools = test::children_of(master)).size() == 2; }, 10s));
    // Let it run until results.csv has rows on disk (flushed once a second), then kill one tool.
    ASSERT_TRUE(test::eventually([&] { return fs::exists(out / "results.csv") && fs::file_size(out / "results.csv") > 1000; }, 10s));
    const pid_t victim = tools.front().pid;
    ASSERT_EQ(::kill(victim, SIGKILL), 0);
    int status = 0;
    ASSERT_TRUE(test::eventually([&] { return ::waitpid(master, &status, WNOHANG) == master; }, 10s))
        << "the master did not stop after its tool was killed";
    EXPECT_LT(clock_type::now() - t0, 20s);
    const std::string output = read_text(log);
    ASSERT_TRUE(WIFEXITED(status)) << output;
    EXPECT_EQ(WEXITSTATUS(status), 1) << output;
    EXPECT_NE(output.find("was killed by signal 9 (Killed)"), std::string::npos) << output;
    EXPECT_NE(output.find("pid " + std::to_string(victim)), std::string::npos) << output;
    EXPECT_TRUE(std::regex_search(output, std::regex("FMU '[ab]': fmi2DoStep failed at t=[0-9.]+ s"))) << output;
    EXPECT_GT(expect_complete_rows(out / "results.csv", 0.01), 10u);
    const auto summary = read_summary(out);
    EXPECT_EQ(summary["status"], "error");
    EXPECT_NE(summary["error"].get<std::string>().find("killed by signal 9"), std::string::npos);
    const auto pids = test::logged_tool_pids(output);
    EXPECT_EQ(pids.size(), 2u) << output;
    expect_nothing_left(pids);
}

TEST_F(FaultInjection, ToolWritingGarbageStopsTheRunAtThatStep)
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock").component("noisy", "echo_garbage").component("other", "echo");
    b.connect("clock.time", "noisy.u").connect("clock.time", "other.u");
    b.stop = 1.0;
    const auto t0 = clock_type::now();
    const auto r = test::run_command(test::cosim() + " run " + b.write(dir).string() + " --out " +
                                     (dir / "out").string() + " -q --fmu-log");
    EXPECT_LT(clock_type::now() - t0, 10s) << "an error at once, not a time-out";
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("FMU 'noisy': fmi2DoStep failed at t=0.5 s with fmi2Error"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("broke the FIP protocol: bad FIP frame"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("writing garbage on purpose"), std::string::npos) << r.output;
    // The initial row and the 50 completed steps up to t = 0.5 s.
    EXPECT_EQ(expect_complete_rows(dir / "out" / "results.csv", 0.01), 51u);
    EXPECT_EQ(read_summary(dir / "out")["status"], "error");
    const auto pids = test::logged_tool_pids(r.output);
    EXPECT_EQ(pids.size(), 2u) << r.output;
    expect_nothing_left(pids);
}

TEST_F(FaultInjection, DiskFullWhileRecordingStopsTheRunAndKeepsCompleteRows)
{
    // RLIMIT_FSIZE on adas-cosim (prlimit, util-linux): writing past 100 000 bytes fails with EFBIG, as a full disk
    // fails with ENOSPC. The FMUs are the unpacked directories, so that nothing but the results is written.
    test::temp_dir dir;
    test::ssd_builder b;
    b.component("clock", "clock").component("e", "echo");
    b.connect("clock.time", "e.u");
    b.comps[0].fmu = test::fmu_dir("clock").string();
    b.comps[1].fmu = test::fmu_dir("echo").string();
    b.stop = 1000; // ≈ 5 MB of rows
    const fs::path out = dir / "out";
    constexpr std::uintmax_t limit = 100000;
    const auto t0 = clock_type::now();
    const auto r = test::run_command("prlimit --fsize=" + std::to_string(limit) + " " + test::cosim() + " run " +
                                     b.write(dir).string() + " --out " + out.string() + " -q --fmu-log");
    EXPECT_LT(clock_type::now() - t0, 20s);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("writing " + (out / "results.csv").string() + " failed: File too large"),
              std::string::npos) << r.output;
    EXPECT_NE(r.output.find("the file keeps every complete row written before"), std::string::npos) << r.output;
    const auto size = fs::file_size(out / "results.csv");
    EXPECT_LE(size, limit);
    EXPECT_GT(size, limit - 1000) << "cut back to the last complete row, not to the last flush";
    EXPECT_GT(expect_complete_rows(out / "results.csv", 0.01), 1000u);
    const auto summary = read_summary(out);
    EXPECT_EQ(summary["status"], "error");
    EXPECT_NE(summary["error"].get<std::string>().find("File too large"), std::string::npos);
    const auto pids = test::logged_tool_pids(r.output);
    EXPECT_EQ(pids.size(), 1u) << r.output;
    expect_nothing_left(pids);
}
