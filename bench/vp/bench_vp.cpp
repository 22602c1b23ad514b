// bench_vp: speed of the virtual platform (docs/vp.md, "Measured").
//  - MIPS versus quantum (100, 500, 1000, 1500, 2000 µs) for 1 and 2 vECUs, compute-bound and mixed firmware;
//  - parallel speedup of 2 vECUs on 2 threads versus 1 thread;
//  - the mostly-idle regime: single-thread versus per-vecu-threads, wall time per simulated second;
//  - the same ELFs under qemu-system-arm as a reference (time per instruction from a long and a short run,
//    which cancels QEMU's start-up).
// Each point is the best of --repeat runs (the machine is shared). JSON on stdout (and --out FILE), a markdown
// table on stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"

#include "adas/vp/platform.h"

using namespace adas;
using namespace adas::vp;
using json = nlohmann::json;

namespace {

std::string firmware(const std::string& name) { return std::string(ADAS_FIRMWARE_DIR) + "/" + name + ".elf"; }

struct measurement {
    double wall_s = 1e30;
    double simulated_s = 0;
    std::uint64_t instructions = 0;     ///< all vECUs
    std::uint64_t mmio_accesses = 0;    ///< all vECUs
    std::vector<std::uint64_t> per_vecu;
    std::string strategy;
    unsigned threads = 0;
};

measurement run_vp(const std::vector<std::string>& fws, sim_duration quantum, const std::string& strategy, unsigned threads,
                   sim_time limit, int repeat)
{
    measurement best;
    for (int r = 0; r < repeat; ++r) {
        platform_config c;
        c.quantum = quantum;
        c.strategy = strategy;
        c.threads = threads;
        for (std::size_t i = 0; i < fws.size(); ++i) {
            vecu_config v;
            v.name = "ecu" + std::to_string(i);
            v.firmware = firmware(fws[i]);
            v.uart.console = false;
            c.vecus.push_back(v);
        }
        platform p(c);
        p.run_until(limit);
        if (p.wall_seconds() < best.wall_s) {
            best = measurement{};
            best.wall_s = p.wall_seconds();
            best.simulated_s = to_seconds(p.time());
            best.strategy = p.strategy().name();
            best.threads = p.strategy().threads();
            for (auto* v : p.vecus()) {
                best.per_vecu.push_back(v->stats().instructions);
                best.instructions += v->stats().instructions;
                best.mmio_accesses += v->stats().mmio_accesses;
            }
        }
    }
    return best;
}

/// Instructions a firmware executes from reset to its exit (on the VP: exact).
std::uint64_t instructions_to_exit(const std::string& fw)
{
    platform_config c;
    vecu_config v;
    v.firmware = firmware(fw);
    v.uart.console = false;
    c.vecus.push_back(v);
    platform p(c);
    p.run(sim_time{std::chrono::seconds(1000)});
    return p.vecus()[0]->stats().instructions;
}

/// Wall seconds of one qemu-system-arm run of `fw` (best of `repeat`), or < 0 if it failed.
double run_qemu(const std::string& qemu, const std::string& fw, int repeat, std::string& output, const std::string& extra = "")
{
    double best = -1;
    for (int r = 0; r < repeat; ++r) {
        const std::string cmd = "QEMU_AUDIO_DRV=none " + qemu + " -M versatilepb -cpu cortex-a15 -m 128M -nographic -nodefaults " +
                                "-no-reboot -semihosting -serial stdio " + extra + " -kernel " + firmware(fw) + " 2>/dev/null";
        const auto t0 = std::chrono::steady_clock::now();
        FILE* p = ::popen(cmd.c_str(), "r");
        if (!p) return -1;
        std::string out;
        char buf[4096];
        std::size_t n;
        while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
        const int st = ::pclose(p);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) return -1;
        output = out;
        if (best < 0 || wall < best) best = wall;
    }
    return best;
}

std::string find_qemu()
{
    for (const char* p : {"/usr/bin/qemu-system-arm", "/usr/local/bin/qemu-system-arm"})
        if (::access(p, X_OK) == 0) return p;
    return "";
}

double load_average()
{
    double l = 0;
    std::ifstream("/proc/loadavg") >> l;
    return l;
}

} // namespace

int main(int argc, char** argv)
{
    std::string out;
    int repeat = 5;
    bool quick = false, qemu_ref = true;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) repeat = std::max(1, std::stoi(argv[++i]));
        else if (a == "--quick") quick = true;
        else if (a == "--no-qemu") qemu_ref = false;
        else {
            std::cout << "usage: bench_vp [--repeat N] [--quick] [--no-qemu] [--out FILE.json]\n"
                         "MIPS of the virtual platform per quantum for 1 and 2 vECUs (compute-bound and mixed firmware),\n"
                         "2-thread speedup, the mostly-idle regime, and qemu-system-arm as a reference.\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    using us = std::chrono::microseconds;
    const std::vector<long> quanta_us = quick ? std::vector<long>{100, 1000} : std::vector<long>{100, 500, 1000, 1500, 2000};
    struct workload {
        std::string name, firmware;
        sim_time limit;          // simulated time per run (the firmware has not exited by then)
        std::string qemu_long;   // the qemu reference's long run (the short one is firmware + "_short")
    };
    const std::vector<workload> workloads = {
        {"compute", "bench_compute", sim_time{std::chrono::milliseconds(quick ? 500 : 2000)}, "bench_compute"},
        {"mixed", "bench_mixed", sim_time{std::chrono::milliseconds(quick ? 50 : 200)}, "bench_mixed_long"},
    };
    const double load0 = load_average();
    json doc;
    doc["benchmark"] = "vp";
    doc["libunicorn"] = {{"version", adas::vp::libunicorn_version()}, {"library", adas::vp::libunicorn_library()}};
    doc["host_cores"] = std::thread::hardware_concurrency();
    doc["load_average_at_start"] = load0;
    doc["repeat"] = repeat;
    doc["clock_hz"] = 100'000'000;
    json sweep = json::array(), speedups = json::array();

    // Every configuration once per round, rounds repeated: the best of the rounds is reported. Interleaving
    // spreads each configuration's runs over the whole benchmark, so one busy moment of the (shared) host does
    // not spoil all of its runs.
    struct config {
        std::string workload;
        std::vector<std::string> fws;
        long quantum_us;
        std::string strategy;
        unsigned threads;
        sim_time limit;
        measurement best;
    };
    std::vector<config> plan;
    for (const auto& w : workloads)
        for (long q : quanta_us) {
            plan.push_back({w.name, {w.firmware}, q, "single-thread", 1, w.limit, {}});
            plan.push_back({w.name, {w.firmware, w.firmware}, q, "single-thread", 1, w.limit, {}});
            plan.push_back({w.name, {w.firmware, w.firmware}, q, "per-vecu-threads", 2, w.limit, {}});
            plan.push_back({w.name, {w.firmware, w.firmware}, q, "adaptive", 2, w.limit, {}});
        }
    const sim_time idle_limit{std::chrono::milliseconds(quick ? 200 : 1000)};
    for (long q : {100L, 1000L})
        for (const char* st : {"single-thread", "per-vecu-threads", "adaptive"})
            plan.push_back({"idle", {"bench_idle", "bench_idle"}, q, st, std::string(st) == "single-thread" ? 1u : 2u, idle_limit, {}});
    plan.push_back({"mmio", {"bench_mmio"}, 1000, "single-thread", 1, sim_time{std::chrono::milliseconds(quick ? 5 : 20)}, {}});
    std::vector<std::size_t> order(plan.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::uint64_t lcg = 12345;
    for (int round = 0; round < repeat; ++round) {
        std::fprintf(stderr, "round %d/%d …\n", round + 1, repeat);
        // A different (fixed) order each round: a periodic disturbance does not hit the same configuration.
        for (std::size_t i = order.size(); i > 1; --i) {
            lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
            std::swap(order[i - 1], order[(lcg >> 33) % i]);
        }
        for (std::size_t idx : order) {
            auto& c = plan[idx];
            auto m = run_vp(c.fws, us(c.quantum_us), c.strategy, c.threads, c.limit, 1);
            if (m.wall_s < c.best.wall_s) c.best = m;
        }
    }
    auto find = [&](const std::string& w, std::size_t n, long q, const std::string& st) -> const measurement& {
        for (const auto& c : plan)
            if (c.workload == w && c.fws.size() == n && c.quantum_us == q && c.strategy == st) return c.best;
        throw error("bench_vp: no such configuration");
    };

    std::fprintf(stderr, "\n## MIPS versus quantum (best of %d rounds; load average %.2f at the start)\n\n", repeat, load0);
    std::fprintf(stderr, "| firmware | vECUs | strategy | threads | quantum [µs] | MIPS total | MIPS per vECU | RTF |\n");
    std::fprintf(stderr, "|---|---|---|---|---|---|---|---|\n");
    for (const auto& c : plan) {
        if (c.workload == "idle" || c.workload == "mmio") continue;
        const measurement& m = c.best;
        const double mips = static_cast<double>(m.instructions) / m.wall_s / 1e6;
        const double per = mips / static_cast<double>(m.per_vecu.size());
        const double rtf = m.wall_s / m.simulated_s;
        std::fprintf(stderr, "| %s | %zu | %s | %u | %ld | %.0f | %.0f | %.4f |\n", c.workload.c_str(), m.per_vecu.size(),
                     c.strategy.c_str(), m.threads, c.quantum_us, mips, per, rtf);
        sweep.push_back({{"firmware", c.workload}, {"vecus", m.per_vecu.size()}, {"strategy", c.strategy}, {"threads", m.threads},
                         {"quantum_us", c.quantum_us}, {"instructions", m.instructions}, {"wall_s", m.wall_s},
                         {"simulated_s", m.simulated_s}, {"mips_total", mips}, {"mips_per_vecu", per}, {"real_time_factor", rtf}});
    }
    for (const auto& w : workloads)
        for (long q : quanta_us) {
            const auto& seq = find(w.name, 2, q, "single-thread");
            const auto& par = find(w.name, 2, q, "per-vecu-threads");
            const auto& ada = find(w.name, 2, q, "adaptive");
            speedups.push_back({{"firmware", w.name}, {"quantum_us", q}, {"wall_1_thread_s", seq.wall_s},
                                {"wall_2_threads_s", par.wall_s}, {"speedup", seq.wall_s / par.wall_s},
                                {"wall_adaptive_s", ada.wall_s}, {"speedup_adaptive", seq.wall_s / ada.wall_s}});
        }
    std::fprintf(stderr, "\n## 2 vECUs: 2 threads versus 1\n\n| firmware | quantum [µs] | wall 1 thread [s] | wall 2 threads [s] | speedup | "
                         "speedup adaptive |\n|---|---|---|---|---|---|\n");
    for (const auto& s : speedups)
        std::fprintf(stderr, "| %s | %ld | %.3f | %.3f | %.2f | %.2f |\n", s["firmware"].get<std::string>().c_str(),
                     s["quantum_us"].get<long>(), s["wall_1_thread_s"].get<double>(), s["wall_2_threads_s"].get<double>(),
                     s["speedup"].get<double>(), s["speedup_adaptive"].get<double>());
    doc["sweep"] = sweep;
    doc["speedup"] = speedups;

    // The mostly-idle regime: 2 vECUs sleeping in WFI between 1 ms timer interrupts.
    json idle = json::array();
    std::fprintf(stderr, "\n## Mostly idle (2 vECUs, 1 ms timer, WFI): wall time per simulated second\n\n"
                         "| quantum [µs] | single-thread [ms] | per-vecu-threads [ms] | adaptive [ms] |\n|---|---|---|---|\n");
    for (long q : {100L, 1000L}) {
        const auto& st = find("idle", 2, q, "single-thread");
        const auto& pt = find("idle", 2, q, "per-vecu-threads");
        const auto& at = find("idle", 2, q, "adaptive");
        const double a = 1e3 * st.wall_s / st.simulated_s, b = 1e3 * pt.wall_s / pt.simulated_s, c = 1e3 * at.wall_s / at.simulated_s;
        std::fprintf(stderr, "| %ld | %.2f | %.2f | %.2f |\n", q, a, b, c);
        idle.push_back({{"quantum_us", q}, {"single_thread_ms_per_s", a}, {"per_vecu_threads_ms_per_s", b},
                        {"adaptive_ms_per_s", c}, {"instructions", st.instructions}});
    }
    doc["idle"] = idle;

    // MMIO: wall time per peripheral access (the loop's few instructions included, and the estimate without them).
    {
        const auto& m = find("mmio", 1, 1000, "single-thread");
        const double per = m.wall_s / static_cast<double>(m.mmio_accesses);
        const double compute_mips = find("compute", 1, 1000, "single-thread").instructions / find("compute", 1, 1000, "single-thread").wall_s;
        const double insn_s = static_cast<double>(m.instructions) / compute_mips;
        const double pure = std::max(0.0, m.wall_s - insn_s) / static_cast<double>(m.mmio_accesses);
        std::fprintf(stderr, "\n## MMIO (a read and a write of SCRATCH in a loop)\n\n%llu accesses, %.1f ns each with the loop, "
                             "≈ %.1f ns without it\n",
                     static_cast<unsigned long long>(m.mmio_accesses), per * 1e9, pure * 1e9);
        doc["mmio"] = {{"accesses", m.mmio_accesses}, {"instructions", m.instructions}, {"wall_s", m.wall_s},
                       {"ns_per_access", per * 1e9}, {"ns_per_access_without_loop", pure * 1e9}};
    }

    // qemu-system-arm reference.
    json ref = json::object();
    const std::string qemu = qemu_ref ? find_qemu() : "";
    if (qemu.empty()) {
        std::fprintf(stderr, "\n(qemu-system-arm reference skipped%s)\n", qemu_ref ? ": qemu-system-arm not found" : "");
        ref["skipped"] = true;
    } else {
        // Two references: QEMU running free (no instruction counting, TBs chained), and QEMU with -icount shift=0,
        // which counts every instruction as one cycle as the VP does (deterministic time, exact budgets).
        std::fprintf(stderr, "\n## qemu-system-arm -M versatilepb -cpu cortex-a15 (same ELFs, semihosting exit)\n\n"
                             "| firmware | instructions (long − short) | QEMU [s] | QEMU MIPS | QEMU -icount [s] | QEMU -icount MIPS | VP MIPS (1 vECU, 1 ms) |\n"
                             "|---|---|---|---|---|---|---|\n");
        for (const auto& w : workloads) {
            const std::uint64_t n_long = instructions_to_exit(w.qemu_long), n_short = instructions_to_exit(w.firmware + "_short");
            const double dn = static_cast<double>(n_long - n_short);
            json r;
            r["firmware_long"] = w.qemu_long;
            r["firmware_short"] = w.firmware + "_short";
            r["instructions_long"] = n_long;
            r["instructions_short"] = n_short;
            double vp_mips = 0;
            for (const auto& s : sweep)
                if (s["firmware"] == w.name && s["vecus"] == 1 && s["quantum_us"] == 1000) vp_mips = s["mips_total"];
            r["vp_mips"] = vp_mips;
            // Seconds per (long − short) instructions of one QEMU mode, or < 0; fills `into`.
            auto measure = [&](const std::string& extra, json& into) {
                std::string out_long, out_short;
                const double t_long = run_qemu(qemu, w.qemu_long, repeat, out_long, extra);
                const double t_short = run_qemu(qemu, w.firmware + "_short", repeat, out_short, extra);
                if (t_long < 0 || t_short < 0) {
                    into["error"] = "qemu-system-arm run failed";
                    return -1.0;
                }
                const double dt = std::max(t_long - t_short, 1e-6);
                into["qemu_wall_long_s"] = t_long;
                into["qemu_wall_short_s"] = t_short;
                into["qemu_mips"] = dn / dt / 1e6;
                into["output_matches"] =
                    out_long.find(w.firmware == "bench_compute" ? "bench_compute:" : "bench_mixed:") != std::string::npos;
                return dt;
            };
            json icount;
            icount["qemu_args"] = "-icount shift=0,sleep=off";
            const double dt = measure("", r), dt_icount = measure("-icount shift=0,sleep=off", icount);
            r["icount"] = icount;
            auto cell = [](double t, double mips) {
                if (t < 0) return std::string("failed | –");
                char b[64];
                std::snprintf(b, sizeof b, "%.3f | %.0f", t, mips);
                return std::string(b);
            };
            std::fprintf(stderr, "| %s | %.0f | %s | %s | %.0f |\n", w.name.c_str(), dn, cell(dt, dn / dt / 1e6).c_str(),
                         cell(dt_icount, dn / dt_icount / 1e6).c_str(), vp_mips);
            ref[w.name] = r;
        }
    }
    doc["qemu_reference"] = ref;
    doc["load_average_at_end"] = load_average();
    std::cout << doc.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << doc.dump(2) << "\n";
    return 0;
}
