// vp-run end to end: exit codes, UART output, statistics, platform files with two vECUs, faults, usage.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adas/vp/cpu.h"
#include "support/process.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;

namespace {
std::string vp_run() { return std::string(ADAS_TEST_BIN_DIR) + "/vp-run"; }
std::string fw(const std::string& name) { return adas::vp::test::firmware(name).string(); }
} // namespace

TEST(VpRun, HelpDescribesTheOptions)
{
    const auto r = adas::test::run_command(vp_run() + " --help");
    EXPECT_EQ(r.exit_code, 0);
    for (const char* opt : {"--time", "--quantum", "--threads", "--gdb", "--strategy", "--stats-json", "--can-trace"})
        EXPECT_NE(r.output.find(opt), std::string::npos) << opt << "\n" << r.output;
}

TEST(VpRun, VersionNamesTheLibunicornInUse)
{
    const auto r = adas::test::run_command(vp_run() + " --version");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const std::string version = adas::vp::libunicorn_version();
    EXPECT_NE(r.output.find("vp-run: libunicorn " + version + " ("), std::string::npos) << r.output;
    // The build takes the project-local prefix of scripts/fetch_unicorn.sh when it is there, and the binary finds
    // that library through its RUNPATH (no LD_LIBRARY_PATH here).
    if (std::filesystem::exists(std::filesystem::path(ADAS_SOURCE_DIR) / ".deps/unicorn/include/unicorn/unicorn.h")) {
        EXPECT_NE(r.output.find(".deps/unicorn/lib/libunicorn.so"), std::string::npos) << r.output;
        EXPECT_TRUE(adas::vp::libunicorn_sizes_translation_buffer()) << version;
    }
    const auto cosim = adas::test::run_command(std::string(ADAS_TEST_BIN_DIR) + "/adas-cosim --version");
    EXPECT_EQ(cosim.exit_code, 0) << cosim.output;
    EXPECT_NE(cosim.output.find("libunicorn (vp-run, adas-vp-tool): " + version), std::string::npos) << cosim.output;
}

TEST(VpRun, ExitCodeIsTheFirmwares)
{
    EXPECT_EQ(adas::test::run_command(vp_run() + " -q " + fw("exit42")).exit_code, 42);
    const auto r = adas::test::run_command(vp_run() + " " + fw("int_arith"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("int_arith: 13/13 ok"), std::string::npos) << r.output;
    // The statistics table at the end.
    for (const char* col : {"instructions", "MIPS", "sim time", "idle", "RTF", "exited"})
        EXPECT_NE(r.output.find(col), std::string::npos) << col << "\n" << r.output;
}

TEST(VpRun, StatisticsAsJson)
{
    adas::vp::test::temp_dir dir;
    const auto r = adas::test::run_command(vp_run() + " -q --quantum 250us --stats-json " + (dir / "s.json").string() + " " + fw("count_loop"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    std::ifstream f(dir / "s.json");
    const auto j = nlohmann::json::parse(f);
    EXPECT_DOUBLE_EQ(j["quantum_s"].get<double>(), 250e-6);
    ASSERT_EQ(j["vecus"].size(), 1u);
    EXPECT_EQ(j["vecus"][0]["instructions"].get<std::uint64_t>(), 600012u);
    EXPECT_EQ(j["vecus"][0]["state"], "exited");
    EXPECT_GT(j["vecus"][0]["mips"].get<double>(), 0.0);
    EXPECT_NEAR(j["vecus"][0]["simulated_s"].get<double>(), 600012e-8, 1e-12);
}

TEST(VpRun, TwoVecusFromAPlatformFile)
{
    adas::vp::test::temp_dir dir;
    std::ofstream(dir / "two.json") << R"({
  "quantum": "100us",
  "vecus": [
    {"name": "left", "firmware": ")" << fw("hello") << R"("},
    {"name": "right", "firmware": ")" << fw("int_arith") << R"(", "clock_hz": 400000000,
     "uart": {"file": "right.log", "console": true}}
  ]
})";
    for (const char* threads : {"1", "2"}) {
        const auto r = adas::test::run_command(vp_run() + " -q --threads " + threads + " " + (dir / "two.json").string());
        EXPECT_EQ(r.exit_code, 0) << r.output;
        EXPECT_NE(r.output.find("left| hello from a 100 MHz vECU"), std::string::npos) << r.output;
        EXPECT_NE(r.output.find("right| int_arith: 13/13 ok"), std::string::npos) << r.output;
    }
    std::stringstream log;
    log << std::ifstream(dir / "right.log").rdbuf();
    EXPECT_NE(log.str().find("int_arith: 13/13 ok"), std::string::npos) << "the UART file is written too";
}

// A trace's task and ISR names are copied beside it, so that the trace reads alone wherever it was written.
TEST(VpRun, TraceNamesAreCopiedBesideTheTrace)
{
    adas::vp::test::temp_dir dir;
    std::filesystem::create_directories(dir / "fw");
    const std::string names = R"({"tasks": [{"id": 0, "name": "LKA"}], "isrs": []})";
    std::ofstream(dir / "fw" / "os_cfg-names.json") << names;
    auto platform = [&](const std::string& names_file) {
        std::ofstream(dir / "p.json") << R"({"vecus": [{"name": "lka", "firmware": ")" << fw("hello")
                                      << R"(", "uart": "none", "trace_file": "lka.trace.csv", "trace_names": ")"
                                      << names_file << R"("}]})";
        return (dir / "p.json").string();
    };
    const auto r = adas::test::run_command(vp_run() + " -q " + platform("fw/os_cfg-names.json"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(std::filesystem::is_regular_file(dir / "lka.trace.csv"));
    std::stringstream copy;
    copy << std::ifstream(dir / "lka.names.json").rdbuf();
    EXPECT_EQ(copy.str(), names);

    const auto missing = adas::test::run_command(vp_run() + " -q " + platform("fw/missing.json"));
    EXPECT_EQ(missing.exit_code, 1) << missing.output;
    EXPECT_NE(missing.output.find("lka: cannot copy the trace_names file " + (dir / "fw" / "missing.json").string()),
              std::string::npos) << missing.output;
}

TEST(VpRun, GuestFaultIsAnErrorWithThePc)
{
    const auto image = load_elf(adas::vp::test::firmware("fault_data"));
    const auto r = adas::test::run_command(vp_run() + " " + fw("fault_data"));
    EXPECT_EQ(r.exit_code, 1);
    char pc[64];
    std::snprintf(pc, sizeof pc, "vp-run: error: ecu0: data abort at PC 0x%08x", image.symbol("fault_insn"));
    EXPECT_NE(r.output.find(pc), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("faulted"), std::string::npos) << r.output;
}

TEST(VpRun, TimeLimitAndBadInput)
{
    const auto r = adas::test::run_command(vp_run() + " --time 20ms " + fw("bench_idle"));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("t = 0.020000 s simulated"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("running"), std::string::npos) << r.output;

    adas::vp::test::temp_dir dir;
    std::ofstream(dir / "bad.json") << R"({"vecus": [{"firmware": "missing.elf"}]})";
    const auto bad = adas::test::run_command(vp_run() + " " + (dir / "bad.json").string());
    EXPECT_EQ(bad.exit_code, 1);
    EXPECT_NE(bad.output.find("missing.elf: cannot open the firmware file"), std::string::npos) << bad.output;
    EXPECT_NE(adas::test::run_command(vp_run() + " --quantum 1ms").exit_code, 0) << "no platform given";
    EXPECT_NE(adas::test::run_command(vp_run() + " --strategy fastest " + fw("exit42")).exit_code, 0);
}

TEST(VpRun, CanTraceAndBusStatistics)
{
    adas::vp::test::temp_dir dir;
    std::ofstream(dir / "pp.json") << R"({"quantum": "100us", "vecus": [{"firmware": ")" << fw("can_ping") << R"("},
    {"firmware": ")" << fw("can_pong") << R"("}]})";
    const auto trace = dir / "can0.log";
    const auto r = adas::test::run_command(vp_run() + " --can-trace " + trace.string() + " --stats-json " +
                                           (dir / "s.json").string() + " " + (dir / "pp.json").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("CAN bus"), std::string::npos) << r.output;
    std::stringstream t;
    t << std::ifstream(trace).rdbuf();
    const std::string text = t.str();
    EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 10) << text;
    std::ifstream f(dir / "s.json");
    const auto j = nlohmann::json::parse(f);
    ASSERT_EQ(j["can"].size(), 1u);
    EXPECT_EQ(j["can"][0]["name"], "can0");
    EXPECT_EQ(j["can"][0]["frames"].get<std::uint64_t>(), 10u);
    EXPECT_GT(j["can"][0]["load"].get<double>(), 0.0);
    EXPECT_LT(j["can"][0]["load"].get<double>(), 1.0);
}
