#pragma once
/// adas-cosim test: test drives with verdicts (docs/testing.md). Each catalogue entry is a folder with a criteria
/// file (criteria.txt) and one scenario per system configuration (adas.ssd, sca.ssd … scd.ssd). Every entry ×
/// configuration × seed is run (`adas-cosim run`, N at a time), its criteria evaluated by scripts/drive_metrics.py
/// (the firmware runs also against the model-in-the-loop run of the same seed), and the verdicts written as a table,
/// JUnit XML and report.md.
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace adas::cli {

/// The options of `adas-cosim test`.
struct test_args {
    std::vector<std::string> paths;  ///< catalogue entries or folders of them (default: the project's catalogue)
    std::vector<std::string> sc;     ///< configurations: adas, sca … scd, or all (default: adas, scd)
    std::vector<std::string> seeds;  ///< traffic.seed and driver.seed of each run (default: the scenario's own)
    unsigned jobs = 1;               ///< runs at a time
    std::string out;                 ///< results folder (default results/test)
    std::string stop;                ///< --stop for every run (default: each scenario's own)
    std::vector<std::string> params; ///< --param for every run
    std::string junit;               ///< JUnit XML file (default <out>/junit.xml)
    bool list = false;               ///< print the runs and stop
    bool no_plots = false;           ///< report.md without the plots of failing criteria
};

/// Registers the `test` subcommand on `app` with its options bound to `args`; returns it.
CLI::App* add_test_command(CLI::App& app, test_args& args);

/// Carries out `adas-cosim test`; returns the exit code: 0 every criterion passed, 1 one failed or a run failed,
/// 130 interrupted. Bad input (a missing scenario, a criteria file with an error) throws adas::error.
int test_command(const test_args& args);

} // namespace adas::cli
