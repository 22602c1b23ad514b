// vp-run: runs firmware on the virtual platform standalone (docs/vp.md, docs/vp-platform.md).
//   vp-run PLATFORM.json|FIRMWARE.elf [--time T] [--quantum Q] [--threads N] [--strategy S] [--gdb PORT] …
// UART output goes to stdout (or the files the platform names); statistics go to stderr at the end.
// Exit status: the firmware's exit code (the first non-zero one in vECU order), 1 for an error or a guest
// fault, 2 for bad usage, 130 after Ctrl-C.
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "adas/core/error.h"
#include "adas/vp/calibration.h"
#include "adas/vp/gdb_server.h"
#include "adas/vp/platform.h"

namespace {

adas::vp::platform* g_platform = nullptr;
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int)
{
    g_interrupted.store(true);
    if (g_platform) g_platform->request_stop();
    adas::vp::gdb_server::cancel_waits(); // also when a CPU waits for gdb
}

const char* state_name(adas::vp::vecu_state s)
{
    switch (s) {
    case adas::vp::vecu_state::running: return "running";
    case adas::vp::vecu_state::exited: return "exited";
    case adas::vp::vecu_state::faulted: return "faulted";
    case adas::vp::vecu_state::killed: return "killed";
    }
    return "?";
}

} // namespace

int main(int argc, char** argv)
{
    // Output past a file size limit (ulimit -f) must be a write error that names the file, not SIGXFSZ: from the
    // first write on, the statistics and the UART console included.
    std::signal(SIGXFSZ, SIG_IGN);
    CLI::App app{"vp-run — run ARM firmware on the SystemC/TLM virtual platform of Cortex-A15 vECUs"};
    std::string input, time_text, quantum_text, strategy, stats_json, can_trace;
    unsigned threads = 0;
    bool threads_set = false;
    int gdb_port = -1;
    bool gdb_nowait = false, quiet = false;
    app.add_option("platform", input, "Platform file (.json) or a single firmware ELF (one vECU with defaults)")
        ->required()
        ->check(CLI::ExistingFile);
    app.add_option("--time", time_text, "Simulated time to run, e.g. 2s or 500ms (default: the platform's stop_time, "
                                         "else until every vECU has exited)");
    app.add_option("--quantum", quantum_text, "Synchronisation quantum, e.g. 1ms or 100us (overrides the platform file)");
    app.add_option("--threads", threads, "Host threads (0 = one per vECU, at most the cores)")->each([&](const std::string&) {
        threads_set = true;
    });
    app.add_option("--strategy", strategy, "Thread mapping: per-vecu-threads, single-thread or adaptive")
        ->check(CLI::IsMember({"per-vecu-threads", "single-thread", "adaptive"}));
    app.add_option("--gdb", gdb_port, "Start a GDB server for vECU i on 127.0.0.1:PORT+i and wait for gdb to attach")
        ->check(CLI::Range(1, 65535));
    app.add_flag("--gdb-nowait", gdb_nowait, "With --gdb: start running at once instead of waiting for gdb");
    app.add_option("--stats-json", stats_json, "Also write the statistics as JSON to this file");
    app.add_option("--can-trace", can_trace, "Write the first CAN bus's frames to this file in candump log format "
                                             "(overrides its \"trace\" in the platform file)");
    app.add_flag("-q,--quiet", quiet, "No statistics on stderr");
    std::vector<std::string> calibration;
    bool list_calibration = false;
    app.add_option("--cal", calibration, "Calibrate the firmware: NAME=VALUE (every vECU that has NAME) or "
                                         "VECU.NAME=VALUE, repeatable (docs/calibration.md)");
    app.add_flag("--calibration", list_calibration, "List each vECU's calibratable parameters and exit");
    app.set_version_flag("--version", [] {
        return "vp-run: libunicorn " + adas::vp::libunicorn_version() + " (" + adas::vp::libunicorn_library() + ")";
    });
    CLI11_PARSE(app, argc, argv);
    if (::isatty(STDOUT_FILENO)) std::setvbuf(stdout, nullptr, _IOLBF, 0); // UART lines as they come

    try {
        namespace vp = adas::vp;
        vp::platform_config cfg;
        const std::filesystem::path in(input);
        if (in.extension() == ".json") cfg = vp::load_platform_config(in);
        else cfg = vp::single_vecu_platform(in);
        if (!quantum_text.empty()) {
            cfg.quantum = adas::parse_duration(quantum_text);
            if (cfg.quantum.count() <= 0) throw adas::error("--quantum must be positive");
        }
        if (threads_set) cfg.threads = threads;
        if (!strategy.empty()) cfg.strategy = strategy;
        if (!can_trace.empty()) {
            if (cfg.can.empty()) throw adas::error("--can-trace: the platform has no CAN bus (\"can\": [] in the platform file)");
            cfg.can.front().trace = can_trace;
        }
        for (const auto& c : calibration) vp::add_calibration(cfg, c);
        if (list_calibration) {
            for (const auto& v : cfg.vecus) {
                auto image = vp::load_elf(v.firmware);
                vp::apply_calibration(image, v.calibration, v.name);
                const auto table = vp::read_calibration(image);
                std::printf("%s (%s): %s", v.name.c_str(), v.firmware.string().c_str(),
                            table.empty() ? "no calibration table\n" : "\n");
                if (!table.empty()) std::printf("%s", vp::calibration_table_text(table).c_str());
            }
            return 0;
        }
        if (gdb_port > 0)
            for (std::size_t i = 0; i < cfg.vecus.size(); ++i) {
                cfg.vecus[i].gdb_port = gdb_port + static_cast<int>(i);
                cfg.vecus[i].gdb_wait = !gdb_nowait;
            }
        std::optional<adas::sim_time> limit;
        if (!time_text.empty()) limit = adas::sim_time{adas::parse_duration(time_text)};
        else if (cfg.stop_time) limit = adas::sim_time{*cfg.stop_time};

        vp::platform p(cfg);
        for (auto* v : p.vecus())
            if (v->gdb_port())
                std::fprintf(stderr, "vp-run: %s: gdb server on 127.0.0.1:%d%s\n", v->name().c_str(), v->gdb_port(),
                             v->config().gdb_wait ? " (waiting for gdb to attach)" : "");
        std::fflush(stderr);
        g_platform = &p;
        std::signal(SIGINT, on_signal);
        std::signal(SIGTERM, on_signal);
        p.run(limit);
        p.finish();
        // The UART consoles write to stdout: lost output is an error, as it is for a UART file.
        if (std::fflush(stdout) != 0 || std::ferror(stdout))
            throw adas::error(std::string("writing the UART console output (standard output) failed: ") +
                              std::strerror(errno) + " (is the disk full, or the file over a size limit?)");
        g_platform = nullptr;

        // Statistics.
        int status = 0;
        bool fault = false;
        nlohmann::json js;
        js["simulated_s"] = adas::to_seconds(p.time());
        js["wall_s"] = p.wall_seconds();
        js["quantum_s"] = adas::to_seconds(p.quantum());
        js["strategy"] = p.strategy().name();
        js["threads"] = p.strategy().threads();
        js["quanta"] = p.quanta();
        js["libunicorn"] = {{"version", vp::libunicorn_version()}, {"library", vp::libunicorn_library()}};
        js["vecus"] = nlohmann::json::array();
        const double wall = std::max(p.wall_seconds(), 1e-9);
        if (!quiet)
            std::fprintf(stderr, "\nvp-run: t = %.6f s simulated in %.3f s wall (%s, %u thread%s, quantum %g us, %llu quanta)\n",
                         adas::to_seconds(p.time()), p.wall_seconds(), p.strategy().name().c_str(), p.strategy().threads(),
                         p.strategy().threads() == 1 ? "" : "s", adas::to_seconds(p.quantum()) * 1e6,
                         static_cast<unsigned long long>(p.quanta()));
        if (!quiet)
            std::fprintf(stderr, "%-10s %-8s %5s %15s %10s %14s %7s %9s\n", "vECU", "state", "exit", "instructions", "MIPS",
                         "sim time [s]", "idle", "RTF");
        for (auto* v : p.vecus()) {
            const auto s = v->stats();
            const double sim = adas::to_seconds(s.local_time);
            const double idle = s.cycles ? 100.0 * static_cast<double>(s.idle_cycles) / static_cast<double>(s.cycles) : 0.0;
            const double mips = static_cast<double>(s.instructions) / wall / 1e6;
            const double rtf = sim > 0 ? wall / sim : 0.0;
            if (!quiet)
                std::fprintf(stderr, "%-10s %-8s %5u %15llu %10.1f %14.6f %6.1f%% %9.4f\n", v->name().c_str(),
                             state_name(v->state()), v->exit_code(), static_cast<unsigned long long>(s.instructions), mips, sim,
                             idle, rtf);
            nlohmann::json jv;
            jv["name"] = v->name();
            jv["state"] = state_name(v->state());
            jv["exit_code"] = v->exit_code();
            jv["instructions"] = s.instructions;
            jv["cycles"] = s.cycles;
            jv["idle_cycles"] = s.idle_cycles;
            jv["idle_share"] = idle / 100.0;
            jv["simulated_s"] = sim;
            jv["mips"] = mips;
            jv["cpu_host_s"] = s.host_seconds;
            jv["mips_busy"] = s.host_seconds > 0 ? static_cast<double>(s.instructions) / s.host_seconds / 1e6 : 0.0;
            jv["real_time_factor"] = rtf;
            jv["interrupts"] = s.interrupts;
            jv["translation_buffer_bytes"] = v->core().translation_buffer();
            jv["mmio_accesses"] = s.mmio_accesses;
            if (v->state() == vp::vecu_state::faulted) jv["fault"] = v->fault_message();
            js["vecus"].push_back(jv);
            if (v->state() == vp::vecu_state::faulted) {
                std::fprintf(stderr, "vp-run: error: %s\n", v->fault_message().c_str());
                fault = true;
            }
            if (status == 0 && v->state() == vp::vecu_state::exited && v->exit_code() != 0)
                status = static_cast<int>(v->exit_code() & 0xFF);
        }
        if (!quiet)
            std::fprintf(stderr, "RTF = wall / simulated time (below 1: faster than real time); MIPS per host wall second\n");
        js["can"] = nlohmann::json::array();
        bool any_frames = false;
        for (const auto* b : p.can_buses()) any_frames = any_frames || b->stats().frames > 0;
        if (!quiet && any_frames)
            std::fprintf(stderr, "%-10s %10s %10s %12s %14s %8s\n", "CAN bus", "bit/s", "frames", "bits", "arb. losses", "load");
        for (const auto* b : p.can_buses()) {
            const auto& s = b->stats();
            const double load = b->load(p.time().time_since_epoch());
            if (!quiet && any_frames)
                std::fprintf(stderr, "%-10s %10u %10llu %12llu %14llu %7.2f%%\n", b->name().c_str(), b->bitrate(),
                             static_cast<unsigned long long>(s.frames), static_cast<unsigned long long>(s.bits),
                             static_cast<unsigned long long>(s.arbitration_losses), 100.0 * load);
            js["can"].push_back({{"name", b->name()}, {"bitrate", b->bitrate()}, {"frames", s.frames}, {"bits", s.bits},
                                 {"arbitration_losses", s.arbitration_losses}, {"busy_s", adas::to_seconds(s.busy)},
                                 {"load", load}});
        }
        if (!stats_json.empty()) {
            std::ofstream f(stats_json);
            f << js.dump(2) << "\n";
            f.close();
            if (!f) throw adas::error("cannot write the statistics file " + stats_json + " (is the disk full, or the file over a size limit?)");
        }
        if (g_interrupted.load()) return 130;
        if (fault) return 1;
        return status;
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "vp-run: error: %s%s\n", e.what(), adas::resource_hint(e.what()).c_str());
        return g_interrupted.load() ? 130 : 1;
    }
}
