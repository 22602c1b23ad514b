// bench_vp_fmu: the cost of one vp.fmu step (docs/vp-residual-bus.md, "Measured"). Two vECUs run the residual-bus
// echo firmware (ecu_apps/tests/can_echo.c) on the adas.dbc frames; each 2 ms step sets one input, steps and reads
// the outputs.
//   in-process: the same work as the tool without FIP (platform + residual bus + CAN bus in this process);
//   vp.fmu:     the real FMU through the FIP adapter, with the tool on the master's core or on the other one.
// For 1 thread (single-thread) and 2 threads (per-vecu-threads), quantum 1 ms. A table goes to stderr, JSON to
// stdout and to --out FILE.
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "adas/fmi/fmu_instance.h"
#include "adas/vp/dbc.h"
#include "adas/vp/platform.h"
#include "adas/vp/residual_bus.h"
#include "../support/latency.h"
#include "support/test_system.h"

using namespace adas;
using wall = std::chrono::steady_clock;

namespace {

using adas::bench::pin_self;

using adas::bench::stats;
using adas::bench::summarise;

std::filesystem::path write_platform(const test::temp_dir& dir)
{
    const auto p = dir / "echo.json";
    const std::string fw = ADAS_FIRMWARE_DIR;
    std::ofstream(p) << R"({"quantum": "1ms", "vecus": [
  {"name": "lka", "firmware": ")" << fw << R"(/can_echo_lka.elf", "uart": "none"},
  {"name": "atc", "firmware": ")" << fw << R"(/can_echo_atc.elf", "uart": "none"}]})";
    return p;
}

const sim_duration step = std::chrono::milliseconds(2);

stats in_process(const std::filesystem::path& platform_file, unsigned threads, int steps)
{
    auto cfg = vp::load_platform_config(platform_file);
    cfg.threads = threads;
    cfg.strategy = threads == 1 ? "single-thread" : "per-vecu-threads";
    vp::platform p(cfg);
    vp::residual_bus rbs(vp::dbc::load(ADAS_DBC_FILE));
    p.can_buses().front()->attach(rbs);
    sim_time step_end{};
    p.on_quantum_boundary([&](sim_time b) {
        rbs.deliver(b);
        if (b < step_end) rbs.send_due(b);
    });
    const auto in = *rbs.index_of("lane_d_left"), out = *rbs.index_of("steer_adas");
    std::vector<double> us;
    sim_time t{};
    double sink = 0;
    for (int k = -steps / 10; k < steps; ++k) {
        const auto t0 = wall::now();
        rbs.set(in, to_seconds(t));
        step_end = t + step;
        rbs.send_due(t);
        p.run_until(t + step);
        rbs.deliver(t + step);
        sink += rbs.get(out);
        if (k >= 0) us.push_back(std::chrono::duration<double, std::micro>(wall::now() - t0).count());
        t += step;
    }
    if (sink == 12345.678) std::cerr << "";
    return summarise(us);
}

stats through_fmu(const std::filesystem::path& platform_file, unsigned threads, const char* tool_cpu, int steps)
{
    if (*tool_cpu) ::setenv("FIP_TOOL_CPU", tool_cpu, 1);
    else ::unsetenv("FIP_TOOL_CPU");
    fmi::fmu_instance m(fmi::fmu_package::open(test::fmu("vp")), "vp", {});
    const auto vr = [&](const char* n) { return m.description().find(n)->vr; };
    m.setup_experiment(sim_time{}, std::nullopt);
    const std::string pf = platform_file.string();
    const std::string strategy = threads == 1 ? "single-thread" : "per-vecu-threads";
    const fmi2ValueReference svr[] = {vr("platform"), vr("strategy")};
    const fmi2String sv[] = {pf.c_str(), strategy.c_str()};
    m.set_string(svr, sv);
    const fmi2ValueReference tvr[] = {vr("threads")};
    const fmi2Integer tv[] = {static_cast<fmi2Integer>(threads)};
    m.set_integer(tvr, tv);
    m.enter_initialization_mode();
    m.exit_initialization_mode();
    const fmi2ValueReference in[] = {vr("lane_d_left")}, out[] = {vr("steer_adas")};
    std::vector<double> us;
    sim_time t{};
    pin_self(0);
    for (int k = -steps / 10; k < steps; ++k) {
        const auto t0 = wall::now();
        const fmi2Real u[] = {to_seconds(t)};
        m.set_real(in, u);
        m.do_step(t, step);
        fmi2Real y[1];
        m.get_real(out, y);
        if (k >= 0) us.push_back(std::chrono::duration<double, std::micro>(wall::now() - t0).count());
        t += step;
    }
    pin_self(-1);
    m.terminate();
    return summarise(us);
}

nlohmann::json to_json(const stats& s) { return {{"mean_us", s.mean_us}, {"median_us", s.median_us}, {"p99_us", s.p99_us}}; }

} // namespace

int main(int argc, char** argv)
{
    std::string out_file;
    int steps = 2000;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc) out_file = argv[++i];
        else if (a == "--steps" && i + 1 < argc) steps = std::atoi(argv[++i]);
        else {
            std::cerr << "usage: bench_vp_fmu [--steps N] [--out FILE]\n";
            return a == "--help" || a == "-h" ? 0 : 2;
        }
    }
    try {
        test::temp_dir dir;
        const auto pf = write_platform(dir);
        nlohmann::json js;
        js["benchmark"] = "vp_fmu";
        js["step_s"] = to_seconds(step);
        js["quantum_s"] = 0.001;
        js["steps"] = steps;
        js["vecus"] = 2;
        js["firmware"] = "can_echo_lka + can_echo_atc";
        js["results"] = nlohmann::json::array();
        std::cerr << "| threads | in-process [us/step] | vp.fmu, tool on the master's core | vp.fmu, tool on the other core |\n"
                     "|---|---|---|---|\n";
        for (unsigned threads : {1u, 2u}) {
            const auto a = in_process(pf, threads, steps);
            const auto same = through_fmu(pf, threads, "0", steps);
            const auto other = through_fmu(pf, threads, "1", steps);
            js["results"].push_back({{"threads", threads},
                                     {"in_process", to_json(a)},
                                     {"fmu_same_core", to_json(same)},
                                     {"fmu_other_core", to_json(other)}});
            std::fprintf(stderr, "| %u | %.1f (median %.1f) | %.1f (median %.1f) | %.1f (median %.1f) |\n", threads, a.mean_us,
                         a.median_us, same.mean_us, same.median_us, other.mean_us, other.median_us);
        }
        std::cout << js.dump(2) << "\n";
        if (!out_file.empty()) std::ofstream(out_file) << js.dump(2) << "\n";
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "bench_vp_fmu: " << e.what() << "\n";
        return 1;
    }
}
