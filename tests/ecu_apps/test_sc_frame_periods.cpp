// Every frame of the system configurations SCA–SCD goes out at its adas.dbc cycle (BA_ "GenMsgCycleTime"), read
// from the VP's candump trace of a 2 s country drive through adas-cosim (docs/adas-apps.md "Frames and their
// cycles"). Issue 20: SCB/SCD sent their frames every 1 ms where the DBC says 2 ms, SCA/SCC sent ATC_Gear twice in
// the first cycle.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "adas/vp/dbc.h"
#include "support/process.h"
#include "support/results_csv.h"
#include "support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using adas::test_support::temp_dir;
using namespace adas::vp;

/// One line of a candump log: "(seconds.micros) bus ID#DATA" → end time in µs and the identifier.
struct trace_frame {
    std::int64_t at_us = 0;
    std::uint32_t id = 0;
    bool extended = false;
};

std::vector<trace_frame> read_candump(const fs::path& file)
{
    std::vector<trace_frame> frames;
    std::ifstream in(file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        std::istringstream ls(line);
        std::string stamp, bus, body;
        ls >> stamp >> bus >> body;
        const auto dot = stamp.find('.'), hash = body.find('#');
        if (stamp.size() < 4 || stamp.front() != '(' || stamp.back() != ')' || dot == std::string::npos ||
            stamp.size() - dot - 2 != 6 || hash == std::string::npos) {
            ADD_FAILURE() << file << ":" << n << ": not a candump log line: " << line;
            continue;
        }
        trace_frame f;
        f.at_us = std::stoll(stamp.substr(1, dot - 1)) * 1'000'000 + std::stoll(stamp.substr(dot + 1, 6));
        f.id = static_cast<std::uint32_t>(std::stoul(body.substr(0, hash), nullptr, 16));
        f.extended = hash == 8; // candump: 3 hex digits for standard, 8 for extended identifiers
        frames.push_back(f);
    }
    return frames;
}

const dbc::database& adas_dbc()
{
    static const dbc::database db = dbc::load(fs::path(ADAS_TEST_SOURCE_DIR) / "ecu_apps/dbc/adas.dbc");
    return db;
}

struct periods_case {
    std::string scenario;             ///< scenarios/<name>.ssd
    std::vector<std::string> ecu_out; ///< the messages the vECUs must send
};

void PrintTo(const periods_case& c, std::ostream* os) { *os << c.scenario; }

class FramePeriods : public testing::TestWithParam<periods_case> {};

TEST_P(FramePeriods, EveryFrameAtItsDbcCycle)
{
    constexpr int seconds = 2;
    const auto& pc = GetParam();
    temp_dir dir;
    const auto sc = pc.scenario.substr(pc.scenario.rfind('_') + 1);
    const auto source = fs::path(ADAS_TEST_SOURCE_DIR) / "scenarios" / (pc.scenario + ".ssd");
    const auto ssd = adas::test::scenario_for_build(source, dir.path(), ADAS_TEST_FMU_DIR);
    const auto platform = adas::test::platform_for_build(sc, dir.path(), ADAS_TEST_SOURCE_DIR, ADAS_TEST_FIRMWARE_DIR);
    ASSERT_FALSE(platform.empty()) << "no ecu_apps/sc/" << sc << "/platform.json";
    const auto trace = dir.path() / "can0.log";
    const auto r = adas::test::run_command(adas::test::cosim() + " run " + ssd.string() + " --stop " +
                                           std::to_string(seconds) + " -q --out " + (dir.path() / "out").string() +
                                           " --param vp.platform=" + platform.string() +
                                           " --param vp.can_trace=" + trace.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;

    std::map<const dbc::message*, std::vector<std::int64_t>> ends; // per message: its frames' end times, µs
    for (const auto& f : read_candump(trace)) {
        const auto* m = adas_dbc().find(f.id, f.extended);
        ASSERT_NE(m, nullptr) << "frame 0x" << std::hex << f.id << std::dec << " at " << f.at_us
                              << " µs is not in adas.dbc";
        ends[m].push_back(f.at_us);
    }
    ASSERT_FALSE(ends.empty()) << "empty CAN trace " << trace;
    std::set<std::string> seen;
    for (const auto& [msg, at] : ends) {
        const auto& m = *msg;
        seen.insert(m.name);
        SCOPED_TRACE(m.name);
        const auto cycle_us = std::chrono::duration_cast<std::chrono::microseconds>(m.cycle_time).count();
        ASSERT_GT(cycle_us, 0) << "adas.dbc gives every message a GenMsgCycleTime";
        // One frame per cycle from the first one on: as many as cycles fit after the first (a cycle begun before
        // the run's end may not have reached the bus yet).
        const auto cycles_after_first = (seconds * 1'000'000 - at.front()) / cycle_us;
        EXPECT_GE(static_cast<std::int64_t>(at.size()), cycles_after_first) << "frames missing";
        EXPECT_LE(static_cast<std::int64_t>(at.size()), cycles_after_first + 1) << "more frames than cycles";
        // Each interval is one cycle; a frame's end moves with its stuff bits and with arbitration against the
        // other frames of its cycle (each 0.1–0.3 ms at 500 kbit/s), so ±25 % of a 2 ms cycle; a frame sent twice
        // in a cycle or every half cycle is far outside.
        for (std::size_t i = 1; i < at.size(); ++i) {
            const auto d = at[i] - at[i - 1];
            EXPECT_GE(d, cycle_us * 3 / 4) << "frame " << i << " at " << at[i] << " µs follows the last one too soon";
            EXPECT_LE(d, cycle_us * 5 / 4) << "frame " << i << " at " << at[i] << " µs: a cycle was skipped";
            if (d < cycle_us * 3 / 4 || d > cycle_us * 5 / 4) break; // one message per broken frame is enough
        }
    }
    for (const auto& name : pc.ecu_out) EXPECT_TRUE(seen.count(name)) << pc.scenario << " sends no " << name;
    for (const auto& m : adas_dbc().messages)
        EXPECT_TRUE(m.transmitter != "RBS" || seen.count(m.name)) << "the residual bus sends no " << m.name;
}

INSTANTIATE_TEST_SUITE_P(
    Sc, FramePeriods,
    testing::Values(periods_case{"country_sca", {"LKA_Steering", "ATC_Gear"}},
                    periods_case{"country_scb", {"LKA_Steering", "ATC_Gear"}},
                    periods_case{"country_scc", {"LKA_Steering", "ATC_Gear", "ATC_Status"}},
                    periods_case{"country_scd", {"LKA_Steering", "ATC_Gear", "ATC_Status"}}),
    [](const auto& p) { return p.param.scenario; });

} // namespace
