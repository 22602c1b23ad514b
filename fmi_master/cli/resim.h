#pragma once
/// adas-cosim resim: re-simulation of a recorded drive, open loop (docs/resim.md). The ADAS inputs recorded in a
/// run's results.csv are played back (replay.fmu) into an ADAS component — the model in the loop or a firmware
/// configuration on the VP, possibly changed (another build, a calibration) — and its recomputed outputs are
/// compared with the recorded ones, row by row: resim.csv side by side with the differences, resim.json and
/// resim.md saying whether and where they differ.
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace adas::cli {

/// The options of `adas-cosim resim`.
struct resim_args {
    std::string recording;           ///< a run's folder (results.csv) or its results.csv
    std::string sc;                  ///< adas, sca … scd (default: the recording's: vp → scd, adas → adas)
    std::string platform;            ///< a platform file instead of ecu_apps/sc/<sc>/platform.json
    std::vector<std::string> params; ///< --param for the re-simulation (e.g. vp.ecu2.lka_distance_gain=1.5)
    std::string out;                 ///< default: <recording>/resim-<sc>
    std::string fmu_dir;             ///< default: the build's FMUs
    bool expect_identical = false;   ///< exit 1 when an output differs
    /// CAN log replay instead of the signal replay: this candump file ("" with the flag: <recording>/can0.log) is
    /// played onto the ECUs' bus in place of the residual bus's sensor frames (vp.fmu's can_replay).
    std::string can_log;
    bool can = false;
    /// Trajectory replay: the recording is an ego trajectory (a run's results.csv, a time,x,y,yaw,speed CSV or SUMO
    /// FCD output) that vehicle.fmu follows exactly on `net` while its lane camera measures.
    bool trajectory = false;
    std::string net;                      ///< with --trajectory: the SUMO net (a path or country, city)
    std::string vehicle = "car";          ///< with --trajectory: the vehicle preset or file
    std::string trajectory_vehicle = "ego"; ///< with --trajectory: the FCD vehicle
};

CLI::App* add_resim_command(CLI::App& app, resim_args& args);

/// Carries out `adas-cosim resim`; returns the exit code (1: the run failed, or --expect-identical and a difference).
int resim_command(const resim_args& args);

} // namespace adas::cli
