// End to end through the real adas-cosim binary: run, inspect, exit codes, files left behind.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "../support/process.h"
#include "../support/test_system.h"

using namespace adas::test;

namespace {

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file)
{
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(file);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

nlohmann::json read_json(const std::filesystem::path& file)
{
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

/// A system of one clock, 10 ms steps for `stop` seconds, written into `d`; returns the .ssd.
std::filesystem::path clock_system(const temp_dir& d, double stop)
{
    ssd_builder b;
    b.component("clock", "clock");
    b.stop = stop;
    b.base_step = "0.01";
    return b.write(d);
}

} // namespace

TEST(Cli, HelpListsTheCommands)
{
    auto r = run_command(cosim() + " --help");
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_NE(r.output.find("run"), std::string::npos);
    EXPECT_NE(r.output.find("inspect"), std::string::npos);
    auto rr = run_command(cosim() + " run --help");
    EXPECT_EQ(rr.exit_code, 0);
    EXPECT_NE(rr.output.find("--algorithm"), std::string::npos);
}

TEST(Cli, ExampleChainReproducesTheAnalyticResult)
{
    temp_dir d;
    const std::string ssd = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/examples/chain.ssd";
    auto r = run_command(cosim() + " run " + ssd + " --out " + d.path().string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto rows = read_csv(d / "results.csv");
    ASSERT_GE(rows.size(), 2u);
    const auto& head = rows.front();
    EXPECT_EQ(head.front(), "time");
    auto col = std::find(head.begin(), head.end(), "integrator.x");
    ASSERT_NE(col, head.end()) << "columns: " << rows.front().size();
    const auto& last = rows.back();
    const double t = std::stod(last.front());
    const double x = std::stod(last[static_cast<std::size_t>(col - head.begin())]);
    EXPECT_NEAR(t, 1.0, 1e-12);
    // Jacobi, h = 0.01, 100 steps: x = h²(n−1)(n−2) = 0.9702 (continuous: t² = 1).
    EXPECT_NEAR(x, 0.9702, 1e-9);
    auto s = read_json(d / "summary.json");
    EXPECT_EQ(s["status"], "ok");
    EXPECT_EQ(s["steps"], 100);
    EXPECT_NEAR(s["simulated_s"].get<double>(), 1.0, 1e-12);
    EXPECT_GT(s["wall_s"].get<double>(), 0.0);
    EXPECT_TRUE(s["fmus"].contains("gain"));
    EXPECT_EQ(s["fmus"]["gain"]["steps"], 100);
    EXPECT_NEAR(s["final_values"]["integrator.x"].get<double>(), 0.9702, 1e-9);
}

TEST(Cli, ScheduleAndIsolateAreCheckedAndReported)
{
    temp_dir d;
    const std::string ssd = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/examples/chain.ssd";
    auto r = run_command(cosim() + " run " + ssd + " --out " + (d / "inline").string() + " -q --schedule inline");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto s = read_json(d / "inline" / "summary.json");
    for (const char* fmu : {"clock", "gain", "integrator"}) EXPECT_EQ(s["fmus"][fmu]["schedule"], "inline") << fmu;
    r = run_command(cosim() + " run " + ssd + " --out " + (d / "overlap").string() + " -q --schedule overlap --threads 2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    s = read_json(d / "overlap" / "summary.json");
    for (const char* fmu : {"clock", "gain", "integrator"}) EXPECT_EQ(s["fmus"][fmu]["schedule"], "overlapped") << fmu;
    EXPECT_EQ(read_csv(d / "inline" / "results.csv"), read_csv(d / "overlap" / "results.csv"));

    r = run_command(cosim() + " run " + ssd + " --out " + (d / "bad").string() + " -q --schedule parallel");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("--schedule"), std::string::npos) << r.output;
    r = run_command(cosim() + " run " + ssd + " --out " + (d / "bad").string() + " -q --isolate traffic");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("--isolate traffic: the system has no component 'traffic' (it has: clock, gain, integrator"),
              std::string::npos)
        << r.output;
}

TEST(Cli, VersionNamesTheHeapAllocatorInUse)
{
    const auto r = run_command(cosim() + " --version");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const bool jemalloc = r.output.find("heap allocator: jemalloc") != std::string::npos;
    EXPECT_TRUE(jemalloc || r.output.find("heap allocator: glibc malloc") != std::string::npos) << r.output;
    // What the binary says is what its process maps.
    const auto maps = run_command("ldd " + cosim());
    EXPECT_EQ(maps.output.find("libjemalloc") != std::string::npos, jemalloc) << maps.output;
}

TEST(Cli, ThirdPartyStyleFmuReproducesItsOwnResult)
{
    // dahlquist is written like another tool's export (no shared code with our framework): x' = -k x by forward
    // Euler over each communication step, so x_n = (1 - k h)^n.
    temp_dir d;
    ssd_builder b;
    b.component("dq", "dahlquist", 1, {{"k", "0.5"}});
    b.stop = 2.0;
    b.base_step = "0.1";
    auto ssd = b.write(d);
    auto r = run_command(cosim() + " run " + ssd.string() + " --out " + (d / "out").string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto rows = read_csv(d / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 22u); // header + t = 0 … 2 s
    for (std::size_t n = 0; n + 1 < rows.size(); ++n) {
        const double x = std::stod(rows[n + 1][1]);
        EXPECT_NEAR(x, std::pow(1 - 0.5 * 0.1, static_cast<double>(n)), 1e-12) << "row " << n;
    }
}

TEST(Cli, FailingRunExitsNonZeroAndKeepsEveryCompletedStep)
{
    temp_dir d;
    ssd_builder b;
    b.component("clock", "clock").component("bad", "failer", 1, {{"fail_at", "0.3"}});
    b.stop = 1.0;
    b.base_step = "0.01";
    auto ssd = b.write(d);
    auto r = run_command(cosim() + " run " + ssd.string() + " --out " + (d / "out").string() + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("bad"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fmi2DoStep"), std::string::npos) << r.output;
    auto rows = read_csv(d / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 1u + 31u) << "header, t=0, and 30 completed steps";
    EXPECT_NEAR(std::stod(rows.back().front()), 0.30, 1e-12);
    auto s = read_json(d / "out" / "summary.json");
    EXPECT_EQ(s["status"], "error");
    EXPECT_NE(s["error"].get<std::string>().find("fmi2DoStep"), std::string::npos);
}

TEST(Cli, ASummaryThatCannotBeWrittenFailsTheRunAndKeepsTheResults)
{
    temp_dir d;
    const auto ssd = clock_system(d, 0.1);
    std::filesystem::create_directories(d / "out" / "summary.json"); // a directory where the file should go
    auto r = run_command(cosim() + " run " + ssd.string() + " --out " + (d / "out").string() + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write the run summary " + (d / "out" / "summary.json").string()), std::string::npos)
        << r.output;
    EXPECT_EQ(read_csv(d / "out" / "results.csv").size(), 1u + 11u) << "the results are complete";

    // After a failed run the message carries the run's own error too.
    ssd_builder f;
    f.component("clock", "clock").component("bad", "failer", 1, {{"fail_at", "0.05"}});
    f.stop = 0.1;
    f.base_step = "0.01";
    r = run_command(cosim() + " run " + f.write(d, "failing.ssd").string() + " --out " + (d / "out").string() + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write the run summary"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("the run itself failed: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("fmi2DoStep"), std::string::npos) << r.output;
}

TEST(Cli, AFileSizeLimitFromTheFirstWriteIsAnErrorNotSigxfsz)
{
    // ulimit -f 0: not even the unpacked FMU fits. The master used to die of SIGXFSZ there (it ignored the
    // signal only once the run had started); now the write error names the file.
    temp_dir d;
    const auto ssd = clock_system(d, 0.1);
    auto r = run_command("sh -c 'ulimit -f 0; exec " + cosim() + " run " + ssd.string() + " --out " + (d / "out").string() + " -q'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("(File too large)"), std::string::npos) << r.output;
}

TEST(Cli, BadInputsGiveClearErrors)
{
    temp_dir d;
    {
        std::ofstream(d / "broken.ssd") << "<ssd:SystemStructureDescription version=\"1.0\">\n<ssd:System name=\"x\">\n";
        auto r = run_command(cosim() + " run " + (d / "broken.ssd").string() + " --out " + (d / "o1").string());
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_NE(r.output.find("broken.ssd"), std::string::npos) << r.output;
    }
    {
        auto r = run_command(cosim() + " run " + (d / "missing.ssd").string());
        EXPECT_NE(r.exit_code, 0);
        EXPECT_NE(r.output.find("missing.ssd"), std::string::npos) << r.output;
    }
    {
        ssd_builder b;
        b.component("g", "gain");
        auto ssd = b.write(d, "g.ssd");
        auto r = run_command(cosim() + " run " + ssd.string() + " --param g.k=oops --out " + (d / "o2").string());
        EXPECT_EQ(r.exit_code, 1);
        EXPECT_NE(r.output.find("g.k"), std::string::npos) << r.output;
    }
}

TEST(Cli, StartValuesMustBeFiniteAndWithinTheirRange)
{
    // --param gain.k=1e999 used to run to the end with inf in the results and status ok.
    temp_dir d;
    ssd_builder b;
    b.component("g", "gain").component("q", "dahlquist");
    const auto ssd = b.write(d, "g.ssd");
    const std::vector<std::pair<std::string, std::string>> cases{
        {"g.k=1e999", "--param 'g.k=1e999': g.k: '1e999' is beyond the range of a double; give a finite value"},
        {"g.k=-inf", "'-inf' is beyond the range of a double"},
        {"g.k=nan", "'nan' is not a number; give a finite value"},
        // dahlquist's k has declaredType DecayRate, whose min is 0.
        {"q.k=-0.5", "--param 'q.k=-0.5': q.k: -0.5 is below the variable's min 0 (its range is [0, inf])"},
    };
    for (const auto& [param, message] : cases) {
        auto r = run_command(cosim() + " run " + ssd.string() + " --param " + param + " --out " + (d / "o").string() + " -q");
        EXPECT_EQ(r.exit_code, 1) << param << "\n" << r.output;
        EXPECT_NE(r.output.find(message), std::string::npos) << param << "\n" << r.output;
    }
    auto ok = run_command(cosim() + " run " + ssd.string() + " --param g.k=1e300 --param q.k=0 --out " + (d / "o").string() + " -q");
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
}

TEST(Cli, NumericOptionsSayWhatToWrite)
{
    temp_dir d;
    const auto ssd = clock_system(d, 0.1);
    const std::string run = cosim() + " run " + ssd.string() + " --out " + (d / "o").string() + " -q ";
    auto r = run_command(run + "--decimate 0");
    EXPECT_NE(r.exit_code, 0);
    EXPECT_NE(r.output.find("'0' is not a whole number >= 1"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("1.79769"), std::string::npos) << r.output; // CLI11's range of a double
    r = run_command(run + "--speed 0 --realtime");
    EXPECT_NE(r.output.find("'0' is not a number greater than 0"), std::string::npos) << r.output;
    r = run_command(run + "--step 1e-12");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("--step: invalid duration '1e-12': shorter than 1 ns, the resolution of simulated time"),
              std::string::npos)
        << r.output;
    r = run_command(run + "--step 0");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("--step 0: the base step must be at least 1 ns"), std::string::npos) << r.output;
    r = run_command(run + "--step 1e12");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("longer than simulated time can count"), std::string::npos) << r.output;
}

TEST(Cli, AStopShorterThanAComponentsStepSaysSo)
{
    // --stop 0.01 with a component stepping every 20 ms used to fail in the tool with a message about its
    // stepMultiple; the master now names the stop time and the step it has to cover (issue 21, finding 6).
    temp_dir d;
    ssd_builder b;
    b.component("clock", "clock").component("slow", "gain", 10);
    b.base_step = "0.002";
    const auto ssd = b.write(d);
    auto r = run_command(cosim() + " run " + ssd.string() + " --stop 0.01 --out " + (d / "o").string() + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("the run (0.01 s) is shorter than one step of component 'slow' (0.02 s = stepMultiple 10 x "
                            "base step 0.002 s): give a stop time of at least 0.02 s"),
              std::string::npos)
        << r.output;
    r = run_command(cosim() + " run " + ssd.string() + " --stop 0.02 --out " + (d / "o").string() + " -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(Cli, ProgressLinesWhenStderrIsNotATerminal)
{
    // A log file (here a pipe) gets a plain progress line every --progress seconds instead of silence; the run is
    // paced to take about a second of wall time so that lines are due.
    temp_dir d;
    const auto ssd = clock_system(d, 2.0);
    auto r = run_command(cosim() + " run " + ssd.string() + " --out " + (d / "o").string() +
                         " --realtime --speed 2 --progress 0.2");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("adas-cosim: t="), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/2.000 s ("), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("real-time factor"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find('\r'), std::string::npos) << "no terminal bar redraws in a log";
    auto quiet = run_command(cosim() + " run " + ssd.string() + " --out " + (d / "o").string() + " --progress 0");
    ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
    EXPECT_EQ(quiet.output.find("adas-cosim: t="), std::string::npos) << quiet.output;
}

TEST(Cli, StepMultipleOverridesTheSsdAndNamesBadComponents)
{
    temp_dir d;
    const std::string ssd = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/examples/chain.ssd";
    auto r = run_command(cosim() + " run " + ssd + " --step-multiple gain=5 --out " + d.path().string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto s = read_json(d / "summary.json");
    EXPECT_EQ(s["fmus"]["gain"]["step_multiple"], 5);
    EXPECT_EQ(s["fmus"]["gain"]["steps"], 20); // 100 base steps of 0.01 s, gain every 5th
    EXPECT_EQ(s["steps"], 100);
    auto bad = run_command(cosim() + " run " + ssd + " --step-multiple nosuch=5 --out " + (d / "o").string() + " -q");
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("no component 'nosuch'"), std::string::npos) << bad.output;
    EXPECT_NE(bad.output.find("gain"), std::string::npos) << bad.output; // the names it has
    auto zero = run_command(cosim() + " run " + ssd + " --step-multiple gain=0 --out " + (d / "o").string() + " -q");
    EXPECT_EQ(zero.exit_code, 1);
    EXPECT_NE(zero.output.find("N >= 1"), std::string::npos) << zero.output;
}

TEST(Cli, FmuPathsAreRelativeToTheScenarioAndAMissingOneNamesTheScenarioLine)
{
    // A relative source is found next to the .ssd whatever the working directory (here /), and a missing one is
    // reported with the .ssd, the line of its component and the path it was looked for at.
    temp_dir d;
    std::filesystem::create_directories(d / "fmus");
    std::filesystem::copy_file(fmu("gain"), d / "fmus" / "gain.fmu");
    ssd_builder b;
    b.component("g", "gain");
    b.comps[0].fmu = "fmus/gain.fmu";
    b.stop = 0.1;
    const auto ssd = b.write(d, "relative.ssd");
    const auto ok = run_command("cd / && " + cosim() + " run " + ssd.string() + " -q --out " + (d / "o1").string());
    EXPECT_EQ(ok.exit_code, 0) << ok.output;

    b.component("h", "gain");
    b.comps[1].fmu = "fmus/missing.fmu";
    const auto bad_ssd = b.write(d, "missing.ssd");
    const auto bad = run_command("cd / && " + cosim() + " run " + bad_ssd.string() + " -q --out " + (d / "o2").string());
    EXPECT_EQ(bad.exit_code, 1) << bad.output;
    // The second component's element is on line 11 of what ssd_builder writes.
    const std::string expected = bad_ssd.string() + ":11: component 'h': " + (d / "fmus" / "missing.fmu").string() +
                                 ": no such file or directory";
    EXPECT_NE(bad.output.find(expected), std::string::npos) << "expected: " << expected << "\n" << bad.output;
}

namespace {

/// What is in `dir` (names only), sorted.
std::vector<std::string> entries(const std::filesystem::path& dir)
{
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::string joined(const std::vector<std::string>& v)
{
    std::string s;
    for (const auto& x : v) s += x + " ";
    return s;
}

} // namespace

TEST(Cli, NoTemporaryDirectoryRemainsAfterAFailedRun)
{
    // The unpacked FMUs and the FIP tool's socket directory (mass.fmu) live under the run's root in TMPDIR,
    // removed on the error path too; they used to stay behind (7 after one kill, 103 MB over a dozen runs).
    temp_dir d;
    std::filesystem::create_directories(d / "tmp");
    ssd_builder b;
    b.component("mass", "mass").component("bad", "failer", 1, {{"fail_at", "0.05"}});
    b.stop = 0.1;
    const auto ssd = b.write(d);
    auto r = run_command("TMPDIR=" + (d / "tmp").string() + " " + cosim() + " run " + ssd.string() + " --out " +
                         (d / "o").string() + " -q");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("fmi2DoStep"), std::string::npos) << r.output;
    EXPECT_TRUE(entries(d / "tmp").empty()) << joined(entries(d / "tmp"));
}

TEST(Cli, TheNextRunRemovesWhatAKilledMasterLeft)
{
    temp_dir d;
    std::filesystem::create_directories(d / "tmp");
    ssd_builder b;
    b.component("mass", "mass").component("clock", "clock");
    b.stop = 600;
    const auto ssd = b.write(d);
    const std::string env = "TMPDIR=" + (d / "tmp").string() + " ";
    // A paced run in the background, killed with SIGKILL once its root and the tool's directory exist.
    auto started = run_command("sh -c '" + env + "exec " + cosim() + " run " + ssd.string() + " --realtime --out " +
                               (d / "long").string() + " -q > " + (d / "long.log").string() + " 2>&1 & echo $!'");
    const pid_t pid = static_cast<pid_t>(std::stol(started.output));
    auto root_with_tool = [&] {
        for (const auto& e : std::filesystem::directory_iterator(d / "tmp"))
            for (const auto& inner : std::filesystem::directory_iterator(e.path()))
                if (inner.path().filename().string().rfind("fip-", 0) == 0) return true;
        return false;
    };
    bool seen = false;
    for (int i = 0; i < 1000 && !seen; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        std::error_code ec;
        seen = std::filesystem::exists(d / "long" / "results.csv", ec) && root_with_tool();
    }
    ::kill(pid, SIGKILL);
    ASSERT_TRUE(seen) << "the run never started: " << joined(entries(d / "tmp"));
    for (int i = 0; i < 500 && ::kill(pid, 0) == 0 && std::filesystem::exists("/proc/" + std::to_string(pid) + "/exe"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    ASSERT_EQ(entries(d / "tmp").size(), 1u) << "the killed run's root is left: " << joined(entries(d / "tmp"));
    EXPECT_EQ(entries(d / "tmp").front().rfind("adas-run-" + std::to_string(pid) + "-", 0), 0u) << joined(entries(d / "tmp"));

    auto r = run_command(env + cosim() + " run " + clock_system(d, 0.1).string() + " --out " + (d / "o").string() + " -q");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(entries(d / "tmp").empty()) << joined(entries(d / "tmp"));
}

TEST(Cli, OutOfDescriptorsIsReportedAsSuchNotAsTheToolsFault)
{
    // With very few file descriptors the master's own epoll/eventfd failed and was reported as "the tool 'mass'
    // broke the FIP protocol". Whatever limit: a run either works or says the master is out of descriptors.
    temp_dir d;
    ssd_builder b;
    b.component("mass", "mass").component("clock", "clock");
    b.stop = 0.05;
    const auto ssd = b.write(d);
    int failed = 0;
    for (int n = 6; n <= 24; n += 2) {
        auto r = run_command("sh -c 'ulimit -n " + std::to_string(n) + "; exec " + cosim() + " run " + ssd.string() +
                             " --out " + (d / "o").string() + " -q'");
        EXPECT_EQ(r.output.find("broke the FIP protocol"), std::string::npos) << "ulimit -n " << n << "\n" << r.output;
        if (r.exit_code == 0) continue;
        ++failed;
        EXPECT_EQ(r.exit_code, 1) << "ulimit -n " << n << "\n" << r.output;
        // The master's own failure says "(its limit, ulimit -n, is N)", any other the hint at its last line.
        EXPECT_TRUE(r.output.find("out of file descriptors (its limit, ulimit -n, is " + std::to_string(n) + ")") !=
                        std::string::npos ||
                    r.output.find("out of file descriptors: the limit (ulimit -n) is " + std::to_string(n)) !=
                        std::string::npos)
            << "ulimit -n " << n << "\n" << r.output;
    }
    EXPECT_GT(failed, 0) << "no limit was low enough to fail: the test checks nothing";
}

TEST(Cli, InspectPrintsTheVariables)
{
    auto r = run_command(cosim() + " inspect " + fmu("counter"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    for (const char* s : {"count", "Integer", "output", "enable", "Boolean", "label", "String", "prefix", "input", "GUID"})
        EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
    auto bad = run_command(cosim() + " inspect /nonexistent.fmu");
    EXPECT_NE(bad.exit_code, 0);
}

TEST(Cli, RealtimePacingTakesAtLeastTheSimulatedTime)
{
    temp_dir d;
    const auto ssd = clock_system(d, 0.3);
    auto r = run_command(cosim() + " run " + ssd.string() + " --realtime --out " + (d / "o").string() + " -q");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    auto s = read_json(d / "o" / "summary.json");
    // Pacing sleeps until wall time reaches simulated time: the wall time cannot be shorter.
    EXPECT_GE(s["wall_s"].get<double>(), 0.29);
    EXPECT_TRUE(s.contains("realtime_overruns"));
}

TEST(Cli, LiveOnATakenPortExitsWithTheErrorInTheSummary)
{
    // The port is taken by a socket of this test (loopback, a port the system picked).
    const int taken = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(taken, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof a;
    ASSERT_EQ(::bind(taken, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0);
    ASSERT_EQ(::listen(taken, 1), 0);
    ASSERT_EQ(::getsockname(taken, reinterpret_cast<sockaddr*>(&a), &len), 0);
    const int port = ntohs(a.sin_port);

    temp_dir d;
    ssd_builder b;
    b.component("g", "gain");
    const auto ssd = b.write(d, "g.ssd");
    const auto r = run_command(cosim() + " run " + ssd.string() + " --stop 0.01 --live " + std::to_string(port) +
                               " --out " + (d / "o").string());
    ::close(taken);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("--live 0"), std::string::npos) << r.output; // says what to do
    ASSERT_TRUE(std::filesystem::exists(d / "o" / "summary.json")) << r.output;
    const auto s = read_json(d / "o" / "summary.json");
    EXPECT_EQ(s["status"], "error");
    EXPECT_NE(s.value("error", "").find(std::to_string(port)), std::string::npos) << s.dump();
    EXPECT_EQ(s["steps"], 0);
}

TEST(Cli, LiveWithoutAPortBeforeTheSystemFileTakesTheDefaultPort)
{
    // `--live a.ssd --stop …`: the file is the system, not --live's optional port. The run gets as far as the
    // server, which cannot listen on an address that does not exist (so no port of the machine is taken).
    temp_dir d;
    ssd_builder b;
    b.component("g", "gain");
    const auto ssd = b.write(d, "g.ssd");
    const auto r = run_command(cosim() + " run --live " + ssd.string() + " --stop 0.01 --live-address 256.0.0.1 --out " +
                               (d / "o").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("256.0.0.1:8080"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("--live:"), std::string::npos) << r.output; // no CLI11 complaint about the port
}
