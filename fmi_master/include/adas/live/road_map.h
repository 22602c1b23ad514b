#pragma once
/// The road network the live view draws: lanes and junctions of a SUMO .net.xml, as JSON for the page.
#include <filesystem>
#include <string>

#include "adas/ssp/system_structure.h"

namespace adas::live {

/// Reads a SUMO network and returns {"file", "bounds": [xmin, ymin, xmax, ymax], "lanes": [{"id", "edge", "w",
/// "s": [x0, y0, x1, y1, ...]}], "junctions": [{"id", "tls", "s": [...]}], "signals": [{"tl", "i", "dir", "x", "y",
/// "a", "len"}]} in the net's coordinates (those of vehicle.x/y). Internal lanes (inside junctions) are left out;
/// junction outlines cover them. A signal is link `i` of traffic light `tl` (the index into its state string in
/// traffic.fmu's `tls_states`), drawn as a bar of length `len` across its incoming lane's end at (x, y), the lane
/// heading `a` [rad]; the links of one lane sit side by side.
/// Throws adas::error when the file is not a readable SUMO network.
std::string road_map_json(const std::filesystem::path& net_xml);

/// The .net.xml a system drives on: a component's "net" or "sumocfg" parameter (a built-in name such as "city",
/// looked up as <nets_dir>/<name>/<name>.net.xml, a .net.xml path, or a .sumocfg whose net-file is read).
/// `overrides` are --param texts "component.variable=value", which win over the .ssd. Empty when nothing names a net.
std::filesystem::path find_road_network(const ssp::system_structure& system, const std::vector<std::string>& overrides,
                                        const std::filesystem::path& nets_dir);

} // namespace adas::live
