// adas-cosim: the FMI 2.0 co-simulation master's command line.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <CLI/CLI.hpp>

#include "adas/core/error.h"
#include "adas/fmi/fmu_package.h"
#include "adas/master/csv_recorder.h"
#include "adas/master/drive_component.h"
#include "adas/master/execution.h"
#include "adas/master/realtime_pacer.h"
#include "adas/master/run.h"
#include "adas/master/run_summary.h"
#include "adas/ssp/system_structure.h"
#include "live.h"
#include "progress_bar.h"
#include "report.h"
#include "resim.h"
#include "scenario.h"
#include "sweep.h"
#include "test_command.h"
#include "temp_root.h"
#include "validators.h"

namespace fs = std::filesystem;

#ifdef ADAS_ALLOCATOR_JEMALLOC
#define ADAS_ALLOCATOR_NAME "jemalloc"
#else
#define ADAS_ALLOCATOR_NAME "glibc malloc"
#endif
#ifndef ADAS_UNICORN_BUILD
#define ADAS_UNICORN_BUILD "none (built without the virtual platform)"
#endif

namespace {

std::atomic<bool> g_cancel{false};
extern "C" void on_signal(int) { g_cancel.store(true); }

/// A fatal signal in adas-cosim's process. With the tools loaded in-process (the default) it is as likely a tool's
/// as the master's: say how to find out, then die of the same signal (the handler is reset: default action, core).
extern "C" void on_fatal_signal(int sig)
{
    static const char text[] =
        "\nadas-cosim: fatal signal in this process. The project's tools (traffic, vehicle, vp) run inside adas-cosim "
        "by default: run again with --isolate all (or FIP_TRANSPORT=unix) to have a tool that crashed reported with "
        "its output, and the results written so far kept (docs/fip.md \"In-process tools\")\n";
    const ssize_t ignored = ::write(STDERR_FILENO, text, sizeof text - 1);
    (void)ignored;
    ::raise(sig);
}

void explain_fatal_signals()
{
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) // the sanitizers report these themselves
    struct sigaction sa{};
    sa.sa_handler = on_fatal_signal;
    sa.sa_flags = SA_RESETHAND | SA_NODEFER;
    sigemptyset(&sa.sa_mask);
    for (int sig : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) ::sigaction(sig, &sa, nullptr);
#endif
}

struct run_args {
    std::string system;
    std::optional<double> stop;
    std::string step;
    std::string out;
    std::vector<std::string> params;
    std::vector<std::string> step_multiples; ///< --step-multiple component=N
    std::vector<std::string> record;
    unsigned threads = 0;
    std::string algorithm = "jacobi";
    std::string schedule = "auto";
    std::vector<std::string> isolate; ///< --isolate: components whose tools run as processes
    bool realtime = false;
    double speed = 1.0;
    bool fmu_log = false;
    bool quiet = false;
    double progress_period = 5; ///< --progress: seconds between progress lines when stderr is not a terminal
    unsigned decimation = 1;
    std::string replay;       ///< drive log to replay (driver component in replay mode)
    std::string record_drive; ///< drive log to record (driver component in record mode)
    adas::cli::live_args live; ///< --live: the browser view (docs/live.md)
    adas::cli::scenario_args map; ///< --sumocfg / --net / --osm / --opendrive: make the scenario first
};

/// Applies one `--step-multiple component=N`: the component then steps every N base steps (its stepMultiple).
void apply_step_multiple(adas::ssp::system_structure& system, const std::string& arg)
{
    const auto eq = arg.find('=');
    const std::string name = arg.substr(0, eq);
    int n = 0;
    try {
        std::size_t used = 0;
        if (eq != std::string::npos) n = std::stoi(arg.substr(eq + 1), &used);
        if (eq == std::string::npos || used != arg.size() - eq - 1) n = 0;
    } catch (const std::exception&) {
        n = 0;
    }
    if (n < 1) throw adas::error("--step-multiple '" + arg + "': write component=N with N >= 1, e.g. traffic=50");
    for (auto& c : system.components)
        if (c.name == name) {
            c.step_multiple = n;
            return;
        }
    std::string names;
    for (const auto& c : system.components) names += (names.empty() ? "" : ", ") + c.name;
    throw adas::error("--step-multiple '" + arg + "': the system has no component '" + name + "' (it has: " + names + ")");
}

int run_command(run_args& a)
{
    if (adas::cli::has_scenario_input(a.map)) {
        // the one-step form: the scenario goes into <out>/scenario, the results into <out>
        if (!a.system.empty())
            throw adas::error("give either a scenario (.ssd) or a map (--sumocfg, --net, --osm, --opendrive), not both");
        if (a.out.empty()) a.out = (fs::path("results") / adas::cli::scenario_name(a.map)).string();
        a.map.out = (fs::path(a.out) / "scenario").string();
        a.map.stop = a.stop;
        a.map.quiet = a.quiet;
        a.system = adas::cli::make_scenario(a.map).ssd.string();
    } else if (a.system.empty()) {
        throw adas::error("run: give a scenario (.ssd), or a map with --sumocfg, --net, --osm or --opendrive");
    }
    auto system = adas::ssp::load_system_structure(a.system);
    for (const auto& sm : a.step_multiples) apply_step_multiple(system, sm);
    adas::master::execution_options opt;
    opt.algorithm = a.algorithm;
    opt.threads = a.threads;
    opt.how = adas::master::parse_schedule(a.schedule);
    if (!a.isolate.empty()) {
        // Read by the FIP adapter at fmi2Instantiate (docs/fip.md, "In-process tools").
        std::string list;
        for (const auto& n : a.isolate) {
            const bool known = n == "all" || std::any_of(system.components.begin(), system.components.end(),
                                                         [&](const auto& c) { return c.name == n; });
            if (!known) {
                std::string names;
                for (const auto& c : system.components) names += (names.empty() ? "" : ", ") + c.name;
                throw adas::error("--isolate " + n + ": the system has no component '" + n + "' (it has: " + names +
                                  "; or give 'all')");
            }
            list += (list.empty() ? "" : ",") + n;
        }
        ::setenv("FIP_ISOLATE", list.c_str(), 1);
    }
    if (!a.step.empty()) {
        try {
            opt.base_step = adas::parse_duration(a.step);
        } catch (const adas::error& e) {
            throw adas::error(std::string("--step: ") + e.what());
        }
        if (opt.base_step->count() <= 0) throw adas::error("--step " + a.step + ": the base step must be at least 1 ns");
    }
    opt.stop_time = a.stop;
    // --replay / --record-drive first, so that an explicit --param still wins.
    if (!a.replay.empty() && !a.record_drive.empty())
        throw adas::error("--replay and --record-drive exclude each other: a drive is either replayed or recorded");
    if (!a.replay.empty()) opt.parameters = adas::master::drive_parameters(system, a.replay, false);
    if (!a.record_drive.empty()) opt.parameters = adas::master::drive_parameters(system, a.record_drive, true);
    if (a.live.enabled()) {
        const auto live = adas::cli::live_parameters(a.live, system);
        opt.parameters.insert(opt.parameters.begin(), live.begin(), live.end());
    }
    opt.parameters.insert(opt.parameters.end(), a.params.begin(), a.params.end());
    opt.record = a.record.empty() ? system.record : a.record; // the .ssd's annotation unless the command line says
    opt.fmu_logging = a.fmu_log;

    const fs::path out = a.out.empty() ? fs::path("results") / (system.name.empty() ? "run" : system.name) : fs::path(a.out);
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw adas::error("cannot create output directory " + out.string() + ": " + ec.message());
    // Every tool writes its outputs into the run's folder (vp.fmu: task and CAN traces, vp_stats.json), so runs
    // into different folders never share a file (docs/master.md "Outputs").
    ::setenv("ADAS_OUT_DIR", fs::absolute(out).lexically_normal().c_str(), 1);
    // Without --replay / --record-drive a driver's drive is recorded into <out>/drive.log; --param still wins.
    if (a.replay.empty() && a.record_drive.empty()) {
        const auto rec = adas::master::default_drive_recording(system, a.params, out / "drive.log");
        opt.parameters.insert(opt.parameters.begin(), rec.begin(), rec.end());
    }

    adas::master::execution ex(system, opt);
    adas::master::csv_recorder csv(out / "results.csv", a.decimation);
    adas::master::run_summary summary(out / "summary.json");
    adas::master::realtime_pacer pacer(a.speed);
    const bool terminal = isatty(STDERR_FILENO);
    adas::cli::progress_bar progress(terminal, std::chrono::milliseconds{std::llround(a.progress_period * 1e3)});
    std::vector<adas::master::observer*> observers{&csv};
    std::unique_ptr<adas::cli::live_session> live;
    if (a.live.enabled()) live = adas::cli::start_live_session(a.live, system, opt.parameters, ex, pacer, &g_cancel, summary);
    if (live) observers.push_back(live->observer()); // before the pacer: a pause holds the run before pacing
    if (a.realtime || live) observers.push_back(&pacer);
    if (!a.quiet && (terminal || a.progress_period > 0)) observers.push_back(&progress);
    if (a.realtime || live) summary.track(pacer);
    observers.push_back(&summary);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    adas::master::run_to_end(ex, observers, &g_cancel);
    if (live) live->linger(&g_cancel);
    if (!a.quiet)
        std::cout << "adas-cosim: " << ex.steps() << " steps to t=" << adas::to_seconds(ex.time()) << " s; results in "
                  << out.string() << "/results.csv, summary.json\n";
    return 0;
}

std::string pad(std::string s, std::size_t w)
{
    if (s.size() < w) s.append(w - s.size(), ' ');
    return s;
}

int inspect_command(const std::string& path)
{
    const auto pkg = adas::fmi::fmu_package::open(path);
    const auto& md = pkg->description();
    auto yes = [](bool b) { return b ? "yes" : "no"; };
    std::cout << "FMU            " << path << "\n"
              << "model          " << md.model_name << (md.description.empty() ? "" : " — " + md.description) << "\n"
              << "FMI version    " << md.fmi_version << "\n"
              << "GUID           " << md.guid << "\n"
              << "generated by   " << (md.generation_tool.empty() ? "(not stated)" : md.generation_tool) << "\n"
              << "identifier     " << md.model_identifier << " (binaries/linux64/" << md.model_identifier << ".so)\n"
              << "capabilities   variable step " << yes(md.can_handle_variable_step) << ", asynchronous "
              << yes(md.can_run_asynchronously) << ", get/set state " << yes(md.can_get_and_set_state)
              << ", once per process " << yes(md.can_be_instantiated_only_once) << "\n";
    if (md.default_start || md.default_stop || md.default_step)
        std::cout << "experiment     start " << md.default_start.value_or(0) << " s, stop "
                  << (md.default_stop ? std::to_string(*md.default_stop) + " s" : "-") << ", step "
                  << (md.default_step ? std::to_string(*md.default_step) + " s" : "-") << "\n";
    std::cout << "\n";
    std::vector<std::array<std::string, 9>> rows;
    rows.push_back({"name", "vr", "type", "causality", "variability", "initial", "start", "unit", "description"});
    for (const auto& v : md.variables)
        rows.push_back({v.name, std::to_string(v.vr), std::string(adas::fmi::to_string(v.type)),
                        std::string(adas::fmi::to_string(v.causality_)), std::string(adas::fmi::to_string(v.variability_)),
                        std::string(adas::fmi::to_string(v.initial)), v.start.value_or(""), v.unit, v.description});
    std::array<std::size_t, 9> w{};
    for (const auto& r : rows)
        for (std::size_t i = 0; i < r.size(); ++i) w[i] = std::max(w[i], r[i].size());
    for (const auto& r : rows) {
        std::string line;
        for (std::size_t i = 0; i < r.size(); ++i) line += (i + 1 < r.size() ? pad(r[i], w[i] + 2) : r[i]);
        while (!line.empty() && line.back() == ' ') line.pop_back();
        std::cout << line << "\n";
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    // A file size limit (ulimit -f) must be a write error (EFBIG), reported and cleaned up like a full disk, not
    // SIGXFSZ killing the master with its tools still running (docs/failure.md); from the first write on (the CSV
    // header is written before the run starts).
    std::signal(SIGXFSZ, SIG_IGN);
    explain_fatal_signals();
    CLI::App app{"adas-cosim — FMI 2.0 co-simulation master for virtual ADAS prototyping"};
    app.require_subcommand(1);
    app.set_version_flag("--version", std::string("adas-cosim " ADAS_VERSION "\nlibunicorn (vp-run, adas-vp-tool): ") +
                                          ADAS_UNICORN_BUILD + "\nheap allocator: " ADAS_ALLOCATOR_NAME);

    run_args ra;
    auto* run = app.add_subcommand("run", "Run an SSP system (.ssd) and write results.csv and summary.json");
    run->add_option("system", ra.system, "System structure description (.ssd); or make one from a map with the "
                                         "options of `adas-cosim scenario` (--sumocfg, --net, --osm, --opendrive, --ego-...)")
        ->check(CLI::ExistingFile);
    run->add_option("--stop", ra.stop, "Stop time in seconds (default: the .ssd's DefaultExperiment)");
    run->add_option("--step", ra.step, "Base step, e.g. 2ms or 0.002 (default: the .ssd's annotation)");
    run->add_option("--out", ra.out, "Output directory (default: results/<system name>)");
    run->add_option("--param", ra.params, "Start value component.variable=value (repeatable)");
    run->add_option("--step-multiple", ra.step_multiples,
                    "component=N: the component steps every N base steps (overrides the .ssd's stepMultiple; "
                    "repeatable), e.g. traffic=50 with --param traffic.step_length=0.1");
    run->add_option("--record", ra.record, "Record variables matching a glob on component.variable (repeatable; default: "
                    "all outputs, or the .ssd's record annotation); +GLOB adds to the outputs, e.g. '+driver.path_*'");
    run->add_option("--threads", ra.threads, "Worker threads for Jacobi (0 = one per core)");
    run->add_option("--algorithm", ra.algorithm, "Master algorithm")->check(CLI::IsMember({"jacobi", "gauss-seidel"}));
    run->add_option("--schedule", ra.schedule, "Jacobi: auto (inline unless a step is long, then on its own thread; "
                    "default), inline (everything on the master's thread) or overlap (every FMU on its own thread)")
        ->check(CLI::IsMember({"auto", "inline", "overlap"}));
    run->add_option("--isolate", ra.isolate, "Run this component's tool as a process, not inside adas-cosim "
                    "(repeatable; 'all' for every tool; FIP_TRANSPORT=unix does the same for all)");
    run->add_flag("--realtime", ra.realtime, "Pace the run to wall-clock time and count overruns");
    run->add_option("--speed", ra.speed, "With --realtime: simulated seconds per wall second")->check(adas::cli::positive());
    run->add_option("--decimate", ra.decimation, "Write every Nth base step to the CSV")->check(adas::cli::whole_at_least(1));
    run->add_option("--replay", ra.replay, "Replay a drive log: the driver component (mode + drive_log parameters) "
                    "reproduces the recorded outputs step by step")->check(CLI::ExistingFile);
    run->add_option("--record-drive", ra.record_drive, "Record the driver component's outputs at every step into a drive log");
    run->add_flag("--fmu-log", ra.fmu_log, "Turn on the FMUs' debug logging (loggingOn)");
    run->add_flag("-q,--quiet", ra.quiet, "No progress bar or final line");
    run->add_option("--progress", ra.progress_period,
                    "Seconds between progress lines when stderr is not a terminal (default 5; 0: none)")
        ->check(CLI::Range(0.0, 86400.0));
    adas::cli::add_live_options(run, ra.live);
    adas::cli::add_scenario_options(run, ra.map, false);

    adas::cli::scenario_args sc;
    auto* scenario = adas::cli::add_scenario_command(app, sc);

    std::string fmu_path;
    auto* inspect = app.add_subcommand("inspect", "Print an FMU's model description and variables");
    inspect->add_option("fmu", fmu_path, "A .fmu file or an unpacked FMU directory")->required()->check(CLI::ExistingPath);

    adas::cli::sweep_args sa;
    auto* sweep = adas::cli::add_sweep_command(app, sa);
    adas::cli::report_args rp;
    auto* report = adas::cli::add_report_command(app, rp);
    adas::cli::test_args ta;
    auto* test = adas::cli::add_test_command(app, ta);
    adas::cli::resim_args rs;
    auto* resim = adas::cli::add_resim_command(app, rs);

    // `--live a.ssd`: the port is optional, so give the default port before CLI11 reads the file name as one.
    const auto args = adas::cli::live_port_default(argc, argv);
    std::vector<const char*> args_c;
    for (const auto& a : args) args_c.push_back(a.c_str());
    CLI11_PARSE(app, argc, args_c.data());
    try {
        // Every temporary file of this process and its tools lives under one root, removed when main returns
        // (also after an error or Ctrl-C); one left by a killed adas-cosim is removed here by the next.
        const adas::cli::temp_root temporaries;
        if (*run) return run_command(ra);
        if (*sweep) return adas::cli::sweep_command(sa);
        if (*scenario) return adas::cli::scenario_command(sc);
        if (*inspect) return inspect_command(fmu_path);
        if (*report) return adas::cli::report_command(rp);
        if (*test) return adas::cli::test_command(ta);
        if (*resim) return adas::cli::resim_command(rs);
    } catch (const std::exception& e) {
        std::cerr << "adas-cosim: error: " << e.what() << adas::resource_hint(e.what()) << "\n";
        return g_cancel.load() ? 130 : 1;
    }
    return 0;
}
