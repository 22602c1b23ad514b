// bench_can: speed of the CAN bus model (docs/vp-can.md, "Benchmark").
//  - the bus alone: 4 nodes that always have a frame pending (a saturated 500 kbit/s bus), exchanged every quantum;
//    simulated frames per wall second;
//  - two vECUs ping-ponging (bench_can_ping/bench_can_pong, 1000 rounds) for quanta of 100 µs and 1 ms,
//    single-thread and per-vecu-threads with 2 threads: frames per wall second and the simulated round-trip time.
// Each point is the best of --repeat runs (the machine is shared). JSON on stdout (and --out FILE), a markdown
// table on stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/vp/can.h"
#include "adas/vp/platform.h"

using namespace adas;
using namespace adas::vp;
using json = nlohmann::json;

namespace {

std::string firmware(const std::string& name) { return std::string(ADAS_FIRMWARE_DIR) + "/" + name + ".elf"; }

double load_average()
{
    double l = 0;
    std::ifstream("/proc/loadavg") >> l;
    return l;
}

/// A node that always has one frame pending: the next one is requested when the last went out.
class saturating_node : public can_node {
public:
    explicit saturating_node(unsigned index) : index_(index) { queue(sim_time{}); }
    std::string can_node_name() const override { return "n" + std::to_string(index_); }
    std::vector<can_tx_request> take_tx_requests() override
    {
        std::vector<can_tx_request> out;
        out.swap(out_);
        return out;
    }
    void transmitted(std::uint32_t, sim_time at) override { queue(at); }
    void receive(const can_frame&, sim_time) override { ++received; }
    std::uint64_t received = 0;

private:
    void queue(sim_time at)
    {
        can_frame f;
        f.id = 0x100 + index_;
        f.dlc = 8;
        for (unsigned i = 0; i < 8; ++i) f.data[i] = static_cast<std::uint8_t>(counter_ >> (8 * (i % 4)));
        ++counter_;
        out_.push_back({f, at, 0});
    }
    unsigned index_;
    std::uint32_t counter_ = 0;
    std::vector<can_tx_request> out_;
};

struct bus_point {
    double wall_s = 1e30;
    std::uint64_t frames = 0;
    double load = 0;
};

bus_point run_bus(unsigned nodes, sim_duration quantum, sim_duration simulated, int repeat)
{
    bus_point best;
    for (int r = 0; r < repeat; ++r) {
        can_bus bus("can0", 500'000);
        std::vector<std::unique_ptr<saturating_node>> ns;
        for (unsigned i = 0; i < nodes; ++i) {
            ns.push_back(std::make_unique<saturating_node>(i));
            bus.attach(*ns.back());
        }
        const auto t0 = std::chrono::steady_clock::now();
        for (sim_time t = sim_time{} + quantum; t <= sim_time{} + simulated; t += quantum) bus.exchange(t);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (wall < best.wall_s) best = {wall, bus.stats().frames, bus.load(simulated)};
    }
    return best;
}

struct pingpong_point {
    double wall_s = 1e30;
    double simulated_s = 0;
    std::uint64_t frames = 0;
    bool ok = false;
};

pingpong_point run_pingpong(sim_duration quantum, const std::string& strategy, unsigned threads, int repeat)
{
    pingpong_point best;
    for (int r = 0; r < repeat; ++r) {
        platform_config c;
        c.quantum = quantum;
        c.strategy = strategy;
        c.threads = threads;
        for (const char* fw : {"bench_can_ping", "bench_can_pong"}) {
            vecu_config v;
            v.name = std::string("ecu") + std::to_string(c.vecus.size());
            v.firmware = firmware(fw);
            v.uart.console = false;
            c.vecus.push_back(v);
        }
        platform p(c);
        p.run(sim_time{std::chrono::seconds(60)});
        p.finish();
        pingpong_point m;
        m.wall_s = p.wall_seconds();
        m.simulated_s = to_seconds(p.time());
        m.frames = p.can_buses().front()->stats().frames;
        m.ok = true;
        for (auto* v : p.vecus()) m.ok = m.ok && v->state() == vecu_state::exited && v->exit_code() == 0;
        if (m.wall_s < best.wall_s) best = m;
    }
    return best;
}

} // namespace

int main(int argc, char** argv)
{
    std::string out;
    int repeat = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
        else {
            std::cout << "usage: bench_can [--repeat N] [--out FILE.json]\n"
                         "Frames per wall second of the CAN bus model: a saturated bus of 4 nodes alone, and two vECUs\n"
                         "ping-ponging through their CAN controllers.\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    using namespace std::chrono_literals;
    json doc;
    doc["benchmark"] = "can";
    doc["host_cores"] = std::thread::hardware_concurrency();
    doc["load_average_at_start"] = load_average();
    doc["repeat"] = repeat;
    doc["bitrate"] = 500'000;

    json bus = json::array();
    std::fprintf(stderr, "| bus alone | nodes | quantum | simulated s | frames | load | wall s | frames/wall s | sim s/wall s |\n|---|---|---|---|---|---|---|---|---|\n");
    for (sim_duration q : {sim_duration{100us}, sim_duration{1ms}}) {
        const sim_duration simulated = 20s;
        const auto m = run_bus(4, q, simulated, repeat);
        const double fps = static_cast<double>(m.frames) / std::max(m.wall_s, 1e-9);
        bus.push_back({{"nodes", 4}, {"quantum_us", q.count() / 1000}, {"simulated_s", to_seconds(simulated)}, {"frames", m.frames},
                       {"load", m.load}, {"wall_s", m.wall_s}, {"frames_per_wall_s", fps},
                       {"simulated_per_wall_s", to_seconds(simulated) / std::max(m.wall_s, 1e-9)}});
        std::fprintf(stderr, "| saturated | 4 | %lld us | %.0f | %llu | %.3f | %.4f | %.3g | %.0f |\n",
                     static_cast<long long>(q.count() / 1000), to_seconds(simulated), static_cast<unsigned long long>(m.frames),
                     m.load, m.wall_s, fps, to_seconds(simulated) / std::max(m.wall_s, 1e-9));
    }
    doc["bus_alone"] = bus;

    json pp = json::array();
    std::fprintf(stderr, "\n| ping-pong | quantum | strategy | threads | simulated s | frames | round trip (sim) | wall s | frames/wall s |\n|---|---|---|---|---|---|---|---|---|\n");
    for (sim_duration q : {sim_duration{100us}, sim_duration{1ms}})
        for (const auto& [strategy, threads] : std::vector<std::pair<std::string, unsigned>>{{"single-thread", 1}, {"per-vecu-threads", 2}}) {
            const auto m = run_pingpong(q, strategy, threads, repeat);
            const double fps = static_cast<double>(m.frames) / std::max(m.wall_s, 1e-9);
            const double rtt_us = m.frames ? m.simulated_s / (static_cast<double>(m.frames) / 2) * 1e6 : 0;
            pp.push_back({{"quantum_us", q.count() / 1000}, {"strategy", strategy}, {"threads", threads}, {"simulated_s", m.simulated_s},
                          {"frames", m.frames}, {"round_trip_sim_us", rtt_us}, {"wall_s", m.wall_s}, {"frames_per_wall_s", fps},
                          {"ok", m.ok}});
            std::fprintf(stderr, "| 2 vECUs | %lld us | %s | %u | %.4f | %llu | %.0f us | %.3f | %.0f |\n",
                         static_cast<long long>(q.count() / 1000), strategy.c_str(), threads, m.simulated_s,
                         static_cast<unsigned long long>(m.frames), rtt_us, m.wall_s, fps);
        }
    doc["pingpong"] = pp;
    doc["load_average_at_end"] = load_average();
    std::cout << doc.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << doc.dump(2) << "\n";
    return 0;
}
