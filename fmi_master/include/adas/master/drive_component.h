#pragma once
/// `adas-cosim run --replay / --record-drive`: finds the driver component of a system, the one whose FMU has the
/// String parameters `mode` and `drive_log` (docs/driver.md, docs/master.md).
#include <filesystem>
#include <string>
#include <vector>

#include "adas/ssp/system_structure.h"

namespace adas::master {

/// The names of the components whose FMUs declare String parameters `mode` and `drive_log`, in .ssd order.
std::vector<std::string> drive_components(const ssp::system_structure& system);

/// The name of the component whose FMU declares String parameters `mode` and `drive_log` (driver.fmu). Throws
/// adas::error naming the .ssd when there is none or more than one.
std::string find_drive_component(const ssp::system_structure& system);

/// The start values (`component.variable=value`) that make that component replay `log` (`record` false) or
/// record into it (`record` true, with the scenario name from the system). `log` is made absolute.
std::vector<std::string> drive_parameters(const ssp::system_structure& system, const std::filesystem::path& log, bool record);

/// What `adas-cosim run` records without --replay / --record-drive: drive_parameters(system, log, true) when the
/// system has exactly one driver component that its .ssd leaves in mode `model` (or unset) without a drive_log and
/// that no `params` (the --param values, `component.variable=value`) mention by mode or drive_log; else nothing.
std::vector<std::string> default_drive_recording(const ssp::system_structure& system,
                                                 const std::vector<std::string>& params,
                                                 const std::filesystem::path& log);

} // namespace adas::master
