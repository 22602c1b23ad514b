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
#include "adas/master/run_summary.h"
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
    std::vector<std::string> local_signals; ///< locals the page shows (vp.fmu's ecuN_mips/idle), found by live_parameters()
    bool paused = false;                ///< --live-paused: start paused (the page's Resume starts the run)
    double linger = 2;                  ///< --live-linger: seconds the server stays up after the run while a page is connected
    bool token = false;                 ///< --live-token: the page's data and WebSocket need the printed URL's token
    bool enabled() const { return port >= 0; }
};

/// Adds --live [PORT], --live-address, --live-net, --live-fps, --live-drive, --live-paused, --live-linger and
/// --live-token to the run subcommand.
void add_live_options(CLI::App* run, live_args& args);

/// Start values the live view needs: every component whose FMU has `vehicle_states_period` (traffic.fmu) refreshes
/// its `vehicle_states` and `tls_states` at the frame rate (the first such variable remembered in
/// `args.vehicles_variable`); every component whose FMU has `load_period` and `ecu1_mips` (vp.fmu) measures its
/// vECUs' load every 0.5 s (its `ecuN_mips`/`ecuN_idle` locals added to `args.local_signals`).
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
    /// After the run: keeps the server up for --live-linger seconds while a page is connected, so it shows the
    /// final frame (`finished` or `failed`); returns at once without a page or when `cancel` is set.
    void linger(const std::atomic<bool>* cancel);

private:
    double linger_s_ = 0;
    live::live_control control_;
    std::unique_ptr<live::live_server> server_;
    std::unique_ptr<live::live_view> view_;
};

/// Starts the live session; when that fails (the port is taken), `summary` records the error (status "error" in
/// summary.json) before it is thrown on, as for a run that failed.
std::unique_ptr<live_session> start_live_session(const live_args& args, const ssp::system_structure& system,
                                                 const std::vector<std::string>& params, master::execution& ex,
                                                 master::realtime_pacer& pacer, const std::atomic<bool>* cancel,
                                                 master::run_summary& summary);

/// `--live PATH` means `--live=8080 PATH`: CLI11 would take a following argument as the optional port (and then
/// reject it), so a `--live` whose next argument is not a port number gets the default port written out. Returns
/// the arguments (argv[0] included) to parse.
std::vector<std::string> live_port_default(int argc, const char* const* argv);

} // namespace adas::cli
