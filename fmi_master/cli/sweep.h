#pragma once
/// adas-cosim sweep: one scenario over the Cartesian product of parameter lists, each run a child process
/// `adas-cosim run … --out OUT/<run name>`, N at a time, merged into OUT/summary.csv and summary.md; or the same
/// runs written out as a job list for GNU parallel (docs/sweep.md).
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace adas::cli {

/// The options of `adas-cosim sweep`.
struct sweep_args {
    std::string scenario;              ///< the .ssd to sweep
    std::vector<std::string> vary;     ///< component.parameter=v1,v2,… (repeatable)
    std::vector<std::string> seeds;    ///< traffic.seed (and driver.seed when there is a driver)
    std::vector<std::string> weather;  ///< named weathers or precipitation in mm/h
    std::vector<std::string> sc;       ///< system configurations: sibling scenarios <base>_<sc>.ssd
    std::vector<std::string> quantum;  ///< vp.quantum as durations (100us, 1ms)
    std::string stop;                  ///< --stop passed to every run
    std::string step;                  ///< --step passed to every run
    std::vector<std::string> params;   ///< --param passed to every run
    unsigned jobs = 1;                 ///< runs at a time
    std::string out;                   ///< the sweep's directory (default results/sweep-<scenario>)
    std::string emit_jobs;             ///< write a GNU parallel job list here instead of running
    std::string summarize;             ///< only merge this directory of run directories
    bool dry_run = false;              ///< print the runs and stop
};

/// Registers the `sweep` subcommand on `app` with its options bound to `args`; returns it.
CLI::App* add_sweep_command(CLI::App& app, sweep_args& args);

/// Carries out `adas-cosim sweep`; returns the exit code (0 all runs ok, 1 a run failed, 130 interrupted).
int sweep_command(const sweep_args& args);

} // namespace adas::cli
