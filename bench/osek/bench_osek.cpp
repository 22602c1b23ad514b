// bench_osek: cost of the OSEK kernel on the VP (docs/osek.md, "Measured").
//  - simulated kernel overheads from the task trace of the periodic3 example: activation → first instruction of
//    the activated task (the tick ISR's tail, end of interrupt, dispatch), preemption → running, termination →
//    the next task running, the counter's tick ISR;
//  - host speed: wall time per simulated second of periodic3 (3 tasks at 1 ms, a CAN receive ISR every 2 ms fed by a second vECU, 61 % idle).
// Best of --repeat runs for the wall time (the machine is shared). JSON on stdout (and --out FILE).
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "adas/vp/platform.h"

using namespace adas;
using namespace adas::vp;
using json = nlohmann::json;

namespace {
struct summary {
    std::vector<double> v;
    json to_json() const
    {
        if (v.empty()) return nullptr;
        double sum = 0;
        for (double x : v) sum += x;
        return {{"count", v.size()}, {"min_ns", *std::min_element(v.begin(), v.end())}, {"mean_ns", sum / double(v.size())},
                {"max_ns", *std::max_element(v.begin(), v.end())}};
    }
};
} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"bench_osek — OSEK kernel overheads (simulated) and host speed of an OSEK firmware on the VP"};
    std::string out;
    int repeat = 3;
    double seconds = 10;
    app.add_option("--out", out, "Also write the JSON to this file");
    app.add_option("--repeat", repeat, "Runs per point (best wall time)")->check(CLI::Range(1, 100));
    app.add_option("--seconds", seconds, "Simulated seconds of periodic3")->check(CLI::Range(0.01, 100.0));
    CLI11_PARSE(app, argc, argv);

    double best_wall = 1e30;
    std::vector<trace_record> trace;
    std::uint64_t instructions = 0, cycles = 0, idle = 0;
    for (int r = 0; r < repeat; ++r) {
        platform_config c;
        vecu_config v;
        v.name = "ecu0";
        v.firmware = std::string(ADAS_FIRMWARE_DIR) + "/osek_periodic3.elf";
        v.uart.console = false;
        c.vecus.push_back(v);
        vecu_config sender; // the CAN frame source of the receive ISR (a frame every 2 ms)
        sender.name = "sender";
        sender.firmware = std::string(ADAS_FIRMWARE_DIR) + "/osek_periodic3_sender.elf";
        sender.uart.console = false;
        c.vecus.push_back(sender);
        platform p(c);
        p.run(sim_time{std::chrono::nanoseconds(static_cast<std::int64_t>(seconds * 1e9))});
        p.finish();
        best_wall = std::min(best_wall, p.wall_seconds());
        const auto s = p.vecus()[0]->stats();
        instructions = s.instructions;
        cycles = s.cycles;
        idle = s.idle_cycles;
        trace = p.vecus()[0]->trace_history();
    }

    // Kernel latencies from consecutive trace records (kind << 24 | id; docs/osek.md, "Tracing").
    summary activate_to_run, preempt_to_run, terminate_to_run, tick_isr;
    std::map<std::uint32_t, sim_time> isr_in;
    for (std::size_t i = 0; i < trace.size(); ++i) {
        const auto k0 = i ? trace[i - 1].value >> 24 : 0u, k1 = trace[i].value >> 24;
        const double dt = i ? static_cast<double>((trace[i].time - trace[i - 1].time).count()) : 0.0;
        if (k1 == 1 && i) {
            // The record before the task runs says why it runs now.
            if (k0 == 4) activate_to_run.v.push_back(dt); // ISR left (it activated the task) → task runs
            if (k0 == 2) preempt_to_run.v.push_back(dt);
            if (k0 == 7) terminate_to_run.v.push_back(dt);
        }
        if (k1 == 3) isr_in[trace[i].value & 0xFFFFFFu] = trace[i].time;
        if (k1 == 4 && (trace[i].value & 0xFFFFFFu) == 1u && isr_in.count(1)) // the counter's ISR (id 1 in periodic3)
            tick_isr.v.push_back(static_cast<double>((trace[i].time - isr_in[1]).count()));
    }
    json j;
    j["firmware"] = "osek_periodic3";
    j["simulated_s"] = seconds;
    j["wall_s"] = best_wall;
    j["wall_per_simulated_s"] = best_wall / seconds;
    j["instructions"] = instructions;
    j["idle_share"] = cycles ? double(idle) / double(cycles) : 0.0;
    j["trace_records"] = trace.size();
    j["isr_exit_to_task_run"] = activate_to_run.to_json();
    j["preempt_to_task_run"] = preempt_to_run.to_json();
    j["terminate_to_next_task_run"] = terminate_to_run.to_json();
    j["tick_isr_body"] = tick_isr.to_json();
    std::cout << j.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << j.dump(2) << "\n";
    return 0;
}
