// The OSEK kernel as firmware on the VP: one test firmware per feature (ecu_apps/osek/tests/<name>), each checks
// itself and ends with ShutdownOS (exit code 0 = passed); the tests here also check UART lines and the trace.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "support/process.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;
namespace vt = adas::vp::test;

namespace {
vt::vecu_result run_os(const std::string& test, sim_duration quantum = 100us)
{
    return vt::run_platform(vt::config_of({"osek_" + test}, quantum)).at(0);
}

/// An OSEK test application ends with "<name>: passed".
void expect_os_test_passed(const vt::vecu_result& r, const std::string& name) { vt::expect_passed(r, name + ": passed"); }

constexpr std::uint32_t kind_of(std::uint32_t v) { return v >> 24; }
constexpr std::uint32_t id_of(std::uint32_t v) { return v & 0xFFFFFFu; }
constexpr std::uint32_t activate = 5, run = 1, isr_enter = 3, isr_exit = 4, terminate = 7;

nlohmann::json names_of(const std::string& test)
{
    std::ifstream in(std::filesystem::path(ADAS_FIRMWARE_DIR) / "osek" / ("osek_" + test) / "os_cfg-names.json");
    return nlohmann::json::parse(in);
}
} // namespace

TEST(OsekFirmware, HigherPriorityPreemptsAtOnceAndActivationsQueue)
{
    const auto r = run_os("preempt");
    expect_os_test_passed(r, "preempt");
    EXPECT_NE(r.uart.find("log L1 M1 H M2 L2 L3 X1 X2 X3"), std::string::npos) << r.uart;
}

TEST(OsekFirmware, NonPreemptiveTaskRunsUntilScheduleAndChainTaskFollows)
{
    const auto r = run_os("nonpreempt");
    expect_os_test_passed(r, "nonpreempt");
    EXPECT_NE(r.uart.find("log N1 N2 H M N3 N4 A B1 B2 B3"), std::string::npos) << r.uart;
}

TEST(OsekFirmware, EventsReleaseWaitingTasks)
{
    const auto r = run_os("events");
    expect_os_test_passed(r, "events");
    EXPECT_NE(r.uart.find("log W1 S1 W2 S2 W3 S3 W4"), std::string::npos) << r.uart;
}

TEST(OsekFirmware, PriorityCeilingPreventsPriorityInversion)
{
    const auto r = run_os("resource");
    expect_os_test_passed(r, "resource");
    // Mid (between Low and High) never runs while Low holds High's resource: High comes first after the release.
    EXPECT_NE(r.uart.find("log L1 L2 H M L3 L4 H L5 H L6 M"), std::string::npos) << r.uart;
}

TEST(OsekFirmware, AlarmsExpireAtTheirPeriodsInSimulatedTime)
{
    const auto r = run_os("alarms");
    expect_os_test_passed(r, "alarms");
    // From the trace: TickAlarm activates Tick every 1 ms of simulated time, exactly (the SP804 reloads
    // periodically and the activation is traced inside the counter's ISR at a fixed point).
    const auto names = names_of("alarms");
    std::uint32_t tick = 99;
    for (const auto& t : names["tasks"])
        if (t["name"] == "Tick") tick = t["id"];
    std::vector<sim_time> at;
    for (const auto& t : r.trace)
        if (kind_of(t.value) == activate && id_of(t.value) == tick) at.push_back(t.time);
    ASSERT_GE(at.size(), 20u);
    for (std::size_t i = 1; i < at.size(); ++i) {
        EXPECT_GE(at[i] - at[i - 1], sim_duration(1ms - 2us)) << i;
        EXPECT_LE(at[i] - at[i - 1], sim_duration(1ms + 2us)) << i;
    }
    // The first expiry: ALARMTIME = 1 tick after StartOS started the timer.
    EXPECT_GE(at[0], sim_time{1ms});
    EXPECT_LT(at[0], sim_time{1ms + 200us});
}

TEST(OsekFirmware, Isr2NestByPriorityAndTasksRunAfterTheOutermostIsr)
{
    const auto r = run_os("isr_nesting");
    expect_os_test_passed(r, "isr_nesting");
    EXPECT_NE(r.uart.find("log Lin Hin Hout M Lout T | C1 S S M R A C1 D M"), std::string::npos) << r.uart;
    // The trace shows the nesting: enter TimerLow, enter SoftHigh, leave it, enter/leave SoftMid, leave TimerLow.
    const auto names = names_of("isr_nesting");
    std::map<std::string, std::uint32_t> id;
    for (const auto& i : names["isrs"]) id[i["name"]] = i["id"];
    std::vector<std::pair<std::uint32_t, std::uint32_t>> isr_events;
    for (const auto& t : r.trace)
        if (kind_of(t.value) == isr_enter || kind_of(t.value) == isr_exit) isr_events.emplace_back(kind_of(t.value), id_of(t.value));
    ASSERT_GE(isr_events.size(), 6u);
    const std::vector<std::pair<std::uint32_t, std::uint32_t>> first{{isr_enter, id["TimerLow"]}, {isr_enter, id["SoftHigh"]},
                                                                     {isr_exit, id["SoftHigh"]},  {isr_enter, id["SoftMid"]},
                                                                     {isr_exit, id["SoftMid"]},   {isr_exit, id["TimerLow"]}};
    EXPECT_EQ(std::vector(isr_events.begin(), isr_events.begin() + 6), first);
    // The PRIORITY order gives the VIC slots (0 = highest).
    std::map<std::string, int> slot;
    for (const auto& i : names["isrs"]) slot[i["name"]] = i["vic_slot"];
    EXPECT_LT(slot["SoftHigh"], slot["Fast"]);
    EXPECT_LT(slot["Fast"], slot["SoftMid"]);
    EXPECT_LT(slot["SoftMid"], slot["TimerLow"]);
}

TEST(OsekFirmware, ResourcesInIsrsMaskUpToTheirInterruptCeiling)
{
    const auto r = run_os("isr_resource");
    expect_os_test_passed(r, "isr_resource");
    // A task holding Dev holds back Low, Mid and High (not Top) and the higher task; the released ISRs come by
    // priority before the task. In Low, Pair masks Mid but not High; Dev masks High too.
    EXPECT_NE(r.uart.find("log T m1 H M L U m2 Lin H Lp M Ld H Lout U m3 Lx T M H m4 m5 L"), std::string::npos) << r.uart;
    // The ISR that returned with resources occupied is named in the ErrorHook by its id.
    const auto names = names_of("isr_resource");
    std::uint32_t low = 99;
    for (const auto& i : names["isrs"])
        if (i["name"] == "Low") low = i["id"];
    const auto at = r.uart.find("ISREnd isr=");
    ASSERT_NE(at, std::string::npos) << r.uart;
    EXPECT_EQ(std::stoul(r.uart.substr(at + 11)), low) << r.uart;
}

TEST(OsekFirmware, InternalResourceKeepsItsGroupFromPreemptingEachOther)
{
    const auto r = run_os("internal");
    expect_os_test_passed(r, "internal");
    // A, B, C share an internal resource: B, C and X (below its ceiling) wait for A's Schedule, C released by B
    // waits for B's end; Out (above the ceiling) preempts at once; the chained B holds the resource again.
    EXPECT_NE(r.uart.find("log A1 A2 O A3 A4 C1 B B+ C2 X A5 B B2 X"), std::string::npos) << r.uart;
}

TEST(OsekFirmware, Ecc2QueuesActivationsOfExtendedTasks)
{
    const auto r = run_os("ecc2");
    expect_os_test_passed(r, "ecc2");
    // E1's activations while it waits queue (the fourth is E_OS_LIMIT) and each starts, events cleared, when
    // the previous one ends; its own activation before WaitEvent does not end the wait; E1 and E2 (one
    // priority) run in the order their events released them.
    EXPECT_NE(r.uart.find("log E1.1 m1 e1.1 E1.2 m2 e1.2 E1.3 e1.3 m3 E1.4 self m4 e1.4 E1.5 e1.5 E2.1 E1.6 m5 e1.6 e2.1 E2.2 m6 e2.2"),
              std::string::npos)
        << r.uart;
    // The trace: six activations of E1 (the refused one is not traced) and six terminations.
    const auto names = names_of("ecc2");
    std::uint32_t e1 = 99;
    for (const auto& t : names["tasks"])
        if (t["name"] == "E1") e1 = t["id"];
    int activations = 0, terminations = 0;
    for (const auto& t : r.trace) {
        if (id_of(t.value) != e1) continue;
        activations += kind_of(t.value) == activate;
        terminations += kind_of(t.value) == terminate;
    }
    EXPECT_EQ(activations, 6);
    EXPECT_EQ(terminations, 6);
}

TEST(OsekFirmware, ErrorHookSeesTheStatusServiceAndParameters)
{
    const auto r = run_os("errors");
    expect_os_test_passed(r, "errors");
    for (const char* line : {"E_OS_ID ActivateTask id=1 param=42 ok", "E_OS_LIMIT ActivateTask id=1 param=0 ok",
                             "E_OS_ACCESS GetResource id=7 param=2 ok", "E_OS_NOFUNC ReleaseResource id=8 param=1 ok",
                             "E_OS_RESOURCE Schedule id=4", "E_OS_ACCESS WaitEvent id=12", "E_OS_STATE SetEvent id=9 param=2 ok",
                             "E_OS_NOFUNC CancelAlarm id=17 param=0 ok", "E_OS_VALUE SetRelAlarm id=15 param=0 ok",
                             "E_OS_STATE SetRelAlarm id=15 param=10 ok", "E_OS_RESOURCE TerminateTask id=2",
                             "E_OS_RESOURCE ChainTask id=3", "errors: 23 hook calls"})
        EXPECT_NE(r.uart.find(line), std::string::npos) << line << "\n" << r.uart;
}

TEST(OsekFirmware, ShutdownOsRunsItsHookAndExitsWithTheError)
{
    const auto r = run_os("shutdown");
    EXPECT_EQ(r.state, vecu_state::exited) << r.fault;
    EXPECT_EQ(r.exit_code, 0x42u) << r.uart;
    EXPECT_NE(r.uart.find("shutdown hook 66, log startup pre:I I1 post pre:S S post pre:I I2"), std::string::npos) << r.uart;
    EXPECT_NE(r.uart.find("shutdown: passed"), std::string::npos) << r.uart;
}

TEST(OsekFirmware, TaskTraceGivesTheKnownExecutionTimes)
{
    vt::temp_dir dir;
    auto c = vt::config_of({"osek_trace_known"}, 1ms);
    c.vecus[0].trace_file = dir / "trace.csv";
    const auto r = vt::run_platform(c).at(0);
    expect_os_test_passed(r, "trace_known");
    const auto names = std::filesystem::path(ADAS_FIRMWARE_DIR) / "osek" / "osek_trace_known" / "os_cfg-names.json";
    const auto res = adas::test::run_command("/usr/bin/python3 " + std::string(ADAS_TEST_SOURCE_DIR) + "/scripts/task_trace.py " +
                                             (dir / "trace.csv").string() + " --names " + names.string() + " --json " +
                                             (dir / "report.json").string());
    ASSERT_EQ(res.exit_code, 0) << res.output;
    std::ifstream in(dir / "report.json");
    const auto rep = nlohmann::json::parse(in);
    std::map<std::string, nlohmann::json> task;
    for (const auto& t : rep["tasks"]) task[t["name"]] = t;
    // Long: 75 000 iterations of a 2-instruction loop at 10 ns each = 1.5 ms; Short: 10 000 → 200 µs. Allowed on
    // top: the task's own kernel calls and the BSP's interrupt entry/exit for the ticks inside a job (the ISR
    // bodies themselves are not counted), well under 5 µs (500 instructions).
    const auto& lng = task.at("Long");
    const auto& sht = task.at("Short");
    EXPECT_EQ(lng["jobs"], 10);
    EXPECT_EQ(lng["preemptions"], 10) << "Short preempts every job of Long once";
    EXPECT_EQ(sht["jobs"], 49);
    for (const char* k : {"min", "max"}) {
        EXPECT_GE(lng["exec_ns"][k].get<double>(), 1.5e6) << k;
        EXPECT_LE(lng["exec_ns"][k].get<double>(), 1.5e6 + 5e3) << k;
        EXPECT_GE(sht["exec_ns"][k].get<double>(), 200e3) << k;
        EXPECT_LE(sht["exec_ns"][k].get<double>(), 200e3 + 5e3) << k;
        // Long's response: its own work plus one job of Short (and overheads).
        EXPECT_GE(lng["response_ns"][k].get<double>(), 1.7e6) << k;
        EXPECT_LE(lng["response_ns"][k].get<double>(), 1.7e6 + 15e3) << k;
    }
    EXPECT_NEAR(lng["period_ns"]["mean"].get<double>(), 10e6, 1e3);
    EXPECT_NEAR(sht["period_ns"]["mean"].get<double>(), 2e6, 1e3);
}

TEST(OsekFirmware, ScheduleAndTraceDoNotDependOnTheQuantum)
{
    // Interrupt times, preemptions and the whole trace are the same whatever the synchronisation quantum.
    for (const char* fw : {"isr_nesting", "alarms", "isr_resource"}) {
        const auto a = run_os(fw, 13us);
        const auto b = run_os(fw, 2ms);
        expect_os_test_passed(a, fw);
        EXPECT_EQ(a.uart, b.uart) << fw;
        EXPECT_EQ(a.instructions, b.instructions) << fw;
        ASSERT_EQ(a.trace.size(), b.trace.size()) << fw;
        for (std::size_t i = 0; i < a.trace.size(); ++i) {
            EXPECT_EQ(a.trace[i].time, b.trace[i].time) << fw << " " << i;
            EXPECT_EQ(a.trace[i].value, b.trace[i].value) << fw << " " << i;
        }
    }
}
