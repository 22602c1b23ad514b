// The CAN bus model alone: bit counts, CRC, arbitration, the boundary time model, the candump trace.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include "adas/core/error.h"
#include "adas/vp/can.h"
#include "support/temp_dir.h"
#include "vp_test_support.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {

sim_time at(sim_duration d) { return sim_time{d}; }

using adas::vp::test::frame;

can_frame remote(std::uint32_t id, std::uint8_t dlc, bool extended = false)
{
    can_frame f;
    f.id = id;
    f.extended = extended;
    f.remote = true;
    f.dlc = dlc;
    return f;
}

/// A scripted node: sends what the test queues, records what the bus tells it.
class test_node : public can_node {
public:
    explicit test_node(std::string name) : name_(std::move(name)) {}
    std::string can_node_name() const override { return name_; }
    std::vector<can_tx_request> take_tx_requests() override { return std::exchange(requests, {}); }
    std::vector<std::uint32_t> take_tx_aborts() override { return std::exchange(aborts, {}); }
    void transmitted(std::uint32_t tag, sim_time t) override { sent.push_back({tag, t}); }
    void receive(const can_frame& f, sim_time t) override { received.push_back({f, t}); }

    void send(const can_frame& f, sim_time t, std::uint32_t tag = 0) { requests.push_back({f, t, tag}); }

    std::vector<can_tx_request> requests;
    std::vector<std::uint32_t> aborts;
    std::vector<std::pair<std::uint32_t, sim_time>> sent;
    std::vector<std::pair<can_frame, sim_time>> received;

private:
    std::string name_;
};

std::string read_all(const std::filesystem::path& p)
{
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

// --- bit counting ---------------------------------------------------------------------------------------------

TEST(CanFrameBits, StandardIdZeroNoDataIsMaximallyStuffed)
{
    // SOF 0, ID 00000000000, RTR 0, IDE 0, r0 0, DLC 0000: 19 dominant bits. The CRC-15 of an all-zero message
    // with initial value 0 is 0, so 15 more zeros: 34 zeros in a row. A stuff bit (1) follows zeros 5, 10, 15,
    // 20, 25 and 30 (the stuff bit itself breaks the run, so the next 5 zeros make the next run): 6 stuff bits,
    // zeros 31..34 are only 4. Then CRC delimiter, ACK, ACK delimiter, 7 EOF, 3 intermission = 13 bits.
    // 34 + 6 + 13 = 53.
    const auto f = frame(0x000);
    EXPECT_EQ(can_frame_crc(f), 0u);
    EXPECT_EQ(can_frame_bits(f), 53u);
}

TEST(CanFrameBits, TypicalStandardDataFrame)
{
    // ID 0x123 DLC 4 DE AD BE EF. Unstuffed SOF..data (51 bits):
    //   0 00100100011 0 0 0 0100 11011110 10101101 10111110 11101111
    // then the CRC 0x4E6B = 100111001101011 (15 bits): 66 bits in all. Runs of 5 equal bits: none up to the
    // data; "0 0 0 0" after the ID (RTR IDE r0 + the DLC's first 0) is only 4 zeros because the ID ends in 1.
    // In BE EF = 10111110 11101111 the run 11111 of BE (bits 37..41, 0-based) gets a stuff 0; EF's 1111 plus
    // the CRC's first 1 (bits 47..51 = 11111: "1111" then CRC "1") gets another: 2 stuff bits.
    // 66 + 2 + 13 = 81 bits.
    const auto f = frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
    EXPECT_EQ(can_frame_crc(f), 0x4E6Bu);
    EXPECT_EQ(can_frame_bits(f), 81u);
}

TEST(CanFrameBits, RemoteExtendedAndFullFrames)
{
    // Remote 0x123 DLC 4: 19 bits SOF..DLC + 15 CRC, no data; no run of 5 anywhere: 34 + 13 = 47.
    EXPECT_EQ(can_frame_bits(remote(0x123, 4)), 47u);
    // Extended 0 DLC 0: SOF + 11 zeros, SRR 1, IDE 1, 18 zeros + RTR r1 r0 + DLC = 7 zeros, CRC; 39 + 15 = 54
    // unstuffed, 7 stuff bits (2 in the base ID, 5 in the 25 zeros after IDE and the CRC's leading zeros).
    EXPECT_EQ(can_frame_bits(frame(0, {}, true)), 54u + 7u + 13u);
    // 0x7FF with 8 x FF: 83 + 15 unstuffed, one stuff bit per 5 ones in the long run: 15 stuff bits.
    EXPECT_EQ(can_frame_bits(frame(0x7FF, {0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF})), 98u + 15u + 13u);
    // Bounds of classic CAN: a standard frame is 47 .. 135 bits with intermission, an extended 67 .. 160.
    for (unsigned dlc = 0; dlc <= 8; ++dlc)
        for (std::uint32_t id : {0x000u, 0x555u, 0x7FFu, 0x0F0u}) {
            can_frame f = frame(id);
            f.dlc = static_cast<std::uint8_t>(dlc);
            const unsigned base = 47 + 8 * dlc;
            EXPECT_GE(can_frame_bits(f), base);
            EXPECT_LE(can_frame_bits(f), base + (34 + 8 * dlc - 1) / 4);
        }
}

TEST(CanFrameBits, CrcOfMessageFollowedByItsCrcIsZero)
{
    // The defining property of a CRC: shifting the remainder in after the message leaves 0. Checked by
    // recomputing over the message + CRC bits with the same polynomial, for several frames.
    for (const auto& f : {frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), frame(0x7FF, {1}), frame(0x1ABCDE, {9, 8, 7}, true),
                          remote(0x55, 2)}) {
        const std::uint16_t crc = can_frame_crc(f);
        // The CRC register after the message is `crc`; feeding its own 15 bits must clear it.
        std::uint16_t reg = crc;
        for (int i = 14; i >= 0; --i) {
            const bool next = (((crc >> i) & 1u) != 0) != (((reg >> 14) & 1u) != 0);
            reg = static_cast<std::uint16_t>((reg << 1) & 0x7FFF);
            if (next) reg ^= 0x4599;
        }
        EXPECT_EQ(reg, 0u) << std::hex << f.id;
        EXPECT_NE(crc, can_frame_crc(frame(f.id ^ 1, {}, f.extended))) << "CRC must depend on the identifier";
    }
}

TEST(CanFrameBits, RejectsInvalidFrames)
{
    can_frame f = frame(0x123);
    f.dlc = 9;
    EXPECT_THROW(can_frame_bits(f), error);
    EXPECT_THROW(can_frame_bits(frame(0x800)), error);
    EXPECT_NO_THROW(can_frame_bits(frame(0x800, {}, true)));
    EXPECT_THROW(can_frame_bits(frame(1u << 29, {}, true)), error);
}

// --- arbitration ----------------------------------------------------------------------------------------------

TEST(CanArbitration, StandardBeatsExtendedWithTheSameBaseId)
{
    const auto std_data = frame(0x100);
    const auto ext = frame((0x100u << 18) | 5, {}, true);
    const auto ext_lower_base = frame((0x0FFu << 18) | 0x3FFFF, {}, true);
    EXPECT_LT(can_arbitration_key(std_data), can_arbitration_key(ext));                // RTR 0 vs SRR 1
    EXPECT_LT(can_arbitration_key(remote(0x100, 0)), can_arbitration_key(ext));        // RTR 1 = SRR 1, IDE 0 < 1
    EXPECT_LT(can_arbitration_key(ext_lower_base), can_arbitration_key(std_data));     // base 0x0FF < 0x100
    EXPECT_LT(can_arbitration_key(std_data), can_arbitration_key(remote(0x100, 0)));   // data beats remote
    EXPECT_LT(can_arbitration_key(frame(0x100u << 18, {}, true)), can_arbitration_key(ext));
    EXPECT_LT(can_arbitration_key(ext), can_arbitration_key(remote((0x100u << 18) | 5, 0, true)));
}

TEST(CanBus, ThreeSimultaneousRequestsGoInIdentifierOrder)
{
    can_bus bus("can0", 500'000);
    test_node a("a"), b("b"), c("c");
    bus.attach(a);
    bus.attach(b);
    bus.attach(c);
    a.send(frame(0x300), at(10us), 1);
    b.send(frame(0x100), at(10us), 2);
    c.send(frame(0x200), at(10us), 3);
    bus.exchange(at(10ms));

    ASSERT_EQ(b.sent.size(), 1u);
    ASSERT_EQ(c.sent.size(), 1u);
    ASSERT_EQ(a.sent.size(), 1u);
    const auto t1 = at(10us) + bus.frame_duration(frame(0x100));
    const auto t2 = t1 + bus.frame_duration(frame(0x200));
    const auto t3 = t2 + bus.frame_duration(frame(0x300));
    EXPECT_EQ(b.sent[0], std::make_pair(2u, t1));
    EXPECT_EQ(c.sent[0], std::make_pair(3u, t2));
    EXPECT_EQ(a.sent[0], std::make_pair(1u, t3));
    // Every node receives the others' frames, in bus order.
    ASSERT_EQ(a.received.size(), 2u);
    EXPECT_EQ(a.received[0].first.id, 0x100u);
    EXPECT_EQ(a.received[1].first.id, 0x200u);
    EXPECT_EQ(a.received[1].second, t2);
    EXPECT_EQ(bus.stats().frames, 3u);
    EXPECT_EQ(bus.stats().arbitration_losses, 3u); // 0x200 and 0x300 lose once, 0x300 again
    EXPECT_EQ(bus.stats().bits, can_frame_bits(frame(0x100)) + can_frame_bits(frame(0x200)) + can_frame_bits(frame(0x300)));
    EXPECT_EQ(bus.stats().busy, t3 - at(10us));
}

TEST(CanBus, LoserRetriesAtTheNextIdleAndARunningFrameIsNotPreempted)
{
    can_bus bus("can0", 500'000);
    test_node a("a"), b("b"), c("c");
    bus.attach(a);
    bus.attach(b);
    bus.attach(c);
    a.send(frame(0x200, {1, 2}), at(0us));
    c.send(frame(0x300), at(0us));
    b.send(frame(0x100), at(20us)); // arrives while 0x200 is on the wire
    bus.exchange(at(1ms));
    const auto end_a = at(0us) + bus.frame_duration(frame(0x200, {1, 2}));
    ASSERT_EQ(a.sent.size(), 1u);
    EXPECT_EQ(a.sent[0].second, end_a);
    // At the next idle both 0x100 (late) and 0x300 (lost at 0) compete; 0x100 wins.
    const auto end_b = end_a + bus.frame_duration(frame(0x100));
    ASSERT_EQ(b.sent.size(), 1u);
    EXPECT_EQ(b.sent[0].second, end_b);
    ASSERT_EQ(c.sent.size(), 1u);
    EXPECT_EQ(c.sent[0].second, end_b + bus.frame_duration(frame(0x300)));
    EXPECT_EQ(bus.stats().arbitration_losses, 2u);
}

TEST(CanBus, FrameTimesAt500kbit)
{
    can_bus bus("can0", 500'000);
    EXPECT_EQ(bus.bit_time(), 2000ns);
    const auto f = frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
    EXPECT_EQ(bus.frame_duration(f), 162us); // 81 bits x 2 us
    test_node a("a"), b("b");
    bus.attach(a);
    bus.attach(b);
    a.send(f, at(1ms));
    bus.exchange(at(2ms));
    ASSERT_EQ(b.received.size(), 1u);
    EXPECT_EQ(b.received[0].first, f);
    EXPECT_EQ(b.received[0].second, at(1162us));
    EXPECT_TRUE(a.received.empty()); // the sender does not receive its own frame
    EXPECT_DOUBLE_EQ(bus.load(2ms), 162.0 / 2000.0);
    EXPECT_EQ(bus.idle_at(), at(1162us));
}

TEST(CanBus, BitratesThatDoNotDivideASecondRoundEachFrame)
{
    can_bus bus("can0", 300'000);
    EXPECT_EQ(bus.bit_time(), 3333ns);
    EXPECT_EQ(bus.frame_duration(frame(0)), sim_duration{176'667}); // 53 bits x 1e9 / 3e5 = 176666.67 ns
    EXPECT_EQ(can_bus("x", 1'000'000).frame_duration(frame(0)), 53us);
    EXPECT_THROW(can_bus("x", 0), error);
}

TEST(CanBus, BoundaryRule)
{
    can_bus bus("can0", 500'000);
    test_node a("a"), b("b");
    bus.attach(a);
    bus.attach(b);
    // Quantum 100 us. A frame requested at 20 us (53 bits = 106 us) started before the boundary 100 us: it is
    // committed there, and delivered at its true end 126 us, which lies after the boundary.
    a.send(frame(0), at(20us));
    bus.exchange(at(100us));
    ASSERT_EQ(b.received.size(), 1u);
    EXPECT_EQ(b.received[0].second, at(126us));
    // A request stamped exactly at the boundary 200 us waits for the next exchange (a frame starts only
    // strictly before the boundary).
    a.send(frame(0), at(200us));
    bus.exchange(at(200us));
    EXPECT_EQ(b.received.size(), 1u);
    // One that ends before the boundary is told at the boundary, with its true end time.
    bus.exchange(at(1000us));
    ASSERT_EQ(b.received.size(), 2u);
    EXPECT_EQ(b.received[1].second, at(306us));
    EXPECT_LT(b.received[1].second, at(1000us));
}

TEST(CanBus, AbortedRequestsNeverStart)
{
    can_bus bus("can0", 500'000);
    test_node a("a"), b("b");
    bus.attach(a);
    bus.attach(b);
    a.send(frame(0x10), at(0us), 7);
    a.send(frame(0x20), at(0us), 8);
    bus.exchange(at(50us)); // 0x10 starts at 0, 0x20 waits
    a.aborts = {7, 8};      // 7 is already on the wire: only 8 is withdrawn
    bus.exchange(at(1ms));
    ASSERT_EQ(a.sent.size(), 1u);
    EXPECT_EQ(a.sent[0].first, 7u);
    ASSERT_EQ(b.received.size(), 1u);
    EXPECT_EQ(bus.stats().frames, 1u);
}

TEST(CanBus, IdenticalIdentifiersGoInAttachOrder)
{
    can_bus bus("can0", 500'000);
    test_node a("a"), b("b");
    bus.attach(a);
    bus.attach(b);
    b.send(frame(0x42, {2}), at(0us));
    a.send(frame(0x42, {1}), at(0us));
    bus.exchange(at(1ms));
    ASSERT_EQ(a.sent.size(), 1u);
    ASSERT_EQ(b.sent.size(), 1u);
    EXPECT_LT(a.sent[0].second, b.sent[0].second);
}

// --- trace ----------------------------------------------------------------------------------------------------

TEST(CanTrace, CandumpLineFormat)
{
    EXPECT_EQ(candump_line(frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), at(1000250us), "can0"),
              "(0000000001.000250) can0 123#DEADBEEF");
    EXPECT_EQ(candump_line(frame(0x12345678, {0x01, 0xA0}, true), at(1999ns), "can1"),
              "(0000000000.000001) can1 12345678#01A0");
    EXPECT_EQ(candump_line(frame(0x5), at(3600s), "can0"), "(0000003600.000000) can0 005#");
    EXPECT_EQ(candump_line(remote(0x7FF, 0), at(0s), "can0"), "(0000000000.000000) can0 7FF#R");
    EXPECT_EQ(candump_line(remote(0x7FF, 4), at(0s), "can0"), "(0000000000.000000) can0 7FF#R4");
}

TEST(CanTrace, FileHoldsEveryFrameAtItsEndTime)
{
    adas::test_support::temp_dir dir;
    const auto file = dir.path() / "can0.log";
    {
        can_bus bus("can0", 500'000);
        bus.trace_to(file);
        test_node a("a"), b("b");
        bus.attach(a);
        bus.attach(b);
        a.send(frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), at(1ms));
        b.send(frame(0x0ABCDEF, {0x11}, true), at(1ms));
        bus.exchange(at(2ms));
        bus.flush();
        const auto ext_end = at(1ms) + bus.frame_duration(frame(0x0ABCDEF, {0x11}, true));
        const auto std_end = ext_end + 162us;
        // The extended frame goes first: its base identifier is 0x0ABCDEF >> 18 = 0x002 < 0x123.
        EXPECT_EQ(read_all(file), candump_line(frame(0x0ABCDEF, {0x11}, true), ext_end, "can0") + "\n" +
                                      candump_line(frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), std_end, "can0") + "\n");
    }
    EXPECT_THROW(can_bus("can0").trace_to(dir.path() / "no" / "such" / "dir.log"), error);
}

TEST(CanTrace, Log2ascReadsTheTrace)
{
    if (std::system("command -v log2asc > /dev/null 2>&1") != 0) GTEST_SKIP() << "log2asc (can-utils) not installed";
    adas::test_support::temp_dir dir;
    const auto file = dir.path() / "can0.log";
    {
        can_bus bus("can0", 500'000);
        bus.trace_to(file);
        test_node a("a"), b("b");
        bus.attach(a);
        bus.attach(b);
        // log2asc (2020.11) takes a first frame in second 0 for "no start time yet" and repeats its header for
        // every such frame, so this trace starts after 1 s.
        a.send(frame(0x123, {0xDE, 0xAD, 0xBE, 0xEF}), at(1s));
        b.send(remote(0x12345678, 2, true), at(1s + 500us));
        bus.exchange(at(2s));
    }
    const auto asc = dir.path() / "can0.asc";
    const std::string cmd = "log2asc -I " + file.string() + " -O " + asc.string() + " can0";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const auto text = read_all(asc);
    // log2asc prints times relative to the first frame (ended at 1.000162 s).
    const auto remote_end = at(1s + 500us) + can_bus("x").frame_duration(remote(0x12345678, 2, true));
    char second[32];
    std::snprintf(second, sizeof second, "%.6f", static_cast<double>((remote_end - at(1s + 162us)).count() / 1000) / 1e6);
    EXPECT_NE(text.find("0.000000 1  123             Rx   d 4 DE AD BE EF"), std::string::npos) << text;
    EXPECT_NE(text.find(std::string(second) + " 1  12345678x       Rx   r 2"), std::string::npos) << text;
}
