// adas-cosim sweep end to end through the real binary: run directories, summary rows, failures, GNU parallel,
// dry runs, the shortcuts' errors, termination.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <map>
#include <thread>

#include <nlohmann/json.hpp>

#include "../support/process.h"
#include "../support/results_csv.h"
#include "../support/test_system.h"

extern char** environ;

using namespace adas::test;
namespace fs = std::filesystem;

namespace {

/// summary.csv as rows of column → cell (cells may be quoted with "").
std::vector<std::map<std::string, std::string>> read_summary(const fs::path& file)
{
    auto cells_of = [](const std::string& line) {
        std::vector<std::string> cells{""};
        bool quoted = false;
        for (std::size_t i = 0; i < line.size(); ++i) {
            const char c = line[i];
            if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') cells.back() += '"', ++i;
            else if (c == '"') quoted = !quoted;
            else if (c == ',' && !quoted) cells.emplace_back();
            else cells.back() += c;
        }
        return cells;
    };
    std::ifstream in(file);
    std::string line;
    std::vector<std::map<std::string, std::string>> rows;
    if (!std::getline(in, line)) return rows;
    const auto head = cells_of(line);
    while (std::getline(in, line)) {
        const auto cells = cells_of(line);
        std::map<std::string, std::string> row;
        for (std::size_t i = 0; i < head.size() && i < cells.size(); ++i) row[head[i]] = cells[i];
        rows.push_back(row);
    }
    return rows;
}

/// chain.ssd's system (clock → gain → integrator, h = 10 ms, 1 s) with this build's FMUs.
fs::path write_chain(const temp_dir& d, double stop = 1.0)
{
    ssd_builder b;
    b.name = "chain";
    b.component("clock", "clock").component("gain", "gain", 1, {{"k", "2"}}).component("integrator", "integrator");
    b.connect("clock.time", "gain.u").connect("gain.y", "integrator.u");
    b.stop = stop;
    return b.write(d, "chain.ssd");
}

std::vector<std::string> run_dirs(const fs::path& out)
{
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(out))
        if (e.is_directory()) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

nlohmann::json read_json(const fs::path& file)
{
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

} // namespace

TEST(Sweep, HelpListsTheOptions)
{
    auto r = run_command(cosim() + " sweep --help");
    EXPECT_EQ(r.exit_code, 0);
    for (const char* o : {"--vary", "--seeds", "--weather", "--sc", "--quantum", "--jobs", "--emit-jobs", "--summarize",
                          "--dry-run", "--stop", "--param"})
        EXPECT_NE(r.output.find(o), std::string::npos) << o << "\n" << r.output;
    EXPECT_NE(run_command(cosim() + " --help").output.find("sweep"), std::string::npos);
}

TEST(Sweep, ThreeByTwoValuesWithTwoJobsGiveSixRunsAndTheirSummary)
{
    temp_dir d;
    const auto ssd = write_chain(d);
    const auto out = d / "out";
    auto r = run_command(cosim() + " sweep " + ssd.string() + " --vary gain.k=1,2,3 --vary integrator.x0=0,1 -j 2 --out " +
                         out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("[6/6]"), std::string::npos) << r.output;
    EXPECT_EQ(run_dirs(out), (std::vector<std::string>{"chain-k1-x0_0", "chain-k1-x0_1", "chain-k2-x0_0", "chain-k2-x0_1",
                                                       "chain-k3-x0_0", "chain-k3-x0_1"}));
    const auto rows = read_summary(out / "summary.csv");
    ASSERT_EQ(rows.size(), 6u);
    std::size_t i = 0;
    for (int k = 1; k <= 3; ++k)
        for (int x0 = 0; x0 <= 1; ++x0, ++i) {
            const auto& row = rows[i];
            const std::string name = "chain-k" + std::to_string(k) + "-x0_" + std::to_string(x0);
            EXPECT_EQ(row.at("run"), name);
            EXPECT_EQ(row.at("gain.k"), std::to_string(k));
            EXPECT_EQ(row.at("integrator.x0"), std::to_string(x0));
            EXPECT_EQ(row.at("status"), "ok");
            EXPECT_EQ(row.at("exit_code"), "0");
            EXPECT_EQ(row.at("steps"), "100");
            EXPECT_EQ(row.at("simulated_s"), "1");
            EXPECT_GT(std::stod(row.at("wall_s")), 0.0);
            EXPECT_FALSE(row.at("real_time_factor").empty());
            // The values reached the run: Jacobi gives x = k/2 · 0.9702 + x0 at 1 s (chain.ssd's analysis).
            const auto s = read_json(out / name / "summary.json");
            EXPECT_NEAR(s["final_values"]["integrator.x"].get<double>(), k * 0.4851 + x0, 1e-9) << name;
        }
    const auto md = read_text(out / "summary.md");
    EXPECT_NE(md.find("6 runs: 6 ok, 0 failed"), std::string::npos) << md;
    EXPECT_NE(md.find("| chain-k3-x0_1 | 3 | 1 | ok | 0 | 100 |"), std::string::npos) << md;
}

TEST(Sweep, AFailedRunIsRecordedAndTheOthersStillRun)
{
    temp_dir d;
    const auto ssd = write_chain(d);
    const auto out = d / "out";
    auto r = run_command(cosim() + " sweep " + ssd.string() + " --vary gain.k=1,oops,3 --param integrator.x0=10 --out " +
                         out.string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("chain-koops  failed"), std::string::npos) << r.output;
    const auto rows = read_summary(out / "summary.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].at("status"), "ok");
    EXPECT_EQ(rows[1].at("run"), "chain-koops");
    EXPECT_EQ(rows[1].at("status"), "failed");
    EXPECT_EQ(rows[1].at("exit_code"), "1");
    EXPECT_NE(rows[1].at("error").find("gain.k"), std::string::npos) << rows[1].at("error");
    EXPECT_EQ(rows[1].at("steps"), "");
    EXPECT_EQ(rows[2].at("status"), "ok");
    EXPECT_NE(read_text(out / "summary.md").find("3 runs: 2 ok, 1 failed"), std::string::npos);
    // --param reached every run: x = k/2 · 0.9702 + x0.
    for (int k : {1, 3})
        EXPECT_NEAR(read_json(out / ("chain-k" + std::to_string(k)) / "summary.json")["final_values"]["integrator.x"].get<double>(),
                    k * 0.4851 + 10, 1e-9);
}

TEST(Sweep, EmittedJobsUnderGnuParallelGiveTheSameSummary)
{
    ASSERT_EQ(run_command("parallel --version").exit_code, 0) << "GNU parallel is missing: run scripts/setup.sh";
    temp_dir d;
    const auto ssd = write_chain(d);
    const std::string lists = " --vary gain.k=1,oops,3 --vary integrator.x0=0,1";
    auto local = run_command(cosim() + " sweep " + ssd.string() + lists + " -j 2 --out " + (d / "local").string());
    ASSERT_EQ(local.exit_code, 1) << local.output;

    const auto jobs = d / "jobs.txt";
    auto emit = run_command(cosim() + " sweep " + ssd.string() + lists + " -j 2 --out " + (d / "par").string() +
                            " --emit-jobs " + jobs.string());
    ASSERT_EQ(emit.exit_code, 0) << emit.output;
    EXPECT_NE(emit.output.find("parallel --jobs 2"), std::string::npos) << emit.output;
    EXPECT_NE(emit.output.find("--sshlogin"), std::string::npos) << emit.output;
    EXPECT_NE(emit.output.find("sweep --summarize"), std::string::npos) << emit.output;
    EXPECT_FALSE(fs::exists(d / "par")) << "--emit-jobs runs nothing";
    const auto lines = read_text(jobs);
    EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 6);

    auto par = run_command("parallel --will-cite --jobs 2 :::: " + jobs.string());
    EXPECT_EQ(par.exit_code, 2) << "GNU parallel's exit code is the number of failed jobs\n" << par.output;
    auto sum = run_command(cosim() + " sweep --summarize " + (d / "par").string());
    EXPECT_EQ(sum.exit_code, 1) << sum.output;

    auto a = read_summary(d / "local" / "summary.csv"), b = read_summary(d / "par" / "summary.csv");
    ASSERT_EQ(a.size(), 6u);
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        // Everything but the timing.
        for (auto* row : {&a[i], &b[i]}) row->erase("wall_s"), row->erase("real_time_factor");
        EXPECT_EQ(a[i], b[i]) << "row " << i;
    }
    EXPECT_EQ(b[2].at("run"), "chain-koops-x0_0");
    EXPECT_EQ(b[2].at("status"), "failed");
}

TEST(Sweep, SummarizeNeedsRunDirectories)
{
    temp_dir d;
    auto r = run_command(cosim() + " sweep --summarize " + d.path().string());
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.output.find("no run directories"), std::string::npos) << r.output;
}

TEST(Sweep, DryRunPrintsTheRunsAndRunsNothing)
{
    temp_dir d;
    const auto ssd = write_chain(d);
    auto r = run_command(cosim() + " sweep " + ssd.string() + " --vary gain.k=1,2,3 --vary integrator.x0=0,1 --stop 0.5 " +
                         "--dry-run --out " + (d / "out").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("6 runs"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("chain-k2-x0_1"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("--stop 0.5 --param gain.k=2 --param integrator.x0=1\n"),
              std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(Sweep, ShortcutsSetTheirParametersOnTheSiblingScenarios)
{
    const std::string city = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/city_scd.ssd";
    temp_dir d;
    const auto out = d / "out";
    auto r = run_command(cosim() + " sweep " + city + " --seeds 1,2,3 --sc sca,scd --weather rain --quantum 100us,1ms "
                         "--dry-run --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("12 runs"), std::string::npos) << r.output;
    for (const auto& s : std::vector<std::string>{"city_sca-seed1-rain-q100us", "city_scd-seed3-rain-q1ms",
                          "/scenarios/city_sca.ssd --out", "--param traffic.seed=3 --param driver.seed=3", "vehicle.precipitation=10",
                          "vehicle.surface_friction=1", "vp.quantum=0.0001\n", "vp.quantum=0.001\n",
                          "--out " + (out / "city_scd-seed2-rain-q1ms").string() + " "})
        EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
    // Each run's VP outputs (vp_stats.json, traces) go into its --out by themselves (docs/master.md "Outputs").
    EXPECT_EQ(r.output.find("vp.stats_file"), std::string::npos) << r.output;
}

// Runs of one platform file at the same time (-j 2) keep their own VP outputs: each run directory has its vECU's
// task trace, CAN trace and vp_stats.json (of its own quantum), and nothing goes where the platform file points.
TEST(Sweep, ParallelVpRunsKeepTheirOwnOutputs)
{
    temp_dir d;
    std::ofstream(d / "p.json") << R"({"vecus": [{"name": "idle", "firmware": ")" << ADAS_TEST_FIRMWARE_DIR
                                << R"(/wfi_idle.elf", "uart": "none", "trace_file": "build/idle.trace.csv"}]})";
    ssd_builder b;
    b.name = "vp_sweep";
    b.stop = 0.02;
    b.base_step = "0.002";
    b.component("clock", "clock").component("vp", "vp");
    b.connect("clock.time", "vp.lane_d_left");
    const auto out = d / "out";
    const auto r = run_command(cosim() + " sweep " + b.write(d, "vp_sweep.ssd").string() + " --quantum 1ms,2ms -j 2" +
                               " --param vp.platform=" + (d / "p.json").string() + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(run_dirs(out), (std::vector<std::string>{"vp_sweep-q1ms", "vp_sweep-q2ms"}));
    for (const auto& [run, quantum] : {std::pair{"vp_sweep-q1ms", 0.001}, std::pair{"vp_sweep-q2ms", 0.002}}) {
        EXPECT_NEAR(read_json(out / run / "vp_stats.json")["quantum_s"].get<double>(), quantum, 1e-12) << run;
        EXPECT_GT(fs::file_size(out / run / "can0.log"), 0u) << run;
        EXPECT_EQ(adas::test::read_text(out / run / "idle.trace.csv").substr(0, 14), "time_ns,value\n") << run;
    }
    EXPECT_FALSE(fs::exists(d / "build")) << "the platform file's trace path was used";
}

TEST(Sweep, ScNamesTheModelInTheLoopAndTheScLetters)
{
    // --sc adas is the model-in-the-loop sibling (country_adas.ssd), not "country_scadas.ssd"; a letter names an SC.
    const std::string country = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/country_scd.ssd";
    temp_dir d;
    auto r = run_command(cosim() + " sweep " + country + " --sc adas,b,scd --dry-run --out " + (d / "out").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("3 runs"), std::string::npos) << r.output;
    for (const char* s : {"/scenarios/country_adas.ssd --out", "/scenarios/country_scb.ssd --out", "/scenarios/country_scd.ssd --out"})
        EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
    EXPECT_EQ(r.output.find("scadas"), std::string::npos) << r.output;
    // From the model-in-the-loop scenario the SC siblings are found too.
    r = run_command(cosim() + " sweep " + std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/country_adas.ssd --sc sca --dry-run");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("/scenarios/country_sca.ssd --out"), std::string::npos) << r.output;
}

TEST(Sweep, ShortcutsGiveClearErrors)
{
    temp_dir d;
    const auto chain = write_chain(d).string();
    const std::string city = std::string(ADAS_TEST_SOURCE_DIR) + "/scenarios/city_scd.ssd";
    const std::vector<std::pair<std::string, std::string>> cases{
        {city + " --sc sca,scx", "--sc scx: not a system configuration (use adas, sca, scb, scc or scd)"},
        {chain + " --sc sca", "_<sc>.ssd"},
        {chain + " --quantum 1ms", "'vp'"},
        {chain + " --seeds 1,2", "traffic.seed"},
        {chain + " --weather rain", "'vehicle'"},
        {city + " --weather fog", "named weather"},
        {chain + " --vary gain=1,2", "COMPONENT.PARAMETER"},
        {chain + " --vary nothere.k=1,2", "'nothere'"},
        {chain, "nothing to sweep"},
        {city + " --seeds 1,2 --vary traffic.seed=4", "two lists"},
    };
    for (const auto& [args, what] : cases) {
        auto r = run_command(cosim() + " sweep " + args + " --dry-run");
        EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
        EXPECT_NE(r.output.find(what), std::string::npos) << args << "\n" << r.output;
    }
}

TEST(Sweep, TerminationEndsTheRunningRunsAndStillWritesTheSummary)
{
    temp_dir d;
    const auto ssd = write_chain(d, 1e6); // 10^8 steps: runs until terminated
    const auto out = d / "out";
    const std::vector<std::string> args{cosim(), "sweep", ssd.string(), "--vary", "gain.k=1,2,3", "-j", "2",
                                        "--out", out.string()};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, (d / "sweep.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    pid_t pid = -1;
    ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    // Wait until both first runs are stepping (their results.csv has rows), then terminate the sweep.
    auto stepping = [&](const char* run) {
        std::ifstream in(out / run / "results.csv");
        std::string l;
        return std::getline(in, l) && std::getline(in, l);
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!(stepping("chain-k1") && stepping("chain-k2")) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(pid, SIGTERM);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    const auto log = read_text(d / "sweep.log");
    ASSERT_TRUE(WIFEXITED(status)) << log;
    EXPECT_EQ(WEXITSTATUS(status), 130) << log;
    EXPECT_NE(log.find("terminated"), std::string::npos) << log;
    EXPECT_FALSE(fs::exists(out / "chain-k3")) << "no new run starts after the signal";
    const auto rows = read_summary(out / "summary.csv");
    ASSERT_EQ(rows.size(), 2u) << log;
    for (const auto& row : rows) {
        EXPECT_EQ(row.at("status"), "cancelled") << row.at("run");
        // The run saw SIGTERM, stopped between steps and wrote its summary before it was reaped.
        EXPECT_EQ(row.at("exit_code"), "130") << row.at("run");
        const auto s = read_json(out / row.at("run") / "summary.json");
        EXPECT_EQ(s["status"], "error");
        EXPECT_NE(s["error"].get<std::string>().find("interrupted"), std::string::npos);
    }
}
