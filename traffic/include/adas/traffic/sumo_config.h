#pragma once
/// A SUMO configuration file (.sumocfg) as the traffic tool checks it before SUMO reads it, so that a wrong path
/// or a broken file is reported with the file, the line and what to do instead of SUMO's bare exit.
#include <filesystem>
#include <string>
#include <vector>

namespace adas::traffic {

/// The files a .sumocfg names, resolved against its directory (as SUMO does) and checked to exist.
struct sumo_config {
    std::filesystem::path file;                          ///< the .sumocfg itself, absolute
    std::filesystem::path net_file;                      ///< input net-file
    std::vector<std::filesystem::path> route_files;      ///< input route-files
    std::vector<std::filesystem::path> additional_files; ///< input additional-files
};

/// Reads and checks `file`: well-formed XML, root <configuration> (or <sumoConfiguration>), exactly one net-file,
/// and every named net, route and additional file present. Option names may be SUMO's synonyms (net, n, routes, r,
/// additional, a). Throws adas::error as "<file>:<line>: <what> (<what to do>)".
sumo_config read_sumo_config(const std::filesystem::path& file);

/// Resolves the traffic tool's `sumocfg` parameter. A bare name without '/' and without ".sumocfg" ("city",
/// "country") is a built-in network: the first of <dir>/<name>/<name>.sumocfg and <dir>/<name>.sumocfg that exists
/// in `search_dirs`. Anything else is a path, relative to the working directory. Throws adas::error naming what was
/// tried when nothing is found.
std::filesystem::path resolve_sumocfg(const std::string& name_or_path,
                                      const std::vector<std::filesystem::path>& search_dirs);

} // namespace adas::traffic
