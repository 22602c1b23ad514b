// Misbehaving firmware (docs/failure.md): a guest fault in the middle of a co-simulation, an ECU hung with its
// interrupts masked (busy loop and WFI), a babbling node flooding the CAN bus. A fault ends the run with the vECU's
// name and PC, every completed step in results.csv and no process left; a hung ECU or a flooded bus is not an error
// of the simulation: it runs on to its time limit (simulated time advances with the instructions executed), and
// the statistics show what happened.
#include <gtest/gtest.h>

#include <dirent.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adas/vp/cpu.h"
#include "adas/vp/elf_loader.h"
#include "support/process.h"
#include "support/test_system.h"
#include "vp_test_support.h"

using namespace adas;
using adas::test::run_command;
namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

std::string vp_run() { return std::string(ADAS_TEST_BIN_DIR) + "/vp-run"; }
std::string fw(const std::string& name) { return adas::vp::test::firmware(name).string(); }

nlohmann::json read_json(const fs::path& file)
{
    std::ifstream in(file);
    return nlohmann::json::parse(in);
}

/// results.csv: a header and complete rows, one per 2 ms base step from t = 0; returns the rows (header included).
std::vector<std::vector<std::string>> read_complete_rows(const fs::path& file)
{
    std::vector<std::vector<std::string>> rows;
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
        if (!rows.empty()) {
            EXPECT_EQ(cells.size(), rows[0].size()) << line;
            EXPECT_NEAR(std::stod(cells.at(0)), 0.002 * static_cast<double>(rows.size() - 1), 1e-9) << line;
        }
        rows.push_back(cells);
    }
    return rows;
}

/// Processes whose parent is this test (orphans come back here: the test is a child sub-reaper).
std::vector<pid_t> my_children()
{
    std::vector<pid_t> out;
    DIR* d = ::opendir("/proc");
    while (dirent* e = d ? ::readdir(d) : nullptr) {
        char* end = nullptr;
        const long pid = std::strtol(e->d_name, &end, 10);
        if (!end || *end || pid <= 0) continue;
        std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
        std::string line;
        if (!std::getline(stat, line) || line.rfind(')') == std::string::npos) continue;
        std::istringstream rest(line.substr(line.rfind(')') + 2));
        char state = 0;
        long ppid = 0;
        rest >> state >> ppid;
        if (ppid == ::getpid()) out.push_back(static_cast<pid_t>(pid));
    }
    if (d) ::closedir(d);
    return out;
}

/// The vp tool adas-cosim started (the adapter logs "started tool pid N" with --fmu-log) is gone — or it ran
/// inside adas-cosim (in-process, the default) — and nothing was orphaned.
void expect_nothing_left(const std::string& output)
{
    std::smatch m;
    if (std::regex_search(output, m, std::regex("started tool pid ([0-9]+)"))) {
        const pid_t tool = static_cast<pid_t>(std::stol(m[1]));
        EXPECT_NE(::kill(tool, 0), 0) << "the vp tool " << tool << " still runs";
    } else {
        EXPECT_NE(output.find("loaded the tool 'vp' (in-process"), std::string::npos) << output;
    }
    for (pid_t orphan : my_children()) {
        ADD_FAILURE() << "orphan process " << orphan;
        ::kill(orphan, SIGKILL);
        ::waitpid(orphan, nullptr, 0);
    }
}

/// Runs clock → vp (lane_d_left) for `stop` s with a platform of `vecus` (name, firmware) and `extra` arguments of
/// adas-cosim run; returns the output.
adas::test::command_result run_vp_fmu(const adas::test_support::temp_dir& d,
                                      const std::vector<std::pair<std::string, std::string>>& vecus, double stop,
                                      const std::string& quantum = "1ms", const std::string& extra = {})
{
    std::ofstream platform(d / "platform.json");
    platform << R"({"quantum": ")" << quantum << R"(", "vecus": [)";
    for (std::size_t i = 0; i < vecus.size(); ++i)
        platform << (i ? "," : "") << R"({"name": ")" << vecus[i].first << R"(", "firmware": ")" << fw(vecus[i].second)
                 << R"(", "uart": {"file": ")" << (d / (vecus[i].first + ".uart")).string() << R"(", "console": false}})";
    platform << "]}";
    platform.close();
    adas::test::ssd_builder b;
    b.name = "vp_fault";
    b.stop = stop;
    b.base_step = "0.002";
    b.component("clock", "clock").component("vp", "vp");
    b.connect("clock.time", "vp.lane_d_left");
    return run_command(adas::test::cosim() + " run " + b.write(d).string() + " -q --fmu-log --out " +
                       (d / "out").string() + " --param vp.platform=" + (d / "platform.json").string() +
                       " --param vp.lka_mode=1 --param vp.stats_file=" + (d / "stats.json").string() + " " + extra);
}

class VpFaults : public ::testing::Test {
protected:
    void SetUp() override { ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0); }
};

} // namespace

TEST_F(VpFaults, FirmwareFaultInACoSimulationStopsTheRunWithTheVecuAndPc)
{
  // The VP in adas-cosim's process (the default) and as a process of its own: the same report.
  for (const char* isolate : {"", "--isolate vp"}) {
    SCOPED_TRACE(*isolate ? "tool process" : "in-process");
    adas::vp::test::temp_dir d;
    const auto image = adas::vp::load_elf(adas::vp::test::firmware("fault_late"));
    const auto t0 = clock_type::now();
    const auto r = run_vp_fmu(d, {{"brake_ecu", "fault_late"}}, 1.0, "1ms", isolate);
    if (*isolate) {
        EXPECT_NE(r.output.find("started tool pid"), std::string::npos) << r.output;
    }
    EXPECT_LT(clock_type::now() - t0, 30s);
    EXPECT_EQ(r.exit_code, 1) << r.output;
    // The data abort comes 20 ms into the run, in the step [20 ms, 22 ms].
    EXPECT_NE(r.output.find("FMU 'vp': fmi2DoStep failed at t=0.02 s with fmi2Error"), std::string::npos) << r.output;
    char pc[64];
    std::snprintf(pc, sizeof pc, "brake_ecu: data abort at PC 0x%08x", image.symbol("fault_insn"));
    EXPECT_NE(r.output.find(pc), std::string::npos) << r.output;
    const auto rows = read_complete_rows(d / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 1u + 11u) << "header, t = 0 and the 10 steps completed before the fault";
    const auto summary = read_json(d / "out" / "summary.json");
    EXPECT_EQ(summary["status"], "error");
    EXPECT_NE(summary["error"].get<std::string>().find(pc), std::string::npos);
    std::stringstream uart;
    uart << std::ifstream(d / "out" / "brake_ecu.uart").rdbuf(); // the platform's UART file, in the run's folder
    EXPECT_NE(uart.str().find("about to fault"), std::string::npos) << "the UART file is kept: " << uart.str();
    expect_nothing_left(r.output);
  }
}

TEST_F(VpFaults, EcuHungWithInterruptsMaskedRunsOnToTheTimeLimit)
{
    for (const char* firmware : {"irq_off_spin", "irq_off_wfi"}) {
        SCOPED_TRACE(firmware);
        adas::vp::test::temp_dir d;
        const auto t0 = clock_type::now();
        const auto r = run_command(vp_run() + " --time 50ms --stats-json " + (d / "s.json").string() + " " + fw(firmware));
        EXPECT_LT(clock_type::now() - t0, 30s);
        EXPECT_EQ(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find("irq_off_loop: 5 ticks, masking interrupts for good"), std::string::npos) << r.output;
        EXPECT_EQ(r.output.find("a tick with interrupts masked"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("t = 0.050000 s simulated"), std::string::npos) << r.output;
        const auto s = read_json(d / "s.json");
        ASSERT_EQ(s["vecus"].size(), 1u);
        EXPECT_EQ(s["vecus"][0]["state"], "running");
        EXPECT_NEAR(s["vecus"][0]["simulated_s"].get<double>(), 0.05, 1e-3);
        // Idle only in the first 5 ms (WFI between ticks). After the mask the core is busy: the busy loop burns its
        // budget, and WFI returns at once while the masked timer interrupt is pending, as on an ARM core.
        EXPECT_LT(s["vecus"][0]["idle_share"].get<double>(), 0.2);
        EXPECT_GT(s["vecus"][0]["instructions"].get<std::uint64_t>(), 100000u);
    }
}

TEST_F(VpFaults, BabblingNodeSaturatesTheBusAndStarvesTheResidualBus)
{
    // can_flood sends 0x001 back to back; the residual bus's frames (0x200 ..) and the LKA echo's answers lose every
    // arbitration. The run goes on to its stop time; the starved frames count as overruns and the outputs keep
    // their start values. The quantum is shorter than a frame (≈ 260 µs): a vECU's transmit mailboxes are refilled
    // from its firmware only at quantum boundaries, so with 1 ms its three mailboxes hold only ≈ 75 % of the bus.
    adas::vp::test::temp_dir d;
    const auto r = run_vp_fmu(d, {{"lka", "can_echo_lka"}, {"babbler", "can_flood"}}, 0.1, "100us");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const auto rows = read_complete_rows(d / "out" / "results.csv");
    ASSERT_EQ(rows.size(), 1u + 51u);
    const auto col = std::find(rows[0].begin(), rows[0].end(), "vp.steer_adas") - rows[0].begin();
    ASSERT_LT(static_cast<std::size_t>(col), rows[0].size());
    for (std::size_t i = 1; i < rows.size(); ++i) EXPECT_EQ(std::stod(rows[i][static_cast<std::size_t>(col)]), 0.0);
    const auto s = read_json(d / "stats.json");
    EXPECT_GT(s["can"]["load"].get<double>(), 0.95);
    EXPECT_GT(s["can"]["frames"].get<std::uint64_t>(), 300u) << "0.1 s of back-to-back frames at 500 kbit/s";
    EXPECT_EQ(s["can"]["rbs"]["frames_received"], 0);
    EXPECT_GT(s["can"]["rbs"]["overruns"].get<std::uint64_t>(), 0u);
    EXPECT_EQ(read_json(d / "out" / "summary.json")["status"], "ok");
    expect_nothing_left(r.output);
}

// /dev/full fails every write with ENOSPC, as a full disk does (a file size limit fails with EFBIG, handled alike).
TEST_F(VpFaults, AnOutputFileThatCannotBeWrittenStopsVpRunNamingIt)
{
    adas::vp::test::temp_dir d;
    std::ofstream(d / "p.json") << R"({"vecus": [{"name": "talker", "firmware": ")" << fw("hello")
                                << R"(", "uart": {"file": "/dev/full", "console": false}}]})";
    auto r = run_command(vp_run() + " -q --time 10ms " + (d / "p.json").string());
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("talker: writing the UART output file /dev/full failed"), std::string::npos) << r.output;
    r = run_command(vp_run() + " -q --time 50ms --can-trace /dev/full " + fw("can_flood"));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("CAN bus can0: writing the trace file /dev/full failed"), std::string::npos) << r.output;
}

TEST_F(VpFaults, AFileSizeLimitIsAWriteErrorNotSigxfsz)
{
    // ulimit -f 0: the UART console (stdout, a file here) cannot take a byte. vp-run used to die of SIGXFSZ or to
    // exit 0 with the output lost; now it says what failed (stderr is a pipe, which the limit does not cover).
    adas::vp::test::temp_dir d;
    auto r = run_command("sh -c 'ulimit -f 0; exec " + vp_run() + " -q --time 10ms " + fw("hello") + " > " +
                         (d / "console.txt").string() + "'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("writing the UART console output (standard output) failed"), std::string::npos) << r.output;
    r = run_command("sh -c 'ulimit -f 0; exec " + vp_run() + " -q --time 10ms --stats-json " + (d / "s.json").string() +
                    " " + fw("hello") + " > /dev/null'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot write the statistics file " + (d / "s.json").string()), std::string::npos) << r.output;
}

TEST_F(VpFaults, AnAddressSpaceLimitTooLowForTheCpuNamesMemory)
{
    // libunicorn used to print "Could not allocate dynamic translator buffer" and exit when it could not reserve its
    // translation buffer, nothing saying that memory was the cause. 2.0.1 reserves 1 GiB whatever it is told;
    // >= 2.1 takes the size the platform asks for ("translation_buffer", default: sized to the firmware).
    adas::vp::test::temp_dir d;
    const bool sized = adas::vp::libunicorn_sizes_translation_buffer();
    std::ofstream(d / "big.json") << R"({"vecus": [{"firmware": ")" << fw("hello") << R"(", "translation_buffer": "1GiB"}]})";
    const auto r = run_command("sh -c 'ulimit -v 900000; exec " + vp_run() + " -q --time 10ms " +
                               (sized ? (d / "big.json").string() : fw("hello")) + "'");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("ecu0: cannot reserve libunicorn's 1024 MiB translation buffer"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("out of memory (its address-space limit, ulimit -v, is 900000 KiB)"), std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("libunicorn " + adas::vp::libunicorn_version()), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("Could not allocate dynamic translator buffer"), std::string::npos) << r.output;
    // With room for one vECU it runs: with libunicorn >= 2.1, in a tenth of 2.0.1's 1.4 GB.
    const auto ok = run_command("sh -c 'ulimit -v " + std::string(sized ? "140000" : "1400000") + "; exec " + vp_run() +
                                " -q --time 10ms --stats-json " + (d / "s.json").string() + " " + fw("hello") + "'");
    EXPECT_EQ(ok.exit_code, 0) << ok.output;
    std::ifstream in(d / "s.json");
    const auto stats = nlohmann::json::parse(in);
    EXPECT_EQ(stats["libunicorn"]["version"], adas::vp::libunicorn_version());
    EXPECT_EQ(stats["vecus"][0]["translation_buffer_bytes"].get<std::uint64_t>(),
              sized ? std::uint64_t{8} << 20 : std::uint64_t{1} << 30)
        << "hello.elf's few KiB of code get the smallest buffer, 8 MiB";
}

TEST_F(VpFaults, ACanTraceThatCannotBeWrittenStopsTheCoSimulationWithCompleteRows)
{
    adas::vp::test::temp_dir d;
    const auto r = run_vp_fmu(d, {{"babbler", "can_flood"}}, 1.0, "1ms", "--param vp.can_trace=/dev/full");
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("CAN bus can0: writing the trace file /dev/full failed"), std::string::npos) << r.output;
    // The trace's buffer fills within the first steps; every step before the failing one is in results.csv.
    const auto rows = read_complete_rows(d / "out" / "results.csv");
    EXPECT_GE(rows.size(), 2u) << "the header and t = 0 at least";
    EXPECT_LT(rows.size(), 1u + 501u) << "the run stopped early";
    EXPECT_EQ(read_json(d / "out" / "summary.json")["status"], "error");
    expect_nothing_left(r.output);
}
