#pragma once
/// `adas-cosim scenario`: from a map or a SUMO configuration to a runnable scenario (docs/own-network.md). Imports an
/// OpenStreetMap or OpenDRIVE file with netconvert (cached), gives a map without demand random background traffic
/// (SUMO's randomTrips.py), chooses or checks the ego's route (SUMO's router, duarouter), and writes an .ssd for the
/// chosen ECU stack from the project's scenario templates, with every path relative to it (docs/paths.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace adas::cli {

/// What the scenario is made from and how (the options of `adas-cosim scenario`, also `adas-cosim run --sumocfg`).
struct scenario_args {
    std::string sumocfg;                  ///< a SUMO configuration (its net, routes and additional files)
    std::string net;                      ///< or a .net.xml, with optional routes and additional files
    std::vector<std::string> routes, additional;
    std::string osm;                      ///< or an OpenStreetMap file, imported with netconvert
    std::string opendrive;                ///< or an OpenDRIVE file, imported with netconvert
    std::string out;                      ///< folder to write into (default: scenarios/<name> under the working dir)
    std::string name;                     ///< the system's name (default: the input's file name without extension)
    std::string ego_route = "auto";       ///< auto | FROM,TO | EDGE,EDGE,EDGE,...
    std::string ego_start;                ///< EDGE[:LANE[:POS]]; default: the route's first edge
    double ego_speed_kmh = 0;             ///< the driver's highest wanted speed; 0: the speed limits
    std::string sc = "none";              ///< none | adas | sca | scb | scc | scd
    std::optional<double> stop;           ///< [s]; default from the route's length
    std::optional<double> traffic_scale;  ///< SUMO --scale; default 1 (the demand as it is)
    int seed = 42;
    std::string weather = "clear";        ///< clear | rain | heavy-rain | fog | snow
    double random_traffic = -1;           ///< vehicles per hour for a map without demand; -1: 600, 0: none
    double min_route_length = 1000;       ///< [m] for --ego-route auto
    int min_turns = 3;                    ///< junction turns for --ego-route auto
    std::string fmu_dir;                  ///< where the FMUs are (default: the build's fmus/)
    std::string platform;                 ///< the vp platform file (default: ecu_apps/sc/<sc>/platform.json)
    bool quiet = false;
};

/// What make_scenario wrote.
struct scenario_files {
    std::filesystem::path ssd;            ///< the scenario
    std::filesystem::path sumocfg, net;   ///< the SUMO configuration and network it uses
    std::vector<std::string> route;       ///< the ego's route
    double route_length_m = 0;
    int turns = 0;
};

/// Adds the input and ego options to `app` (the scenario command, or `run` for the one-step form).
void add_scenario_options(CLI::App* app, scenario_args& a, bool with_out);
/// Adds the `scenario` subcommand.
CLI::App* add_scenario_command(CLI::App& app, scenario_args& a);
/// The system's name: --name, else the input's file name up to its first '.'.
std::string scenario_name(const scenario_args& a);
/// True when one of the map inputs is given.
bool has_scenario_input(const scenario_args& a);
/// Writes the scenario; throws adas::error naming the file and what to do on bad input.
scenario_files make_scenario(const scenario_args& a);
/// The subcommand: make_scenario and a summary on stdout.
int scenario_command(const scenario_args& a);

} // namespace adas::cli
