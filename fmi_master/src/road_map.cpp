#include "adas/live/road_map.h"

#include <pugixml.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>
#include <vector>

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

/// A lane's last two shape points and its width: where its stop line is.
struct lane_end {
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0, w = 3.2;
};

double centimetres(double v) { return std::round(v * 100) / 100; }

/// The traffic-light signals: one per `<connection tl=… linkIndex=…>`, on the stop line at the end of its incoming
/// lane; a lane with n signalled links has them side by side across its width, in linkIndex order.
nlohmann::json signal_array(const pugi::xml_node& net, const std::unordered_map<std::string, lane_end>& ends)
{
    struct link {
        std::string tl;
        int index;
        std::string dir;
    };
    std::map<std::string, std::vector<link>> by_lane;
    for (const auto c : net.children("connection")) {
        if (!c.attribute("tl") || !c.attribute("linkIndex")) continue;
        const std::string lane = std::string(c.attribute("from").as_string()) + "_" + c.attribute("fromLane").as_string();
        by_lane[lane].push_back({c.attribute("tl").as_string(), c.attribute("linkIndex").as_int(), c.attribute("dir").as_string()});
    }
    nlohmann::json out = nlohmann::json::array();
    for (auto& [lane, links] : by_lane) {
        const auto e = ends.find(lane);
        if (e == ends.end()) continue;
        std::sort(links.begin(), links.end(), [](const link& a, const link& b) { return a.index < b.index; });
        const lane_end& l = e->second;
        const double heading = std::atan2(l.y1 - l.y0, l.x1 - l.x0);
        const double n = static_cast<double>(links.size());
        for (std::size_t k = 0; k < links.size(); ++k) {
            // Across the lane, from its right edge (seen in driving direction) to its left.
            const double off = ((static_cast<double>(k) + 0.5) / n - 0.5) * l.w;
            out.push_back({{"tl", links[k].tl},
                           {"i", links[k].index},
                           {"dir", links[k].dir},
                           {"x", centimetres(l.x1 - std::sin(heading) * off)},
                           {"y", centimetres(l.y1 + std::cos(heading) * off)},
                           {"a", std::round(heading * 1000) / 1000},
                           {"len", centimetres(l.w / n)}});
        }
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
    std::unordered_map<std::string, lane_end> ends;
    for (const auto edge : net.children("edge")) {
        if (std::string_view(edge.attribute("function").as_string()) == "internal") continue;
        for (const auto lane : edge.children("lane")) {
            auto shape = shape_array(lane.attribute("shape").as_string(), bounds);
            const double w = lane.attribute("width").as_double(3.2);
            if (const std::size_t n = shape.size(); n >= 4)
                ends[lane.attribute("id").as_string()] = {shape[n - 4].get<double>(), shape[n - 3].get<double>(),
                                                          shape[n - 2].get<double>(), shape[n - 1].get<double>(), w};
            lanes.push_back({{"id", lane.attribute("id").as_string()},
                             {"edge", edge.attribute("id").as_string()},
                             {"w", w},
                             {"s", std::move(shape)}});
        }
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
                          {"junctions", std::move(junctions)},
                          {"signals", signal_array(net, ends)}};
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
