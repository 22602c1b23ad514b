// bench_fip: the cost of coupling a tool through FIP (docs/fip.md, "Benchmark").
//   1. round trip: one fmi2SetReal + fmi2DoStep + fmi2GetReal of the mass tool FMU through the adapter, synchronous
//      and asynchronous (fmi2Pending + stepFinished), over Unix and TCP sockets;
//   2. steps/s of the mass tool FMU against the same model in process (mass_native);
//   3. the master's cost per base step with 1 and 4 mass tools stepped together (Jacobi; asynchronous: all steps
//      sent, then collected — one overlapped round trip — versus synchronous on the worker pool);
// each with the tool on the master's core and on the other core (FIP_TOOL_CPU; the master is pinned to CPU 0).
// A table goes to stderr, JSON to stdout and to --out FILE.
#include <sched.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/fmi/fmu_instance.h"
#include "adas/master/execution.h"
#include "adas/ssp/system_structure.h"
#include "../support/latency.h"
#include "support/test_system.h"

using namespace adas;
using wall = std::chrono::steady_clock;

namespace {

/// Where the tools run relative to the master's thread (which is on CPU 0 unless `pin_master` is false).
struct placement {
    const char* name;      ///< "same-core", "other-core", "spread", "unpinned"
    const char* tool_cpus; ///< FIP_TOOL_CPU; "" = not pinned
    bool pin_master = true;
};

/// Pins the calling thread to `cpu`; -1 lets it run anywhere again.
using adas::bench::pin_self;

/// The master's thread goes to CPU 0 once the helper threads exist (the adapter's collector or readers, the
/// master's worker pool): they would inherit the pinning and share one core with it, which no real run does.
constexpr int master_cpu = 0;
int pinned_master_cpu = master_cpu; ///< -1 for the "unpinned" placement

void apply(const placement& p)
{
    if (*p.tool_cpus) ::setenv("FIP_TOOL_CPU", p.tool_cpus, 1);
    else ::unsetenv("FIP_TOOL_CPU");
    pinned_master_cpu = p.pin_master ? master_cpu : -1;
}

void set_env(const char* name, const std::string& value) { ::setenv(name, value.c_str(), 1); }

using adas::bench::stats;
using adas::bench::summarise;

fmi2ValueReference vr_of(const fmi::fmu_instance& f, const char* name) { return f.description().find(name)->vr; }

/// The floor under every FIP number: a 32-byte ping-pong between two processes over a Unix socketpair, no FIP.
stats raw_socket_round_trip(int child_cpu, int n)
{
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) return {};
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(sv[0]); // else the parent's close would never reach us as EOF
        pin_self(child_cpu);
        char b[64];
        for (;;) {
            const ssize_t r = ::read(sv[1], b, sizeof b);
            if (r <= 0 || ::write(sv[1], b, static_cast<std::size_t>(r)) != r) ::_exit(0);
        }
    }
    ::close(sv[1]);
    pin_self(master_cpu);
    char b[64] = "cstep0.001;r0=0.5";
    std::vector<double> us;
    for (int k = -n / 10; k < n; ++k) {
        const auto t0 = wall::now();
        if (::write(sv[0], b, 32) != 32) break;
        std::size_t got = 0;
        while (got < 32) {
            const ssize_t r = ::read(sv[0], b + got, 32 - got);
            if (r <= 0) break;
            got += static_cast<std::size_t>(r);
        }
        if (k >= 0) us.push_back(std::chrono::duration<double, std::micro>(wall::now() - t0).count());
    }
    ::close(sv[0]);
    ::waitpid(child, nullptr, 0);
    return summarise(us);
}

/// set force + doStep + get position, `steps` times, on one instance of FMU `fmu`.
stats step_loop(const std::string& fmu, bool async, int steps)
{
    fmi::instance_options o;
    o.allow_async = async;
    fmi::fmu_instance m(fmi::fmu_package::open(test::fmu(fmu)), "bench", o);
    m.setup_experiment(sim_time{}, std::nullopt);
    m.enter_initialization_mode();
    m.exit_initialization_mode();
    const fmi2ValueReference force[] = {vr_of(m, "force")}, pos[] = {vr_of(m, "position")};
    const sim_duration h = std::chrono::milliseconds(1);
    sim_time t{};
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(steps));
    pin_self(-1);
    for (int k = -steps / 10; k < steps; ++k) { // a tenth to warm up
        if (k == -steps / 10 + 1) pin_self(pinned_master_cpu);
        const auto t0 = wall::now();
        const fmi2Real f[] = {std::sin(0.001 * k)};
        m.set_real(force, f);
        m.do_step(t, h);
        fmi2Real x[1];
        m.get_real(pos, x);
        const double dt = std::chrono::duration<double, std::micro>(wall::now() - t0).count();
        if (k >= 0) us.push_back(dt);
        t += h;
    }
    m.terminate();
    return summarise(us);
}

/// A copy of the unpacked tool FMU `name` in `dir`, with `extra_args` for its tool and, when `serial`,
/// canRunAsynchronuously="false" (the master then steps it synchronously on its worker pool).
std::string fmu_copy(const test::temp_dir& dir, const std::string& name, const std::string& label, bool serial,
                     const std::vector<std::string>& extra_args = {})
{
    namespace fs = std::filesystem;
    const fs::path dst = dir / label;
    fs::copy(fs::path(ADAS_TEST_FMU_DIR) / name, dst, fs::copy_options::recursive);
    if (serial) {
        std::ifstream in(dst / "modelDescription.xml");
        std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::string from = "canRunAsynchronuously=\"true\"";
        xml.replace(xml.find(from), from.size(), "canRunAsynchronuously=\"false\"");
        std::ofstream(dst / "modelDescription.xml") << xml;
    }
    if (!extra_args.empty()) {
        nlohmann::json j;
        {
            std::ifstream in(dst / "resources" / "fip.json");
            j = nlohmann::json::parse(in);
        }
        for (const auto& a : extra_args) j["launch"]["command"].push_back(a);
        std::ofstream(dst / "resources" / "fip.json") << j.dump(2);
    }
    return dst.string();
}

/// The master's wall time per base step (mean and median) for `n` copies of FMU `fmu` (a name in build/fmus, or a
/// path) driven by one clock.
stats master_step(const std::string& fmu, int n, unsigned threads, int steps, const std::string& input = "force")
{
    test::temp_dir dir;
    test::ssd_builder b;
    b.name = "bench";
    b.component("clock", "clock");
    for (int i = 0; i < n; ++i) {
        b.component("m" + std::to_string(i), "clock"); // the path is set next
        b.comps.back().fmu = fmu.find('/') == std::string::npos ? test::fmu(fmu) : fmu;
        b.connect("clock.time", "m" + std::to_string(i) + "." + input);
    }
    b.stop = 1e6;
    b.base_step = "0.001";
    auto sys = ssp::load_system_structure(b.write(dir));
    master::execution_options opt;
    opt.threads = threads;
    master::execution ex(sys, opt);
    ex.initialize();
    pin_self(-1);
    ex.step();
    pin_self(pinned_master_cpu);
    for (int i = 0; i < steps / 10; ++i) ex.step();
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(steps));
    for (int i = 0; i < steps; ++i) {
        const auto t0 = wall::now();
        ex.step();
        us.push_back(std::chrono::duration<double, std::micro>(wall::now() - t0).count());
    }
    ex.terminate();
    pin_self(-1);
    return summarise(us);
}

} // namespace

int main(int argc, char** argv)
{
    std::string out;
    int steps = 20000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out = argv[++i];
        else if (a == "--steps" && i + 1 < argc) steps = std::stoi(argv[++i]);
        else {
            std::cout << "usage: bench_fip [--steps N] [--out FILE.json]\n"
                         "FIP coupling cost: round trip (Unix/TCP, sync/async), tool vs in-process steps/s, and 1 vs 4\n"
                         "tools stepped together by the master; tool on the master's core and on the other one.\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    const unsigned cores = std::thread::hardware_concurrency();
    std::vector<placement> placements = {{"same-core", "0"}};
    if (cores > 1) placements.push_back({"other-core", "1"});
    ::setenv("FIP_TOOL_STDERR", "file", 1);

    nlohmann::json doc;
    doc["benchmark"] = "fip";
    doc["host_cores"] = cores;
    doc["steps"] = steps;
    doc["master_cpu"] = master_cpu;

    // 0. The raw floor and 1. round trips through the adapter.
    nlohmann::json raw = nlohmann::json::array(), rt = nlohmann::json::array();
    std::fprintf(stderr, "%-10s %-10s %-15s %10s %10s %10s\n", "placement", "transport", "mode", "mean us", "median",
                 "p99");
    struct mode {
        const char* name;
        const char* fip_async; ///< FIP_ASYNC for the adapter
        bool async;            ///< the importer gives stepFinished
    };
    const mode modes[] = {{"sync", "off", false}, {"async-collector", "collector", true}, {"async-reader", "reader", true}};
    for (const auto& p : placements) {
        const stats r = raw_socket_round_trip(std::atoi(p.tool_cpus), steps);
        std::fprintf(stderr, "%-10s %-10s %-15s %10.1f %10.1f %10.1f\n", p.name, "socketpair", "raw (no FIP)",
                     r.mean_us, r.median_us, r.p99_us);
        raw.push_back({{"placement", p.name}, {"mean_us", r.mean_us}, {"median_us", r.median_us}, {"p99_us", r.p99_us}});
        apply(p);
        for (const char* transport : {"unix", "tcp"}) {
            for (const mode& m : modes) {
                set_env("FIP_ASYNC", m.fip_async);
                const std::string fmu = std::string("mass") + (std::string(transport) == "tcp" ? "_tcp" : "");
                const stats s = step_loop(fmu, m.async, steps);
                std::fprintf(stderr, "%-10s %-10s %-15s %10.1f %10.1f %10.1f\n", p.name, transport, m.name,
                             s.mean_us, s.median_us, s.p99_us);
                rt.push_back({{"placement", p.name}, {"transport", transport}, {"mode", m.name},
                              {"mean_us", s.mean_us}, {"median_us", s.median_us}, {"p99_us", s.p99_us}});
            }
        }
    }
    ::unsetenv("FIP_ASYNC");
    doc["raw_socket_round_trip"] = raw;
    doc["round_trip"] = rt;

    // 2. Tool FMU against the same model in process.
    {
        apply(placements.back());
        const stats native = step_loop("mass_native", false, steps * 10);
        const stats tool = step_loop("mass", false, steps);
        std::fprintf(stderr, "\nsteps/s (from the median step): mass_native in process %.0f, mass tool FMU (unix, sync, %s) %.0f\n",
                     1e6 / native.median_us, placements.back().name, 1e6 / tool.median_us);
        doc["steps_per_s"] = {{"mass_native", 1e6 / native.median_us},
                              {"mass_tool", 1e6 / tool.median_us},
                              {"tool_placement", placements.back().name}};
    }

    // 3. 1 vs 4 tools stepped together by the master (set + doStep + get, Jacobi).
    nlohmann::json together = nlohmann::json::array();
    const int master_steps = std::max(1000, steps / 2);
    std::fprintf(stderr, "\n%-10s %-6s %-24s %12s %12s %12s\n", "placement", "tools", "collection", "mean us/step",
                 "median", "per tool");
    const stats native4 = master_step("mass_native", 4, 1, master_steps);
    test::temp_dir scratch;
    const std::string pool_fmu = fmu_copy(scratch, "mass", "mass_serial", true);
    auto report = [&](const placement& p, int n, const std::string& label, const std::string& key, const stats& s) {
        std::fprintf(stderr, "%-10s %-6d %-24s %12.1f %12.1f %12.1f\n", p.name, n, label.c_str(), s.mean_us,
                     s.median_us, s.median_us / n);
        together.push_back({{"placement", p.name}, {"tools", n}, {"collection", key}, {"mean_us_per_step", s.mean_us},
                            {"median_us_per_step", s.median_us}, {"p99_us_per_step", s.p99_us},
                            {"median_us_per_tool_step", s.median_us / n}});
    };
    // Four tools on two cores: all on one core, or spread over both, or where the scheduler puts them.
    std::vector<placement> multi = placements;
    if (cores > 1) multi.push_back({"spread", "0,1"});
    multi.push_back({"unpinned", "", false});
    for (const auto& p : multi) {
        apply(p);
        for (int n : {1, 4}) {
            for (const mode& m : modes) {
                set_env("FIP_ASYNC", m.fip_async);
                // FIP_ASYNC=off: the master still takes the FMU for asynchronous, so the steps run one after another
                // on its thread (what a master without asynchronous steps does).
                report(p, n, m.async ? m.name : "sync, one after another", m.async ? m.name : "sync-serial",
                       master_step("mass", n, 2, master_steps));
            }
            // Not asynchronous at all: synchronous steps on the master's worker pool (2 threads).
            ::unsetenv("FIP_ASYNC");
            report(p, n, "sync, worker pool (2)", "sync-pool", master_step(pool_fmu, n, 2, master_steps));
        }
    }
    ::unsetenv("FIP_ASYNC");

    // 4. Four tools that take time in their step (the test tool, when the tests are built): sleeping 500 µs, like a
    //    tool waiting for another process, or computing 200 µs. Nothing pinned.
    nlohmann::json working = nlohmann::json::array();
    if (std::filesystem::exists(std::filesystem::path(ADAS_TEST_FMU_DIR) / "echo")) {
        apply({"unpinned", "", false});
        std::fprintf(stderr, "\n%-24s %-24s %12s %12s\n", "4 tools, each step", "collection", "mean us/step", "median");
        for (const auto& [what, args] : {std::pair<std::string, std::vector<std::string>>{"sleeps 500 us", {"--work-us", "500"}},
                                        {"computes 200 us", {"--spin-us", "200"}}}) {
            const std::string label = what.substr(0, what.find(' '));
            const std::string async_fmu = fmu_copy(scratch, "echo", "echo_" + label, false, args);
            const std::string serial_fmu = fmu_copy(scratch, "echo", "echo_" + label + "_serial", true, args);
            const std::pair<const char*, std::pair<std::string, const char*>> runs[] = {
                {"async-collector", {async_fmu, "collector"}},
                {"sync-serial", {async_fmu, "off"}},
                {"sync-pool", {serial_fmu, "collector"}},
            };
            for (const auto& [key, run] : runs) {
                set_env("FIP_ASYNC", run.second);
                const stats st = master_step(run.first, 4, 2, std::max(500, steps / 20), "u");
                std::fprintf(stderr, "%-24s %-24s %12.1f %12.1f\n", what.c_str(), key, st.mean_us, st.median_us);
                working.push_back({{"tool_step", what}, {"collection", key}, {"mean_us_per_step", st.mean_us},
                                   {"median_us_per_step", st.median_us}});
            }
        }
        ::unsetenv("FIP_ASYNC");
    }
    doc["four_working_tools"] = working;
    apply(placements.front());
    std::fprintf(stderr, "(4 mass_native in process: %.2f us/step)\n", native4.median_us);
    doc["stepped_together"] = together;
    doc["native_4_median_us_per_step"] = native4.median_us;

    std::cout << doc.dump(2) << "\n";
    if (!out.empty()) std::ofstream(out) << doc.dump(2) << "\n";
    return 0;
}
