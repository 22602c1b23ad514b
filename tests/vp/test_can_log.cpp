// CAN log replay (docs/resim.md): reading candump logs (exact nanoseconds from the decimal text, standard,
// extended and remote frames, the bus filter, errors with file and line) and the player's request times: at the
// quantum boundary where each frame started, only the identifiers it plays, released quantum by quantum.
#include <gtest/gtest.h>

#include <fstream>

#include "adas/core/error.h"
#include "adas/vp/can_log.h"
#include "vp_test_support.h"

namespace {

using namespace std::chrono_literals;
using adas::sim_time;

TEST(CanLog, ReadsCandumpLines)
{
    adas::vp::test::temp_dir d;
    std::ofstream(d / "a.log") << "(0000000000.000242) can0 200#BE0ABE0A9411401F\n"
                                  "# a comment\n\n"
                                  "(1.500000) can1 18DAF110#0102\n"
                                  "(2.000001) can0 123#R\n";
    const auto all = adas::vp::read_candump(d / "a.log");
    ASSERT_EQ(all.size(), 3u);
    EXPECT_EQ(all[0].at, sim_time{242us});
    EXPECT_EQ(all[0].frame.id, 0x200u);
    EXPECT_FALSE(all[0].frame.extended);
    EXPECT_EQ(all[0].frame.dlc, 8);
    EXPECT_EQ(all[0].frame.data[0], 0xBE);
    EXPECT_EQ(all[0].frame.data[7], 0x1F);
    EXPECT_TRUE(all[1].frame.extended);
    EXPECT_EQ(all[1].frame.id, 0x18DAF110u);
    EXPECT_EQ(all[1].at, sim_time{1500ms});
    EXPECT_TRUE(all[2].frame.remote);
    EXPECT_EQ(all[2].at, sim_time{2s + 1us});
    EXPECT_EQ(adas::vp::read_candump(d / "a.log", "can0").size(), 2u);

    std::ofstream(d / "bad.log") << "(0.1) can0 200#00\n(0.2) can0 2000#00\n";
    try {
        adas::vp::read_candump(d / "bad.log");
        FAIL() << "no error";
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("bad.log:2: a bad identifier in '(0.2) can0 2000#00'"), std::string::npos) << e.what();
    }
    EXPECT_THROW(adas::vp::read_candump(d / "missing.log"), adas::error);
}

TEST(CanLog, ThePlayerRequestsEachFrameAtTheBoundaryOfTheQuantumItStartedIn)
{
    adas::vp::can_bus bus("can0", 500'000);
    adas::vp::can_frame f;
    f.id = 0x200;
    f.dlc = 8;
    const auto len = bus.frame_duration(f);
    adas::vp::can_frame other = f;
    other.id = 0x110; // an ECU's frame: not played
    // Ends logged in microseconds: one started at 0, one at 1 ms exactly, one at 1.5 ms, one of the ECU.
    auto us = [](adas::sim_duration d) { return sim_time{std::chrono::duration_cast<std::chrono::microseconds>(d)}; };
    std::vector<adas::vp::logged_frame> log{{us(len), f}, {us(1ms + len), f}, {us(1500us + len), f}, {us(len), other}};
    adas::vp::can_log_player p(log, {{0x200, false}}, bus, 1ms);
    EXPECT_EQ(p.total(), 3u);
    p.release_before(sim_time{1ms});
    auto r = p.take_tx_requests();
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].requested, sim_time{});
    EXPECT_TRUE(p.take_tx_requests().empty()) << "taken once";
    p.release_before(sim_time{2ms});
    r = p.take_tx_requests();
    ASSERT_EQ(r.size(), 2u);
    EXPECT_EQ(r[0].requested, sim_time{1ms});
    EXPECT_EQ(r[1].requested, sim_time{1ms});
    EXPECT_THROW(adas::vp::can_log_player(log, {}, bus, 0ms), adas::error);
}

} // namespace
