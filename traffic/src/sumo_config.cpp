#include "adas/traffic/sumo_config.h"

#include <fstream>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/core/line_index.h"

namespace fs = std::filesystem;

namespace adas::traffic {
namespace {

std::string trim(const std::string& s)
{
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return {};
    const auto b = s.find_last_not_of(" \t\r\n");
    return s.substr(a, b - a + 1);
}

/// SUMO separates the files of a list option by commas.
std::vector<std::string> split_list(const std::string& value)
{
    std::vector<std::string> out;
    std::stringstream in(value);
    std::string item;
    while (std::getline(in, item, ',')) {
        item = trim(item);
        if (!item.empty()) out.push_back(item);
    }
    return out;
}

} // namespace

sumo_config read_sumo_config(const fs::path& file)
{
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw adas::error("SUMO configuration '" + file.string() + "' does not exist (set the traffic tool's sumocfg "
                          "to a .sumocfg file, or to 'city' or 'country' for the built-in networks)");
    std::ifstream in(file, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const line_index lines(text);
    const std::string name = file.string();

    pugi::xml_document doc;
    const auto parsed = doc.load_buffer(text.data(), text.size(), pugi::parse_default | pugi::parse_comments);
    if (!parsed)
        throw adas::error(at_location(name, lines.line_of(parsed.offset),
                                      std::string("not well-formed XML: ") + parsed.description() +
                                          " (fix the file; XML comments may not contain '--')"));
    const auto root = doc.document_element();
    const std::string root_name = root.name();
    if (root_name != "configuration" && root_name != "sumoConfiguration")
        throw adas::error(at_location(name, lines.line_of(root.offset_debug()),
                                      "root element <" + root_name + "> is not a SUMO configuration (expected "
                                      "<configuration> with an <input> section, as `sumo --save-configuration` writes)"));

    sumo_config cfg;
    cfg.file = fs::absolute(file).lexically_normal();
    const fs::path dir = cfg.file.parent_path();
    // Options may sit in any section; SUMO matches element names against its option names and synonyms.
    static const std::set<std::string> net_names{"net-file", "net", "n"};
    static const std::set<std::string> route_names{"route-files", "routes", "r"};
    static const std::set<std::string> additional_names{"additional-files", "additional", "a"};
    int net_line = 0;
    for (const auto& section : root.children()) {
        for (const auto& option : section.children()) {
            const std::string opt = option.name();
            const bool is_net = net_names.count(opt) != 0;
            const bool is_route = route_names.count(opt) != 0;
            const bool is_additional = additional_names.count(opt) != 0;
            if (!is_net && !is_route && !is_additional) continue;
            const int line = lines.line_of(option.offset_debug());
            if (!option.attribute("value"))
                throw adas::error(at_location(name, line, "<" + opt + "> has no value attribute (write <" + opt +
                                                              " value=\"file\"/>)"));
            for (const auto& item : split_list(option.attribute("value").value())) {
                const fs::path p = (dir / item).lexically_normal();
                if (!fs::is_regular_file(p, ec)) {
                    std::string hint = is_net ? "build the networks (ninja sumo_nets) or correct the path"
                                              : "correct the path or remove it from the list";
                    throw adas::error(at_location(name, line, opt + " '" + item + "' not found (looked for " +
                                                                  p.string() + "; " + hint + ")"));
                }
                if (is_net) {
                    if (!cfg.net_file.empty())
                        throw adas::error(at_location(name, line, "a second net-file (the first is on line " +
                                                                      std::to_string(net_line) +
                                                                      "; SUMO loads exactly one network)"));
                    cfg.net_file = p;
                    net_line = line;
                } else if (is_route) {
                    cfg.route_files.push_back(p);
                } else {
                    cfg.additional_files.push_back(p);
                }
            }
        }
    }
    if (cfg.net_file.empty())
        throw adas::error(at_location(name, lines.line_of(root.offset_debug()),
                                      "no net-file (add <input><net-file value=\"NAME.net.xml\"/></input>)"));
    return cfg;
}

fs::path resolve_sumocfg(const std::string& name_or_path, const std::vector<fs::path>& search_dirs)
{
    if (name_or_path.empty())
        throw adas::error("the traffic tool's sumocfg is empty (give a .sumocfg path, or 'city' or 'country')");
    const bool bare_name = name_or_path.find('/') == std::string::npos &&
                           fs::path(name_or_path).extension() != ".sumocfg";
    if (!bare_name) return fs::path(name_or_path);
    std::string tried;
    std::error_code ec;
    for (const auto& dir : search_dirs) {
        for (const fs::path& candidate : {dir / name_or_path / (name_or_path + ".sumocfg"),
                                          dir / (name_or_path + ".sumocfg")}) {
            if (fs::is_regular_file(candidate, ec)) return candidate;
            tried += (tried.empty() ? "" : ", ") + candidate.string();
        }
    }
    throw adas::error("no built-in network '" + name_or_path + "' (tried " + (tried.empty() ? "nothing" : tried) +
                      "; use 'city' or 'country', or give the path of a .sumocfg file)");
}

} // namespace adas::traffic
