#pragma once
/// `adas-cosim run ... --live [PORT]`: the run's options for the live view and the objects that serve it.
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "adas/live/live_view.h"
#include "adas/master/execution.h"
#include "adas/master/realtime_pacer.h"
#include "adas/ssp/system_structure.h"

namespace adas::cli {

/// The live view's command-line options.
struct live_args {
    int port = -1;                      ///< -1: no live view; 0: any free port
    std::string address = "127.0.0.1";  ///< --live-address
    std::string net;                    ///< --live-net: the .net.xml to draw (default: from the system)
    unsigned fps = 25;                  ///< --live-fps
    std::string vehicles_variable;      ///< "component.vehicle_states", found by live_parameters()
    bool drive = false;                 ///< --live-drive: the page drives the driver component
    std::string drive_component;        ///< the component with source + ext_* inputs, found by live_parameters()
    bool enabled() const { return port >= 0; }
};

/// Adds --live [PORT], --live-address, --live-net and --live-fps to the run subcommand.
void add_live_options(CLI::App* run, live_args& args);

/// Start values the live view needs: every component whose FMU has `vehicle_states_period` (traffic.fmu) refreshes
/// its `vehicle_states` at the frame rate. Remembers the first such variable in `args.vehicles_variable`.
/// With --live-drive also `<driver>.source=external` for the first component with `source` and `ext_throttle`
/// (remembered in `args.drive_component`); throws adas::error when there is none.
std::vector<std::string> live_parameters(live_args& args, const ssp::system_structure& system);

/// The server, the controls and the observer of one live run; prints the URL on construction.
class live_session {
public:
    live_session(const live_args& args, const ssp::system_structure& system, const std::vector<std::string>& params,
                 master::execution& ex, master::realtime_pacer& pacer, const std::atomic<bool>* cancel);
    /// The observer to add to the run (before the pacer).
    master::observer* observer() { return view_.get(); }

private:
    live::live_control control_;
    std::unique_ptr<live::live_server> server_;
    std::unique_ptr<live::live_view> view_;
};

} // namespace adas::cli
