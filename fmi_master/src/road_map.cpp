#include "adas/live/road_map.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "adas/core/error.h"

namespace fs = std::filesystem;

namespace adas::live {

namespace {

/// "x,y x,y ..." to a flat array, coordinates rounded to centimetres (the page needs no more).
nlohmann::json shape_array(const char* text, double bounds[4])
{
    nlohmann::json out = nlohmann::json::array();
    std::istringstream in(text);
    for (std::string pt; in >> pt;) {
        double x = 0, y = 0;
        if (std::sscanf(pt.c_str(), "%lf,%lf", &x, &y) != 2) continue;
        x = std::round(x * 100) / 100;
        y = std::round(y * 100) / 100;
        bounds[0] = std::min(bounds[0], x);
        bounds[1] = std::min(bounds[1], y);
        bounds[2] = std::max(bounds[2], x);
        bounds[3] = std::max(bounds[3], y);
        out.push_back(x);
        out.push_back(y);
    }
    return out;
}

} // namespace

std::string road_map_json(const fs::path& net_xml)
{
    pugi::xml_document doc;
    const auto parsed = doc.load_file(net_xml.c_str());
    const auto net = doc.child("net");
    if (!parsed || !net)
        throw error(net_xml.string() + ": not a readable SUMO network (" +
                    (parsed ? std::string("no <net> element") : std::string(parsed.description())) +
                    "); build the networks (ninja sumo_nets) or pass --live-net FILE");
    double bounds[4] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                        std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
    nlohmann::json lanes = nlohmann::json::array();
    for (const auto edge : net.children("edge")) {
        if (std::string_view(edge.attribute("function").as_string()) == "internal") continue;
        for (const auto lane : edge.children("lane"))
            lanes.push_back({{"id", lane.attribute("id").as_string()},
                             {"edge", edge.attribute("id").as_string()},
                             {"w", lane.attribute("width").as_double(3.2)},
                             {"s", shape_array(lane.attribute("shape").as_string(), bounds)}});
    }
    nlohmann::json junctions = nlohmann::json::array();
    for (const auto j : net.children("junction")) {
        const std::string_view type = j.attribute("type").as_string();
        if (type == "internal" || !j.attribute("shape")) continue;
        junctions.push_back({{"id", j.attribute("id").as_string()},
                             {"tls", type.starts_with("traffic_light")},
                             {"s", shape_array(j.attribute("shape").as_string(), bounds)}});
    }
    if (lanes.empty()) throw error(net_xml.string() + ": the SUMO network has no lanes");
    nlohmann::json out = {{"file", net_xml.string()},
                          {"bounds", {bounds[0], bounds[1], bounds[2], bounds[3]}},
                          {"lanes", std::move(lanes)},
                          {"junctions", std::move(junctions)}};
    return out.dump();
}

fs::path find_road_network(const ssp::system_structure& system, const std::vector<std::string>& overrides,
                           const fs::path& nets_dir)
{
    auto value_of = [&](const ssp::component& c, const std::string& var) -> std::optional<std::string> {
        const std::string prefix = c.name + "." + var + "=";
        for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
            if (it->starts_with(prefix)) return it->substr(prefix.size());
        for (const auto& p : c.parameters)
            if (p.name == var) return p.value;
        return std::nullopt;
    };
    for (const char* var : {"net", "sumocfg"}) {
        for (const auto& c : system.components) {
            const auto v = value_of(c, var);
            if (!v || v->empty()) continue;
            fs::path p(*v);
            if (p.is_relative() && p.has_parent_path()) p = system.file.parent_path() / p;
            const std::string s = p.string();
            if (s.ends_with(".net.xml")) return p;
            if (s.ends_with(".sumocfg")) {
                pugi::xml_document doc;
                if (!doc.load_file(p.c_str())) continue;
                const auto net_file = doc.select_node("//input/net-file");
                if (!net_file) continue;
                return p.parent_path() / net_file.node().attribute("value").as_string();
            }
            return nets_dir / *v / (*v + ".net.xml");
        }
    }
    return {};
}

} // namespace adas::live
