// The CAN controller: registers driven through TLM on a bus with a scripted peer node, and real firmware on two
// vECUs (ping-pong latency against the frame time and the quantum rule, arbitration, determinism).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "adas/vp/can_controller.h"
#include "adas/vp/memory_map.h"
#include "bsp/memory_map.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {

sim_time at(sim_duration d) { return sim_time{d}; }

using adas::vp::test::frame;

/// The other end of the bus: sends what the test queues, records what it receives.
class peer_node : public can_node {
public:
    std::string can_node_name() const override { return "peer"; }
    std::vector<can_tx_request> take_tx_requests() override { return std::exchange(requests, {}); }
    void transmitted(std::uint32_t, sim_time) override {}
    void receive(const can_frame& f, sim_time t) override { received.push_back({f, t}); }
    void send(const can_frame& f, sim_time t) { requests.push_back({f, t, 0}); }
    std::vector<can_tx_request> requests;
    std::vector<std::pair<can_frame, sim_time>> received;
};

/// A controller on a 500 kbit/s bus with a peer, driven through TLM.
class CanControllerTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        prepare_kernel();
        can = std::make_unique<can_controller>("can0", ctx);
        can->irq.bind(line);
        driver = std::make_unique<test::tlm_driver>("driver", ctx);
        driver->out.bind(can->in);
        sc_core::sc_start(sc_core::SC_ZERO_TIME);
        bus.attach(*can);
        bus.attach(peer);
    }
    std::uint32_t rd(std::uint32_t off, sim_time t = sim_time{}) { return driver->read(off, t); }
    void wr(std::uint32_t off, std::uint32_t v, sim_time t = sim_time{}) { driver->write(off, v, t); }
    void load_mailbox(unsigned mb, std::uint32_t id, std::uint32_t dlc, std::uint32_t lo, std::uint32_t hi, sim_time t)
    {
        wr(CAN_MB(mb) + CAN_MB_ID, id, t);
        wr(CAN_MB(mb) + CAN_MB_DLC, dlc, t);
        wr(CAN_MB(mb) + CAN_MB_DATA_LO, lo, t);
        wr(CAN_MB(mb) + CAN_MB_DATA_HI, hi, t);
        wr(CAN_MB(mb) + CAN_MB_CMD, CAN_CMD_REQUEST, t);
    }
    vecu_context ctx{"ecu0"};
    irq_input line;
    std::unique_ptr<can_controller> can;
    std::unique_ptr<test::tlm_driver> driver;
    can_bus bus{"can0", 500'000};
    peer_node peer;
};

std::string read_all(const std::filesystem::path& p)
{
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

std::vector<std::string> lines_of(const std::string& text)
{
    std::vector<std::string> out;
    std::stringstream ss(text);
    for (std::string l; std::getline(ss, l);) out.push_back(l);
    return out;
}

} // namespace

// --- registers --------------------------------------------------------------------------------------------------

TEST_F(CanControllerTest, ResetValues)
{
    EXPECT_EQ(rd(CAN_ID), CAN_ID_VALUE);
    for (std::uint32_t off : {CAN_CTRL, CAN_STATUS, CAN_INT_STATUS, CAN_INT_ENABLE, CAN_INT_MASKED, CAN_TX_COUNT,
                              CAN_RX_COUNT, CAN_RX_DROPPED, CAN_RX_FILTERED, CAN_RX_ID, CAN_RX_DLC, CAN_RX_DATA_LO,
                              CAN_RX_TS_LO, CAN_RX_TS_HI})
        EXPECT_EQ(rd(off), 0u) << std::hex << off;
    for (unsigned n = 0; n < CAN_MAILBOXES; ++n) {
        EXPECT_EQ(rd(CAN_MB(n) + CAN_MB_STATUS), 0u);
        EXPECT_EQ(rd(CAN_MB(n) + CAN_MB_ID), 0u);
    }
    for (unsigned n = 0; n < CAN_FILTERS; ++n) EXPECT_EQ(rd(CAN_FILTER(n) + CAN_FILTER_CTRL), 0u);
    EXPECT_FALSE(line.level());
    // The ID register is read-only; unmodelled CTRL bits are logged.
    wr(CAN_ID, 0);
    EXPECT_EQ(rd(CAN_ID), CAN_ID_VALUE);
    wr(CAN_CTRL, 0x101);
    EXPECT_EQ(rd(CAN_CTRL), CAN_CTRL_ENABLE);
    EXPECT_NE(ctx.log_history().find("CTRL bits other than ENABLE and LOOPBACK"), std::string::npos) << ctx.log_history();
    // reset() brings back the reset state.
    wr(CAN_INT_ENABLE, CAN_INT_ERROR);
    can->reset();
    EXPECT_EQ(rd(CAN_CTRL), 0u);
    EXPECT_EQ(rd(CAN_INT_ENABLE), 0u);
}

TEST_F(CanControllerTest, TransmitsAMailboxAndRaisesTxDoneAtTheFrameEnd)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    wr(CAN_INT_ENABLE, CAN_INT_TX_DONE(0));
    load_mailbox(0, 0x123, 4, 0xEFBEADDE, 0, at(10us)); // bytes DE AD BE EF
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS, at(11us)), CAN_MB_PENDING);
    EXPECT_TRUE(rd(CAN_STATUS, at(11us)) & CAN_STATUS_TX_BUSY);

    bus.exchange(at(100us)); // starts at 10 us: committed; ends at 10 + 162 us
    ASSERT_EQ(peer.received.size(), 1u);
    EXPECT_EQ(peer.received[0].first, frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}));
    EXPECT_EQ(peer.received[0].second, at(172us));
    // Done only at its end time (the vECU's event queue).
    ctx.events().run_due(at(171us));
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS, at(171us)), CAN_MB_PENDING);
    EXPECT_FALSE(line.level());
    ctx.events().run_due(at(172us));
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS, at(172us)), CAN_MB_DONE);
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_TS_LO), 172'000u);
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_TS_HI), 0u);
    EXPECT_EQ(rd(CAN_INT_STATUS), CAN_INT_TX_DONE(0));
    EXPECT_EQ(rd(CAN_INT_MASKED), CAN_INT_TX_DONE(0));
    EXPECT_TRUE(line.level());
    EXPECT_EQ(rd(CAN_TX_COUNT), 1u);
    EXPECT_FALSE(rd(CAN_STATUS) & CAN_STATUS_TX_BUSY);
    wr(CAN_INT_CLEAR, CAN_INT_TX_DONE(0));
    EXPECT_FALSE(line.level());
    EXPECT_EQ(rd(CAN_INT_STATUS), 0u);
}

TEST_F(CanControllerTest, ExtendedAndRemoteFramesFromTheMailbox)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    load_mailbox(1, CAN_ID_IDE | 0x1234567, 2, 0xBBAA, 0, at(0us));
    load_mailbox(2, CAN_ID_RTR | 0x7FF, 3, 0, 0, at(0us));
    bus.exchange(at(1ms));
    ASSERT_EQ(peer.received.size(), 2u);
    EXPECT_EQ(peer.received[0].first, frame(0x1234567, {0xAA, 0xBB}, true)); // base 0x048 < 0x7FF
    can_frame r;
    r.id = 0x7FF;
    r.remote = true;
    r.dlc = 3;
    EXPECT_EQ(peer.received[1].first, r);
}

TEST_F(CanControllerTest, MailboxesGoOutInIdentifierOrder)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    load_mailbox(0, 0x300, 0, 0, 0, at(5us));
    load_mailbox(1, 0x100, 0, 0, 0, at(5us));
    load_mailbox(2, 0x200, 0, 0, 0, at(5us));
    bus.exchange(at(2ms));
    ASSERT_EQ(peer.received.size(), 3u);
    EXPECT_EQ(peer.received[0].first.id, 0x100u);
    EXPECT_EQ(peer.received[1].first.id, 0x200u);
    EXPECT_EQ(peer.received[2].first.id, 0x300u);
    ctx.events().run_due(at(2ms));
    EXPECT_EQ(rd(CAN_INT_STATUS), CAN_INT_TX_DONE(0) | CAN_INT_TX_DONE(1) | CAN_INT_TX_DONE(2));
    // Mailbox 1 (0x100) ended first.
    EXPECT_LT(rd(CAN_MB(1) + CAN_MB_TS_LO), rd(CAN_MB(2) + CAN_MB_TS_LO));
    EXPECT_LT(rd(CAN_MB(2) + CAN_MB_TS_LO), rd(CAN_MB(0) + CAN_MB_TS_LO));
}

TEST_F(CanControllerTest, ReceivedFramesBecomeVisibleAtTheirDeliveryTime)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    wr(CAN_INT_ENABLE, CAN_INT_RX_PENDING);
    // Ends at 162 us, after the boundary 100 us: visible exactly at 162 us.
    peer.send(frame(0x321, {1, 2, 3, 4, 5, 6, 7, 8}), at(0us));
    bus.exchange(at(100us));
    const sim_time end = at(0us) + bus.frame_duration(frame(0x321, {1, 2, 3, 4, 5, 6, 7, 8}));
    ASSERT_GT(end, at(100us));
    ctx.events().run_due(end - 1ns);
    EXPECT_EQ(rd(CAN_STATUS), 0u);
    EXPECT_FALSE(line.level());
    ctx.events().run_due(end);
    EXPECT_TRUE(line.level());
    EXPECT_EQ(rd(CAN_STATUS), CAN_STATUS_RX_PENDING | (1u << 8));
    EXPECT_EQ(rd(CAN_RX_ID), 0x321u);
    EXPECT_EQ(rd(CAN_RX_DLC), 8u);
    EXPECT_EQ(rd(CAN_RX_DATA_LO), 0x04030201u);
    EXPECT_EQ(rd(CAN_RX_DATA_HI), 0x08070605u);
    EXPECT_EQ(rd(CAN_RX_TS_LO), static_cast<std::uint32_t>(end.time_since_epoch().count()));
    wr(CAN_RX_POP, 1);
    EXPECT_FALSE(line.level());
    EXPECT_EQ(rd(CAN_STATUS), 0u);
    EXPECT_EQ(rd(CAN_RX_COUNT), 1u);

    // Ends at 1.306 ms, before the boundary 2 ms: it was decided at the boundary, so the vECU sees it when it
    // resumes there (the event is already due), with its true end time.
    peer.send(frame(0x0), at(1200us));
    bus.exchange(at(2ms));
    ctx.events().run_due(at(2ms));
    EXPECT_TRUE(line.level());
    EXPECT_EQ(rd(CAN_RX_TS_LO), 1'306'000u);
    EXPECT_EQ(rd(CAN_RX_ID), 0u);
}

TEST_F(CanControllerTest, AcceptanceFilters)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    // No filter enabled: everything.
    peer.send(frame(0x7AB), at(0us));
    bus.exchange(at(1ms));
    ctx.events().run_due(at(1ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 1u);
    wr(CAN_RX_POP, 1);
    // Filter 0: standard 0x100..0x10F; filter 2: extended 0x18DAF100 exactly.
    wr(CAN_FILTER(0) + CAN_FILTER_ID, 0x100);
    wr(CAN_FILTER(0) + CAN_FILTER_MASK, CAN_ID_IDE | 0x7F0);
    wr(CAN_FILTER(0) + CAN_FILTER_CTRL, 1);
    wr(CAN_FILTER(2) + CAN_FILTER_ID, CAN_ID_IDE | 0x18DAF100);
    wr(CAN_FILTER(2) + CAN_FILTER_MASK, CAN_ID_IDE | 0x1FFFFFFF);
    wr(CAN_FILTER(2) + CAN_FILTER_CTRL, 1);
    for (const auto& f : {frame(0x105), frame(0x205), frame(0x105, {}, true), frame(0x18DAF100, {}, true),
                          frame(0x18DAF101, {}, true), frame(0x10F)})
        peer.send(f, at(1ms));
    bus.exchange(at(5ms));
    ctx.events().run_due(at(5ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 1u + 3u);
    EXPECT_EQ(rd(CAN_RX_FILTERED), 3u);
    // FIFO order = bus order: 0x105, 0x10F, then the extended one (base 0x636).
    EXPECT_EQ(rd(CAN_RX_ID), 0x105u);
    wr(CAN_RX_POP, 1);
    EXPECT_EQ(rd(CAN_RX_ID), 0x10Fu);
    wr(CAN_RX_POP, 1);
    EXPECT_EQ(rd(CAN_RX_ID), CAN_ID_IDE | 0x18DAF100u);
}

TEST_F(CanControllerTest, FifoOverflowSetsTheFlagAndCountsDrops)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    wr(CAN_INT_ENABLE, CAN_INT_RX_OVERFLOW);
    for (unsigned i = 0; i < 18; ++i) peer.send(frame(0x400 + i, {static_cast<std::uint8_t>(i)}), at(0us));
    bus.exchange(at(10ms));
    ctx.events().run_due(at(10ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 16u);
    EXPECT_EQ(rd(CAN_RX_DROPPED), 2u);
    EXPECT_EQ(CAN_STATUS_RX_LEVEL(rd(CAN_STATUS)), 16u);
    EXPECT_TRUE(rd(CAN_STATUS) & CAN_STATUS_RX_OVERFLOW);
    EXPECT_TRUE(rd(CAN_INT_STATUS) & CAN_INT_RX_OVERFLOW);
    EXPECT_TRUE(line.level());
    // The oldest 16 are kept.
    EXPECT_EQ(rd(CAN_RX_ID), 0x400u);
    wr(CAN_INT_CLEAR, CAN_INT_RX_OVERFLOW);
    EXPECT_FALSE(line.level());
    EXPECT_FALSE(rd(CAN_STATUS) & CAN_STATUS_RX_OVERFLOW);
    for (unsigned i = 0; i < 16; ++i) wr(CAN_RX_POP, 1);
    EXPECT_EQ(rd(CAN_STATUS), 0u);
    wr(CAN_RX_POP, 1); // empty: logged, ignored
    EXPECT_NE(ctx.log_history().find("RX_POP with an empty receive FIFO"), std::string::npos);
}

TEST_F(CanControllerTest, AbortWithdrawsARequestThatHasNotStarted)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    // Aborted before the boundary: never handed to the bus.
    load_mailbox(0, 0x111, 0, 0, 0, at(10us));
    wr(CAN_MB(0) + CAN_MB_CMD, CAN_CMD_ABORT, at(20us));
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS), CAN_MB_ABORTED);
    // Handed to the bus while the peer's frame occupies it, aborted in the next quantum: withdrawn.
    peer.send(frame(0x001, {1, 2, 3, 4, 5, 6, 7, 8}), at(0us));
    load_mailbox(1, 0x222, 0, 0, 0, at(50us));
    bus.exchange(at(100us));
    EXPECT_EQ(rd(CAN_MB(1) + CAN_MB_STATUS), CAN_MB_PENDING);
    wr(CAN_MB(1) + CAN_MB_CMD, CAN_CMD_ABORT, at(120us));
    EXPECT_EQ(rd(CAN_MB(1) + CAN_MB_STATUS), CAN_MB_ABORTED);
    bus.exchange(at(1ms));
    EXPECT_EQ(bus.stats().frames, 1u);
    // Already on the wire: the abort has no effect, the frame completes.
    load_mailbox(2, 0x333, 0, 0, 0, at(1100us));
    bus.exchange(at(1150us)); // started at 1100 us, ends at 1206 us
    wr(CAN_MB(2) + CAN_MB_CMD, CAN_CMD_ABORT, at(1160us));
    ctx.events().run_due(at(1206us));
    EXPECT_EQ(rd(CAN_MB(2) + CAN_MB_STATUS), CAN_MB_DONE);
    EXPECT_EQ(bus.stats().frames, 2u);
}

TEST_F(CanControllerTest, DisabledControllerRefusesAndLoopbackReceivesOwnFrames)
{
    wr(CAN_INT_ENABLE, CAN_INT_ERROR);
    load_mailbox(0, 0x10, 0, 0, 0, at(0us));
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS), CAN_MB_ERROR);
    EXPECT_TRUE(line.level());
    wr(CAN_INT_CLEAR, CAN_INT_ERROR);
    peer.send(frame(0x20), at(0us));
    bus.exchange(at(1ms));
    ctx.events().run_due(at(1ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 0u); // not on the bus
    EXPECT_EQ(bus.stats().frames, 1u);

    wr(CAN_CTRL, CAN_CTRL_ENABLE, at(1ms));
    load_mailbox(0, 0x30, 9, 0, 0, at(1ms)); // DLC 9
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS), CAN_MB_ERROR);
    load_mailbox(0, 0x800, 0, 0, 0, at(1ms)); // 12 bits without IDE
    EXPECT_EQ(rd(CAN_MB(0) + CAN_MB_STATUS), CAN_MB_ERROR);

    wr(CAN_CTRL, CAN_CTRL_ENABLE | CAN_CTRL_LOOPBACK, at(1ms));
    load_mailbox(0, 0x40, 1, 0x5A, 0, at(1ms));
    bus.exchange(at(2ms));
    ctx.events().run_due(at(2ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 1u);
    EXPECT_EQ(rd(CAN_RX_ID), 0x40u);
    EXPECT_EQ(rd(CAN_RX_DATA_LO), 0x5Au);
    EXPECT_EQ(rd(CAN_RX_TS_LO), rd(CAN_MB(0) + CAN_MB_TS_LO));
}

TEST_F(CanControllerTest, AStoppedVecuIgnoresFrames)
{
    wr(CAN_CTRL, CAN_CTRL_ENABLE);
    peer.send(frame(0x1), at(0us));
    bus.exchange(at(100us)); // delivered at 106 us, not yet visible
    can->stop_receiving();   // the vECU exited: its events will not run any more
    peer.send(frame(0x2), at(200us));
    bus.exchange(at(1ms));
    EXPECT_FALSE(ctx.events().next());
    ctx.events().run_due(at(1ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 0u);
    can->reset(); // a new firmware: receives again
    wr(CAN_CTRL, CAN_CTRL_ENABLE, at(1ms));
    peer.send(frame(0x3), at(1ms));
    bus.exchange(at(2ms));
    ctx.events().run_due(at(2ms));
    EXPECT_EQ(rd(CAN_RX_COUNT), 1u);
}

// --- firmware on two vECUs --------------------------------------------------------------------------------------

namespace {

struct ping_round {
    std::uint64_t sent, reply_end, seen;
    std::vector<unsigned> data;
};

std::vector<ping_round> ping_rounds(const std::string& uart)
{
    std::vector<ping_round> out;
    for (const auto& l : lines_of(uart)) {
        std::istringstream s(l);
        std::string w;
        unsigned r;
        ping_round p;
        if (!(s >> w) || w != "round") continue;
        s >> r >> w >> p.sent >> w >> p.reply_end >> w >> p.seen >> w;
        for (unsigned b; s >> std::hex >> b;) p.data.push_back(b);
        out.push_back(p);
    }
    return out;
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> pong_requests(const std::string& uart)
{
    std::vector<std::pair<std::uint64_t, std::uint64_t>> out;
    for (const auto& l : lines_of(uart)) {
        std::istringstream s(l);
        std::string w;
        unsigned r;
        std::uint64_t end, seen;
        if (!(s >> w) || w != "request") continue;
        s >> r >> w >> end >> w >> seen;
        out.push_back({end, seen});
    }
    return out;
}

/// The first boundary after `t` (a frame started at t is decided there).
std::uint64_t boundary_after(std::uint64_t t, sim_duration q) { return (t / q.count() + 1) * q.count(); }

} // namespace

class CanPingPong : public ::testing::TestWithParam<sim_duration> {};

TEST_P(CanPingPong, LatencyFollowsTheFrameTimeAndTheQuantumRule)
{
    const sim_duration q = GetParam();
    test::temp_dir dir;
    auto c = test::config_of({"can_ping", "can_pong"}, q);
    c.can[0].trace = dir.path() / "can0.log";
    const auto r = test::run_platform(c, at(1s));
    ASSERT_EQ(r[0].state, vecu_state::exited) << r[0].fault << r[0].uart;
    ASSERT_EQ(r[1].state, vecu_state::exited) << r[1].fault << r[1].uart;
    EXPECT_EQ(r[0].exit_code, 0u) << r[0].uart;
    EXPECT_EQ(r[1].exit_code, 0u) << r[1].uart;
    const auto rounds = ping_rounds(r[0].uart);
    const auto requests = pong_requests(r[1].uart);
    ASSERT_EQ(rounds.size(), 5u) << r[0].uart;
    ASSERT_EQ(requests.size(), 5u) << r[1].uart;
    EXPECT_NE(r[0].uart.find("tx 5 rx 5"), std::string::npos) << r[0].uart;
    EXPECT_NE(r[1].uart.find("tx 5 rx 5 filtered 0"), std::string::npos) << r[1].uart;

    can_bus timing("t", 500'000);
    const std::uint64_t slack = 20'000; // interrupt entry + handler up to the time read: well under 2000 instructions
    const auto trace = lines_of(read_all(dir.path() / "can0.log"));
    ASSERT_EQ(trace.size(), 10u);
    for (unsigned i = 0; i < 5; ++i) {
        const auto req = frame(0x100, {static_cast<std::uint8_t>(i), 1, 2, 3, 4, 5, 6, 7});
        const auto req_len = static_cast<std::uint64_t>(timing.frame_duration(req).count());
        const auto [req_end, req_seen] = requests[i];
        // The request started after ping asked for it (the bus is idle) and no later than a few instructions on.
        EXPECT_GE(req_end - req_len, rounds[i].sent);
        EXPECT_LE(req_end - req_len, rounds[i].sent + slack);
        // Pong saw it not before its end, not before the boundary that decided it, and promptly after both.
        const std::uint64_t visible = std::max(req_end, boundary_after(req_end - req_len, q));
        EXPECT_GE(req_seen, visible) << "round " << i;
        EXPECT_LE(req_seen, visible + slack) << "round " << i;
        // The answer: inverted bytes, on the wire after pong saw the request.
        std::vector<unsigned> want;
        for (unsigned b : std::vector<unsigned>{i, 1, 2, 3, 4, 5, 6, 7}) want.push_back(~b & 0xFFu);
        EXPECT_EQ(rounds[i].data, want);
        can_frame ans = frame(0x200);
        ans.dlc = 8;
        for (unsigned k = 0; k < 8; ++k) ans.data[k] = static_cast<std::uint8_t>(want[k]);
        const auto ans_len = static_cast<std::uint64_t>(timing.frame_duration(ans).count());
        EXPECT_GE(rounds[i].reply_end - ans_len, req_seen);
        EXPECT_LE(rounds[i].reply_end - ans_len, req_seen + slack);
        const std::uint64_t ans_visible = std::max(rounds[i].reply_end, boundary_after(rounds[i].reply_end - ans_len, q));
        EXPECT_GE(rounds[i].seen, ans_visible);
        EXPECT_LE(rounds[i].seen, ans_visible + slack);
        // The trace holds both at their end times.
        EXPECT_EQ(trace[2 * i], candump_line(req, sim_time{sim_duration{req_end}}, "can0"));
        EXPECT_EQ(trace[2 * i + 1], candump_line(ans, sim_time{sim_duration{rounds[i].reply_end}}, "can0"));
    }
    for (const auto& [end, seen] : requests) {
        if (q == 100us) {
            // Frames of ~240 us outlast a 100 us quantum: each was decided before it ended, delivery is exact.
            EXPECT_LE(seen - end, slack);
        } else {
            // A 1 ms quantum: ping sends just after a boundary, the frame ends ~240 us later and is seen at the
            // next boundary: the latency is rounded up to the quantum.
            EXPECT_GE(seen - end, 500'000u);
            EXPECT_EQ(seen / 1'000'000, (end / 1'000'000) + 1);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Quanta, CanPingPong, ::testing::Values(sim_duration{100us}, sim_duration{1ms}),
                         [](const auto& info) { return std::to_string(info.param.count() / 1000) + "us"; });

TEST(CanFirmware, LowerIdentifierWinsArbitrationBetweenTwoVecus)
{
    test::temp_dir dir;
    // ecu0 sends 0x300 at 450 us (occupies the bus past 500 us) and 0x120 at 500 us; ecu1 sends 0x110 at 500 us.
    auto c = test::config_of({"can_arb_high", "can_arb_low"}, 100us);
    c.can[0].trace = dir.path() / "can0.log";
    platform p(c);
    p.run(at(1s));
    p.finish();
    const auto trace = lines_of(read_all(dir.path() / "can0.log"));
    ASSERT_EQ(trace.size(), 3u);
    EXPECT_NE(trace[0].find(" can0 300#0000000000000000"), std::string::npos) << trace[0];
    EXPECT_NE(trace[1].find(" can0 110#ABCD"), std::string::npos) << trace[1];
    EXPECT_NE(trace[2].find(" can0 120#ABCD"), std::string::npos) << trace[2];
    EXPECT_EQ(p.find_bus("can0").stats().arbitration_losses, 1u);
    auto done = [](const std::string& uart) {
        const auto pos = uart.find("done ");
        return pos == std::string::npos ? 0ull : std::stoull(uart.substr(pos + 5));
    };
    const auto high = done(p.vecus()[0]->uart_history()), low = done(p.vecus()[1]->uart_history());
    ASSERT_GT(low, 0u) << p.vecus()[1]->uart_history();
    // 0x120 starts right when 0x110 ends.
    EXPECT_EQ(high - low, static_cast<std::uint64_t>(p.find_bus("can0").frame_duration(frame(0x120, {0xAB, 0xCD})).count()));
}

TEST(CanFirmware, FiltersAndFifoOverflowThroughTheBsp)
{
    // ecu0 sends 0x080..0x0A7; ecu1 accepts the 20 even identifiers, keeps 16 in its FIFO and loses 4.
    const auto r = test::run_platform(test::config_of({"can_burst_tx", "can_burst_rx"}, 100us), at(1s));
    ASSERT_EQ(r[0].state, vecu_state::exited) << r[0].fault;
    ASSERT_EQ(r[1].state, vecu_state::exited) << r[1].fault;
    EXPECT_EQ(r[0].uart, "sent 40\n");
    std::string fifo = "fifo";
    for (unsigned i = 0; i < 32; i += 2) {
        char b[16];
        std::snprintf(b, sizeof b, " %03x:%u", 0x080 + i, i);
        fifo += b;
    }
    EXPECT_EQ(r[1].uart, "rx 16 filtered 20 dropped 4 overflow 1 level 16\n" + fifo + "\nafter clear overflow 0\n");
}

TEST(CanFirmware, TraceAndUartAreIdenticalForOneAndTwoThreads)
{
    test::temp_dir dir;
    auto run = [&](const std::string& strategy, unsigned threads, const std::string& file) {
        auto c = test::config_of({"can_ping", "can_pong"}, 100us, strategy, threads);
        c.can[0].trace = dir.path() / file;
        auto r = test::run_platform(c, at(1s));
        return std::make_pair(r, read_all(dir.path() / file));
    };
    const auto [single, single_trace] = run("single-thread", 0, "single.log");
    const auto [two, two_trace] = run("per-vecu-threads", 2, "two.log");
    ASSERT_FALSE(single_trace.empty());
    EXPECT_EQ(single_trace, two_trace);
    ASSERT_EQ(single.size(), two.size());
    for (std::size_t i = 0; i < single.size(); ++i) {
        EXPECT_EQ(single[i].uart, two[i].uart);
        EXPECT_EQ(single[i].cycles, two[i].cycles);
        EXPECT_EQ(single[i].instructions, two[i].instructions);
    }
}

TEST(CanPlatform, BusesFromTheConfigAndVecusOnThem)
{
    auto c = test::config_of({"can_arb_low", "can_arb_low", "can_arb_low"}, 100us);
    c.can = {can_bus_config{"body", 250'000, {}}, can_bus_config{"chassis", 1'000'000, {}}};
    c.vecus[1].can_bus_name = "chassis";
    platform p(c);
    ASSERT_EQ(p.can_buses().size(), 2u);
    EXPECT_EQ(p.can_buses()[0]->name(), "body");
    EXPECT_EQ(p.find_bus("chassis").bitrate(), 1'000'000u);
    EXPECT_THROW(p.find_bus("can0"), error);
    // A tool's node attached before the run sees the frames of the vECUs on its bus.
    peer_node tool;
    p.find_bus("body").attach(tool);
    p.run(at(10ms));
    ASSERT_EQ(tool.received.size(), 2u); // ecu0 and ecu2; ecu1 is on chassis
    EXPECT_EQ(p.find_bus("chassis").stats().frames, 1u);

    c.vecus[2].can_bus_name = "nope";
    try {
        platform bad(c);
        FAIL() << "unknown bus accepted";
    } catch (const error& e) {
        EXPECT_NE(std::string(e.what()).find("no CAN bus named 'nope'"), std::string::npos) << e.what();
    }
}
