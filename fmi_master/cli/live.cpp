#include "live.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <random>
#include <thread>

#include "adas/core/error.h"
#include "adas/fmi/fmu_package.h"
#include "adas/live/road_map.h"

namespace fs = std::filesystem;

namespace adas::cli {

namespace {

/// The page's files: <bin>/../share/adas-cosim/live (the build tree and an installation), else the source tree.
fs::path find_assets()
{
    std::error_code ec;
    const auto exe = fs::read_symlink("/proc/self/exe", ec);
    const auto installed = exe.parent_path().parent_path() / "share" / "adas-cosim" / "live";
    if (!ec && fs::exists(installed / "index.html")) return installed;
    return fs::path(ADAS_SOURCE_DIR) / "fmi_master" / "live" / "www";
}

/// 128 random bits in hex (std::random_device reads the kernel's random source on Linux).
std::string random_token()
{
    std::random_device rd;
    static constexpr char hex[] = "0123456789abcdef";
    std::string out;
    for (int i = 0; i < 4; ++i)
        for (auto v = rd(), k = 0u; k < 8; ++k, v >>= 4) out += hex[v & 0xf];
    return out;
}

} // namespace

void add_live_options(CLI::App* run, live_args& args)
{
    run->add_option("--live", args.port,
                    "Serve a live view of the run at http://127.0.0.1:PORT/ (default 8080; 0 = any free port, the URL "
                    "is printed); paces at real time unless --speed says otherwise (see docs/live.md)")
        ->expected(0, 1)
        ->default_str("8080")
        ->check(CLI::Range(0, 65535));
    run->add_option("--live-address", args.address, "Address the live view listens on (default loopback only)");
    run->add_option("--live-net", args.net, "SUMO .net.xml the live view draws (default: the system's net/sumocfg parameter)")
        ->check(CLI::ExistingFile);
    run->add_flag("--live-drive", args.drive,
                  "With --live: drive from the page's keys (the driver component's source=external; docs/live.md)");
    run->add_option("--live-fps", args.fps, "Live view frames per second of wall time (default 25)")
        ->check(CLI::Range(1, 100));
    run->add_flag("--live-paused", args.paused,
                  "With --live: start paused, so the page can be opened first (its Pause/Resume button or space starts the run)");
    run->add_option("--live-linger", args.linger,
                    "With --live: seconds the page stays served after the run while a browser is connected (default 2)")
        ->check(CLI::Range(0.0, 3600.0));
    run->add_flag("--live-token", args.token,
                  "With --live: the page's data and WebSocket need a random token of this run, part of the printed URL "
                  "(keeps other users of this machine out; docs/live.md)");
}

std::vector<std::string> live_port_default(int argc, const char* const* argv)
{
    std::vector<std::string> out(argv, argv + argc);
    for (std::size_t i = 1; i + 1 < out.size(); ++i) {
        if (out[i] != "--live") continue;
        const std::string& next = out[i + 1];
        const bool port = !next.empty() && next.size() <= 5 &&
                          std::all_of(next.begin(), next.end(), [](unsigned char c) { return std::isdigit(c); });
        if (!port && !next.starts_with("-")) out[i] = "--live=8080";
    }
    return out;
}

std::vector<std::string> live_parameters(live_args& args, const ssp::system_structure& system)
{
    std::vector<std::string> out;
    for (const auto& c : system.components) {
        const auto pkg = fmi::fmu_package::open(c.source);
        if (!pkg->description().find("vehicle_states_period") || !pkg->description().find("vehicle_states")) continue;
        out.push_back(c.name + ".vehicle_states_period=" + std::to_string(1.0 / args.fps));
        if (args.vehicles_variable.empty()) args.vehicles_variable = c.name + ".vehicle_states";
    }
    // vp.fmu's vECU load (wall-clock MIPS, idle share): locals, so never in results.csv, sampled every 0.5 s.
    for (const auto& c : system.components) {
        const auto pkg = fmi::fmu_package::open(c.source);
        const auto& md = pkg->description();
        if (!md.find("load_period") || !md.find("ecu1_mips")) continue;
        out.push_back(c.name + ".load_period=0.5");
        for (const auto& v : md.variables)
            if (v.causality_ == fmi::causality::local && (v.name.ends_with("_mips") || v.name.ends_with("_idle")))
                args.local_signals.push_back(c.name + "." + v.name);
    }
    if (args.drive) {
        for (const auto& c : system.components) {
            const auto pkg = fmi::fmu_package::open(c.source);
            if (!pkg->description().find("source") || !pkg->description().find("ext_throttle")) continue;
            out.push_back(c.name + ".source=external");
            args.drive_component = c.name;
            break;
        }
        if (args.drive_component.empty())
            throw error("--live-drive: no component of " + system.file.string() +
                        " has the driver FMU's source parameter and ext_* inputs (add driver.fmu to the system)");
    }
    return out;
}

live_session::live_session(const live_args& args, const ssp::system_structure& system,
                           const std::vector<std::string>& params, master::execution& ex, master::realtime_pacer& pacer,
                           const std::atomic<bool>* cancel)
{
    live::live_server_options so;
    so.address = args.address;
    so.port = args.port;
    so.assets = find_assets();
    if (args.token) so.token = random_token();
    server_ = std::make_unique<live::live_server>(so, [this](const std::string& m) { control_.handle(m); });

    const fs::path net = args.net.empty() ? live::find_road_network(system, params, ADAS_SUMO_NETS_DIR) : fs::path(args.net);
    std::string map = R"({"lanes":[],"junctions":[],"bounds":[-50,-50,50,50]})";
    if (!net.empty()) map = live::road_map_json(net);
    else std::cerr << "adas-cosim: live view: no component names a SUMO network; the page shows no roads (--live-net FILE)\n";
    server_->set_document("/net.json", "application/json", std::move(map));

    live::live_view_options vo;
    vo.frame_interval = std::chrono::milliseconds(1000 / args.fps);
    vo.vehicles_variable = args.vehicles_variable;
    vo.drive_component = args.drive_component;
    vo.local_signals = args.local_signals;
    view_ = std::make_unique<live::live_view>(ex, *server_, control_, pacer, cancel, vo);
    linger_s_ = args.linger;
    if (args.paused) control_.handle(R"({"cmd":"pause"})");
    std::cout << "adas-cosim: live view at " << server_->url() << std::endl;
    if (args.paused) std::cout << "adas-cosim: paused until Resume (or space) on the page" << std::endl;
}

std::unique_ptr<live_session> start_live_session(const live_args& args, const ssp::system_structure& system,
                                                 const std::vector<std::string>& params, master::execution& ex,
                                                 master::realtime_pacer& pacer, const std::atomic<bool>* cancel,
                                                 master::run_summary& summary)
{
    try {
        return std::make_unique<live_session>(args, system, params, ex, pacer, cancel);
    } catch (const std::exception& e) {
        summary.started(ex);
        try {
            summary.finished(ex, e.what());
        } catch (const std::exception&) {
            // the summary cannot be written: the live view's error is the one to report
        }
        throw;
    }
}

void live_session::linger(const std::atomic<bool>* cancel)
{
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(linger_s_);
    while (server_->clients() > 0 && std::chrono::steady_clock::now() < until && !(cancel && cancel->load()))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

} // namespace adas::cli
