// The residual-bus node: two of them (RBS and an ECU's view) and a recorder on one CAN bus, stepped by hand in
// quanta; frames from FMI-side values, cycle alignment, decoding with the bus's delivery times, event messages,
// overruns, ignored frames and errors.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <map>

#include "adas/core/error.h"
#include "adas/vp/can.h"
#include "adas/vp/dbc.h"
#include "adas/vp/residual_bus.h"

using namespace adas;
using namespace adas::vp;
using namespace std::chrono_literals;

namespace {

sim_time at(sim_duration d) { return sim_time{d}; }

dbc::database adas_dbc() { return dbc::load(std::filesystem::path(ADAS_TEST_SOURCE_DIR) / "ecu_apps/dbc/adas.dbc"); }

/// Records what the bus delivers (a listener that never sends).
class recorder : public can_node {
public:
    std::string can_node_name() const override { return "rec"; }
    std::vector<can_tx_request> take_tx_requests() override { return {}; }
    void transmitted(std::uint32_t, sim_time) override {}
    void receive(const can_frame& f, sim_time t) override { frames.push_back({f, t}); }
    std::vector<std::pair<can_frame, sim_time>> frames;
    std::vector<sim_time> ends_of(std::uint32_t id) const
    {
        std::vector<sim_time> out;
        for (const auto& [f, t] : frames)
            if (f.id == id) out.push_back(t);
        return out;
    }
};

/// A bus with nodes, stepped as the platform does: exchange, then the nodes' boundary work.
struct bench {
    explicit bench(std::uint32_t bitrate = 500'000) : bus("can0", bitrate) {}
    can_bus bus;
    std::vector<residual_bus*> nodes;
    void boundary(sim_time t)
    {
        bus.exchange(t);
        for (auto* n : nodes) n->on_boundary(t);
    }
    void run(sim_time from, sim_time to, sim_duration q)
    {
        for (sim_time t = from; t <= to; t += q) boundary(t);
    }
};

} // namespace

TEST(ResidualBus, InputsAndOutputsFollowTheTransmitter)
{
    residual_bus rbs(adas_dbc());
    EXPECT_EQ(rbs.node(), "RBS");
    EXPECT_EQ(rbs.can_node_name(), "rbs");
    std::map<std::string, bool> input;
    for (const auto& e : rbs.endpoints()) input[e.signal->name] = e.input;
    EXPECT_TRUE(input.at("lane_d_left"));
    EXPECT_TRUE(input.at("throttle"));
    EXPECT_FALSE(input.at("steer_adas"));
    EXPECT_FALSE(input.at("gear_cmd"));
    EXPECT_FALSE(input.at("fwd_lka_mode")); // ATC_Status: between the vECUs, an output to the residual bus
    EXPECT_EQ(input.size(), 16u);
    // Initial values: the offset clamped into the range (−1 = no line), 0 for the others.
    EXPECT_EQ(rbs.get("lane_d_left"), -1);
    EXPECT_EQ(rbs.get("steer_adas"), 0);
    // Outputs cannot be set, unknown names are named.
    EXPECT_THROW(rbs.set("steer_adas", 1), adas::error);
    try {
        rbs.get("nope");
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("no signal 'nope'"), std::string::npos) << e.what();
    }
}

TEST(ResidualBus, FramesCarryTheValuesAndArriveAtTheBusTimes)
{
    bench b;
    residual_bus rbs(adas_dbc(), "RBS");
    residual_bus lka(adas_dbc(), "LKA"); // the ECU side of the same DBC
    recorder rec;
    b.bus.attach(rbs);
    b.bus.attach(lka);
    b.bus.attach(rec);
    b.nodes = {&rbs, &lka};

    rbs.set("lane_d_left", 1.5);
    rbs.set("lane_d_right", 2.25);
    rbs.set("veh_road_angle", -0.0123);
    rbs.set("engine_rpm", 2500.3); // 0.25 steps: 2500.25
    lka.set("steer_adas", 0.05);
    lka.set("adas_steer_active", 1);
    b.boundary(at(0ms)); // every cyclic message is due at 0: requests stamped 0
    EXPECT_EQ(lka.get("lane_d_left"), -1);
    b.boundary(at(1ms)); // the bus ran 0..1 ms: all five frames fit (≈ 0.5 ms at 500 kbit/s)
    EXPECT_NEAR(lka.get("lane_d_left"), 1.5, 1e-9);
    EXPECT_NEAR(lka.get("lane_d_right"), 2.25, 1e-9);
    EXPECT_NEAR(lka.get("veh_road_angle"), -0.0123, 1e-9);
    EXPECT_EQ(lka.get("engine_rpm"), 2500.25);
    EXPECT_NEAR(rbs.get("steer_adas"), 0.05, 1e-9);
    EXPECT_EQ(rbs.get("adas_steer_active"), 1);

    // Arbitration by identifier at t = 0, back to back: 0x100 (LKA), 0x200, 0x201, 0x210, 0x220 (RBS); nobody
    // plays ATC, so 0x110 never appears.
    ASSERT_EQ(rec.frames.size(), 5u);
    sim_time end = at(0ms);
    const std::uint32_t order[] = {0x100, 0x200, 0x201, 0x210, 0x220};
    for (std::size_t i = 0; i < 5; ++i) {
        EXPECT_EQ(rec.frames[i].first.id, order[i]);
        end += b.bus.frame_duration(rec.frames[i].first);
        EXPECT_EQ(rec.frames[i].second, end) << i;
    }
    // The packed bytes: lane_d_left 1.5 m → raw (1.5 + 1) / 0.001 = 2500 = 0x09C4, Intel → C4 09.
    EXPECT_EQ(rec.frames[1].first.dlc, 8);
    EXPECT_EQ(rec.frames[1].first.data[0], 0xC4);
    EXPECT_EQ(rec.frames[1].first.data[1], 0x09);
    EXPECT_EQ(rbs.stats().frames_sent, 4u);
    EXPECT_EQ(rbs.stats().frames_received, 1u);
    EXPECT_EQ(lka.stats().frames_received, 4u);
}

TEST(ResidualBus, CyclesAreAlignedToMultiplesOfTheCycleTime)
{
    bench b;
    residual_bus rbs(adas_dbc());
    recorder rec;
    b.bus.attach(rbs);
    b.bus.attach(rec);
    b.nodes = {&rbs};
    b.run(at(0ms), at(10ms), 1ms);
    // Every message of adas.dbc has a 2 ms cycle: requested at 0, 2, .., 8 ms (the 10 ms requests are pending).
    EXPECT_EQ(rec.ends_of(0x200).size(), 5u);
    EXPECT_EQ(rec.ends_of(0x210).size(), 5u);
    for (const auto t : rec.ends_of(0x210)) EXPECT_LT((t.time_since_epoch() % 2ms), 1ms);
    EXPECT_EQ(rbs.stats().frames_queued, 4u * 6u); // 0, 2, .., 10 ms
    EXPECT_EQ(rbs.stats().overruns, 0u);

    // A quantum of 1.5 ms: a 2 ms cycle due between boundaries is served at the next one (0, 3, 4.5, 6, 9, ...).
    bench c;
    residual_bus rbs2(adas_dbc());
    recorder rec2;
    c.bus.attach(rbs2);
    c.bus.attach(rec2);
    c.nodes = {&rbs2};
    c.run(at(0ms), at(12ms), 1500us);
    const auto ends = rec2.ends_of(0x220);
    const sim_duration first = ends.at(0).time_since_epoch();
    std::vector<sim_duration> starts;
    for (const auto t : ends) starts.push_back(t.time_since_epoch() - first);
    // Relative to the first frame (their lengths are equal: same data): 3, 4.5, 6, 9, 10.5 ms later.
    EXPECT_EQ(starts, (std::vector<sim_duration>{0ms, 3ms, 4500us, 6ms, 9ms, 10500us}));
}

TEST(ResidualBus, FramesEndingAfterTheBoundaryAreSeenAtTheirTime)
{
    residual_bus lka(adas_dbc(), "LKA");
    can_frame f;
    f.id = 0x200;
    f.dlc = 8;
    f.data = {0xC4, 0x09}; // lane_d_left 1.5 m
    lka.receive(f, at(1200us));
    lka.deliver(at(1ms));
    EXPECT_EQ(lka.get("lane_d_left"), -1);
    lka.deliver(at(1200us));
    EXPECT_NEAR(lka.get("lane_d_left"), 1.5, 1e-9);
    // Ignored: unknown identifiers, remote frames, frames shorter than the DBC's DLC, the node's own messages.
    can_frame unknown = f;
    unknown.id = 0x7FF;
    can_frame rtr = f;
    rtr.remote = true;
    can_frame shorty = f;
    shorty.dlc = 2;
    can_frame own = f;
    own.id = 0x100; // LKA_Steering is LKA's
    for (const auto& x : {unknown, rtr, shorty, own}) lka.receive(x, at(1300us));
    lka.deliver(at(2ms));
    EXPECT_EQ(lka.stats().frames_ignored, 4u);
    EXPECT_EQ(lka.stats().frames_received, 1u);
}

TEST(ResidualBus, EventMessagesGoOutOnChange)
{
    auto db = dbc::parse(R"(BU_: RBS ECU
BO_ 5 ev: 1 RBS
 SG_ v : 0|8@1+ (1,0) [0|255] "" ECU
)",
                         "ev.dbc");
    bench b;
    residual_bus rbs(db);
    recorder rec;
    b.bus.attach(rbs);
    b.bus.attach(rec);
    b.nodes = {&rbs};
    b.run(at(0ms), at(3ms), 1ms); // first boundary: sent once
    EXPECT_EQ(rec.frames.size(), 1u);
    rbs.set("v", 0.2); // rounds to the same raw value: nothing to send
    b.run(at(4ms), at(6ms), 1ms);
    EXPECT_EQ(rec.frames.size(), 1u);
    rbs.set("v", 7);
    b.run(at(7ms), at(9ms), 1ms);
    ASSERT_EQ(rec.frames.size(), 2u);
    EXPECT_EQ(rec.frames[1].first.data[0], 7);
}

TEST(ResidualBus, ASlowBusSkipsCyclesInsteadOfPilingUpRequests)
{
    bench b(10'000); // an 8-byte frame takes ≈ 13 ms
    residual_bus rbs(adas_dbc());
    b.bus.attach(rbs);
    b.nodes = {&rbs};
    b.run(at(0ms), at(100ms), 1ms);
    EXPECT_GT(rbs.stats().overruns, 0u);
    // Never more than one request per message in flight: queued − sent ≤ 4 messages.
    EXPECT_LE(rbs.stats().frames_queued - rbs.stats().frames_sent, 4u);
    EXPECT_EQ(rbs.stats().frames_sent, b.bus.stats().frames);
}

TEST(ResidualBus, RefusesUnknownNodesAndDuplicateSignalNames)
{
    EXPECT_THROW(residual_bus(adas_dbc(), "XYZ"), adas::error);
    auto db = dbc::parse(R"(BU_: RBS ECU
BO_ 1 a: 1 RBS
 SG_ v : 0|8@1+ (1,0) [0|0] "" ECU
BO_ 2 b: 1 ECU
 SG_ v : 0|8@1+ (1,0) [0|0] "" RBS
)",
                         "dup.dbc");
    try {
        residual_bus r(db);
        FAIL();
    } catch (const adas::error& e) {
        EXPECT_NE(std::string(e.what()).find("dup.dbc:5: signal name 'v' is used in message 'a' and in 'b'"),
                  std::string::npos)
            << e.what();
    }
}
