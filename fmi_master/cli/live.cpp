#include "live.h"

#include <filesystem>
#include <iostream>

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
    view_ = std::make_unique<live::live_view>(ex, *server_, control_, pacer, cancel, vo);
    std::cout << "adas-cosim: live view at " << server_->url() << std::endl;
}

} // namespace adas::cli
