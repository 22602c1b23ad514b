// Determinism and the two backends: the same seed gives bit-identical outputs run after run, another seed other
// traffic, and libtraci (a sumo process) gives exactly what libsumo (in-process) gives.
#include <bit>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ego_script.h"
#include "traffic_support.h"

using namespace adas;
using namespace adas::traffic;
using namespace adas::traffic::test;

namespace {

/// Every output and the ego's pose after each step, as raw bits.
std::vector<std::uint64_t> run(backend_kind backend, std::int32_t seed, int steps)
{
    auto o = options(city(), 0.05); // about 250 vehicles
    o.seed = seed;
    o.backend = backend;
    traffic_simulation sim(o);
    ego_script ego(ego_path::load(nets / "city/city.ego_path.csv"), ego_script_params{});
    sim.start(at_seconds(0), {ego.x(), ego.y(), ego.yaw(), ego.speed()});
    std::vector<std::uint64_t> trace;
    auto bits = [&](double v) { trace.push_back(std::bit_cast<std::uint64_t>(v)); };
    for (int k = 0; k < steps; ++k) {
        const auto& out = sim.outputs();
        ego.step(0.02 * k, 0.02, {out.leader_gap, out.leader_speed, out.tls_state, out.tls_dist});
        sim.step(step20, {ego.x(), ego.y(), ego.yaw(), ego.speed()});
        bits(out.leader_gap);
        bits(out.leader_speed);
        bits(out.speed_limit);
        bits(out.tls_dist);
        trace.push_back(static_cast<std::uint64_t>(out.tls_state));
        trace.push_back(static_cast<std::uint64_t>(out.vehicles));
        trace.push_back(static_cast<std::uint64_t>(out.collisions));
        trace.push_back(static_cast<std::uint64_t>(out.teleports));
        bits(out.mean_speed);
        trace.push_back(static_cast<std::uint64_t>(out.ego_collisions));
        bits(out.route_left);
        bits(ego.x());
        bits(ego.speed());
    }
    return trace;
}

constexpr int steps = 500; // 10 s

} // namespace

TEST(Determinism, TheSameSeedGivesBitIdenticalOutputs)
{
    const auto a = run(backend_kind::libsumo, 42, steps);
    const auto b = run(backend_kind::libsumo, 42, steps);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << "first difference at value " << i;
}

TEST(Determinism, AnotherSeedGivesOtherTraffic)
{
    EXPECT_NE(run(backend_kind::libsumo, 42, steps / 2), run(backend_kind::libsumo, 7, steps / 2));
}

TEST(Backends, LibtraciGivesExactlyWhatLibsumoGives)
{
    const auto in_process = run(backend_kind::libsumo, 42, steps);
    const auto over_traci = run(backend_kind::libtraci, 42, steps);
    ASSERT_EQ(in_process.size(), over_traci.size());
    for (std::size_t i = 0; i < in_process.size(); ++i)
        ASSERT_EQ(in_process[i], over_traci[i]) << "first difference at value " << i;
}
