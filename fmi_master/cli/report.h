#pragma once
/// `adas-cosim report`: paper-style PNG plots and report.md of one or more results directories, drawn by
/// scripts/report.py (python3-matplotlib) which this command finds and runs (docs/report.md).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace adas::cli {

/// The options of `adas-cosim report`, forwarded to report.py.
struct report_args {
    std::vector<std::string> dirs;   ///< results directories (adas-cosim run --out); several are overlaid
    std::string out;                 ///< output directory (default: report.py's)
    std::vector<std::string> labels; ///< one legend label per directory (default: the directory names)
    std::optional<double> task_start; ///< task timeline start [s]
    std::optional<double> task_span;  ///< task timeline length [ms]
    std::optional<double> task_zoom;  ///< zoom window on one job [µs]
};

/// Registers the `report` subcommand on `app`, filling `a`; returns the subcommand.
CLI::App* add_report_command(CLI::App& app, report_args& a);

/// A script of scripts/ (report.py, drive_metrics.py): next to the binary (<bin>/../share/adas-cosim/, where the
/// build links it), else in the source tree this binary was built from; throws adas::error naming both places when
/// neither has it.
std::filesystem::path find_script(const std::string& name);
inline std::filesystem::path find_report_script() { return find_script("report.py"); }

/// Debian's interpreter, which has python3-matplotlib (scripts/setup.sh), not whatever python3 is first on PATH.
inline constexpr const char* python_interpreter = "/usr/bin/python3";

/// Runs /usr/bin/python3 report.py with the options; returns its exit code (128 + signal when it was killed).
int report_command(const report_args& a);

} // namespace adas::cli
