#include "adas/vehicle/road_network.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/core/line_index.h"

namespace adas::vehicle {

namespace {

/// A lane's centre line: the plan (x, y) and each point's z.
struct shape_points {
    std::vector<vec2> xy;
    std::vector<double> z;
};

/// SUMO writes shapes as "x,y[,z] x,y[,z] ..." (z left out where it is 0, even within one shape).
shape_points parse_shape(const std::string& text, const std::string& where)
{
    shape_points pts;
    std::istringstream in(text);
    std::string item;
    while (in >> item) {
        const auto c1 = item.find(',');
        if (c1 == std::string::npos) throw adas::error(where + ": shape point '" + item + "' is not x,y (fix the net or rebuild it with netconvert)");
        try {
            std::size_t used = 0;
            const double x = std::stod(item.substr(0, c1), &used);
            const std::string rest = item.substr(c1 + 1);
            const double y = std::stod(rest, &used);
            double z = 0;
            if (used < rest.size()) {
                if (rest[used] != ',') throw std::invalid_argument("not x,y,z");
                z = std::stod(rest.substr(used + 1));
            }
            if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) throw std::invalid_argument("not finite");
            vec2 p(x, y);
            if (pts.xy.empty() || (p - pts.xy.back()).norm() > 1e-6) { // drop repeated points
                pts.xy.push_back(p);
                pts.z.push_back(z);
            }
        } catch (const std::exception&) {
            throw adas::error(where + ": shape point '" + item + "' is not x,y[,z] (fix the net or rebuild it with netconvert)");
        }
    }
    return pts;
}

bool has_word(const std::string& list, const std::string& word)
{
    std::istringstream in(list);
    std::string w;
    while (in >> w)
        if (w == word) return true;
    return false;
}

/// SUMO permissions: `allow` lists the classes let in, `disallow` the ones kept out; "all" means every class.
bool lane_allows(const pugi::xml_node& lane, const std::string& vclass)
{
    if (auto a = lane.attribute("allow")) {
        const std::string v = a.value();
        return has_word(v, vclass) || has_word(v, "all");
    }
    if (auto d = lane.attribute("disallow")) {
        const std::string v = d.value();
        return !(has_word(v, vclass) || has_word(v, "all"));
    }
    return true;
}

} // namespace

std::vector<route_leg> check_route(const road_network& net, const std::vector<std::string>& edges)
{
    const std::string name = net.file().string();
    if (edges.empty()) throw adas::error(name + ": the route has no edges (give at least one edge id)");
    std::vector<route_leg> legs;
    for (const auto& id : edges) {
        const net_edge* e = net.find_edge(id);
        if (!e || e->internal)
            throw adas::error(name + ": the route's edge '" + id + "' is not an edge of the network (edge ids are "
                              "the <edge id> of the .net.xml; check for a typo or a net built from other sources)");
        const bool usable = std::any_of(e->lanes.begin(), e->lanes.end(), [&](std::size_t li) { return net.lanes()[li].drivable; });
        if (!usable)
            throw adas::error(name + ": the route's edge '" + id + "' has no lane the ego's vehicle class may use "
                              "(its lanes' allow/disallow exclude it; choose another route)");
        legs.push_back({net.edge_index(*e), 0});
    }
    for (std::size_t i = 0; i + 1 < legs.size(); ++i) {
        const net_edge& a = net.edges()[legs[i].edge];
        const net_edge& b = net.edges()[legs[i + 1].edge];
        const auto cons = net.connections_between(a, b);
        if (cons.empty()) {
            std::set<std::string> next;
            for (std::size_t li : a.lanes)
                if (net.lanes()[li].drivable)
                    for (std::size_t ci : net.lanes()[li].links) {
                        const net_lane& to = net.lanes()[net.connections()[ci].to_lane];
                        if (to.drivable) next.insert(net.edges()[to.edge].id);
                    }
            std::string list;
            for (const auto& n : next) list += (list.empty() ? "" : ", ") + n;
            throw adas::error(name + ": the route goes from edge '" + a.id + "' to '" + b.id + "' (edges " +
                              std::to_string(i + 1) + " and " + std::to_string(i + 2) + "), but no lane the ego may "
                              "use connects them (from '" + a.id + "' it can go to: " + (list.empty() ? "nowhere" : list) +
                              "; let SUMO's router compute the route: --ego-route FROM,TO)");
        }
        legs[i].dir = cons.front()->dir;
    }
    return legs;
}

int route_turns(const std::vector<route_leg>& legs)
{
    return static_cast<int>(std::count_if(legs.begin(), legs.end(), [](const route_leg& l) { return l.dir != 0 && l.dir != 's'; }));
}

double route_length(const road_network& net, const std::vector<route_leg>& legs)
{
    double len = 0;
    for (std::size_t i = 0; i < legs.size(); ++i) {
        const net_edge& e = net.edges()[legs[i].edge];
        for (std::size_t li : e.lanes)
            if (net.lanes()[li].drivable) {
                len += net.lanes()[li].length_m;
                break;
            }
        if (i + 1 < legs.size()) {
            const auto cons = net.connections_between(e, net.edges()[legs[i + 1].edge]);
            if (!cons.empty())
                for (std::size_t v : cons.front()->via) len += net.lanes()[v].length_m;
        }
    }
    return len;
}

double polyline_length(const std::vector<vec2>& points)
{
    double len = 0;
    for (std::size_t i = 1; i < points.size(); ++i) len += (points[i] - points[i - 1]).norm();
    return len;
}

std::vector<vec2> offset_polyline(const std::vector<vec2>& p, double offset_m)
{
    std::vector<vec2> out;
    if (p.size() < 2) return out;
    auto left_normal = [&](std::size_t i) { // of segment i → i+1
        const vec2 d = (p[i + 1] - p[i]).normalized();
        return vec2(-d.y(), d.x());
    };
    out.reserve(p.size());
    out.push_back(p.front() + offset_m * left_normal(0));
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        const vec2 n1 = left_normal(i - 1), n2 = left_normal(i);
        vec2 m = n1 + n2;
        const double mn = m.norm();
        if (mn < 1e-9) { // the line turns back on itself
            out.push_back(p[i] + offset_m * n1);
            continue;
        }
        m /= mn;
        const double cos_half = std::max(m.dot(n1), 0.25); // miter length at most 4× the offset
        out.push_back(p[i] + (offset_m / cos_half) * m);
    }
    out.push_back(p.back() + offset_m * left_normal(p.size() - 2));
    return out;
}

road_network road_network::load(const std::filesystem::path& file, const std::string& vclass)
{
    const std::string name = file.string();
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw adas::error(name + ": cannot open the SUMO network (check the path; the project's nets are built into "
                                 "build/sumo_nets/<net>/<net>.net.xml by netconvert)");
    std::stringstream buf;
    buf << in.rdbuf();
    const std::string text = buf.str();
    const line_index lines(text);
    pugi::xml_document doc;
    const auto parsed = doc.load_buffer(text.data(), text.size());
    if (!parsed)
        throw adas::error(at_location(name, lines.line_of(parsed.offset),
                                      std::string("not well-formed XML: ") + parsed.description() +
                                          " (rebuild the net with netconvert)"));
    const auto root = doc.child("net");
    if (!root) throw adas::error(name + ": no <net> root element (is this a SUMO .net.xml? plain node/edge files must go through netconvert first)");

    road_network net;
    net.file_ = file;
    for (const auto& e : root.children("edge")) {
        const std::string function = e.attribute("function").value();
        if (function == "walkingarea" || function == "crossing" || function == "connector") continue;
        net_edge edge;
        edge.id = e.attribute("id").value();
        edge.from = e.attribute("from").value();
        edge.to = e.attribute("to").value();
        edge.internal = function == "internal";
        const std::size_t edge_idx = net.edges_.size();
        std::vector<std::pair<int, std::size_t>> by_index;
        for (const auto& l : e.children("lane")) {
            const std::string where = at_location(name, lines.line_of(l.offset_debug()), "lane '" + std::string(l.attribute("id").value()) + "'");
            net_lane lane;
            lane.id = l.attribute("id").value();
            lane.edge = edge_idx;
            lane.index = l.attribute("index").as_int(static_cast<int>(by_index.size()));
            lane.width_m = l.attribute("width").as_double(3.2);
            if (!(lane.width_m > 0)) throw adas::error(where + ": width " + l.attribute("width").value() + " is not positive (fix the net)");
            if (!l.attribute("shape")) throw adas::error(where + ": has no shape (rebuild the net with netconvert)");
            auto points = parse_shape(l.attribute("shape").value(), where);
            lane.shape = std::move(points.xy);
            lane.elevation = std::move(points.z);
            if (lane.shape.size() < 2) {
                if (edge.internal) continue; // zero-length internal lanes exist at some junctions
                throw adas::error(where + ": shape has fewer than two distinct points (fix the net)");
            }
            lane.drivable = lane_allows(l, vclass);
            lane.speed_mps = l.attribute("speed").as_double(13.89);
            lane.length_m = polyline_length(lane.shape);
            for (double z : lane.elevation) net.has_elevation_ |= z != 0;
            by_index.emplace_back(lane.index, net.lanes_.size());
            net.lanes_.push_back(std::move(lane));
        }
        std::sort(by_index.begin(), by_index.end());
        for (const auto& [i, li] : by_index) edge.lanes.push_back(li);
        net.edge_index_[edge.id] = edge_idx;
        net.edges_.push_back(std::move(edge));
    }
    if (net.lanes_.empty()) throw adas::error(name + ": the network has no lanes (check the netconvert input)");
    net.read_connections(root);
    return net;
}

void road_network::read_connections(const pugi::xml_node& root)
{
    std::map<std::string, std::size_t> lane_by_id;
    for (std::size_t i = 0; i < lanes_.size(); ++i) lane_by_id.emplace(lanes_[i].id, i);
    auto find_lane = [&](const std::string& id) -> std::optional<std::size_t> {
        const auto it = lane_by_id.find(id);
        if (it == lane_by_id.end()) return std::nullopt;
        return it->second;
    };
    auto lane_of = [&](const pugi::xml_node& c, const char* edge_attr, const char* lane_attr) {
        return find_lane(std::string(c.attribute(edge_attr).value()) + "_" + c.attribute(lane_attr).value());
    };
    // An internal lane that a junction splits (a left turn waiting inside it) goes on through a second internal
    // lane: <connection from=":J_4" fromLane="0" via=":J_12_0" .../>.
    std::map<std::size_t, std::size_t> internal_next;
    std::vector<pugi::xml_node> normal;
    for (const auto& c : root.children("connection")) {
        const std::string from = c.attribute("from").value();
        if (from.empty()) continue;
        if (from.front() == ':') {
            const auto a = lane_of(c, "from", "fromLane");
            const auto b = c.attribute("via") ? find_lane(c.attribute("via").value()) : std::nullopt;
            if (a && b) internal_next[*a] = *b;
        } else {
            normal.push_back(c);
        }
    }
    for (const auto& c : normal) {
        const auto from = lane_of(c, "from", "fromLane");
        const auto to = lane_of(c, "to", "toLane");
        if (!from || !to || edges_[lanes_[*to].edge].internal) continue; // walking areas, crossings, left-out lanes
        net_connection con;
        con.from_lane = *from;
        con.to_lane = *to;
        const std::string dir = c.attribute("dir").value(), state = c.attribute("state").value();
        con.dir = dir.empty() ? 's' : dir.front();
        con.state = state.empty() ? 'M' : state.front();
        if (c.attribute("via")) {
            auto v = find_lane(c.attribute("via").value());
            for (int guard = 0; v && guard < 8; ++guard) { // at most a few internal lanes per junction
                con.via.push_back(*v);
                const auto it = internal_next.find(*v);
                v = it == internal_next.end() ? std::nullopt : std::optional<std::size_t>(it->second);
            }
        }
        lanes_[con.from_lane].links.push_back(connections_.size());
        connections_.push_back(std::move(con));
    }
}

std::vector<const net_connection*> road_network::connections_between(const net_edge& from, const net_edge& to) const
{
    std::vector<const net_connection*> out;
    const std::size_t to_index = edge_index(to);
    for (std::size_t li : from.lanes) {
        if (!lanes_[li].drivable) continue;
        for (std::size_t ci : lanes_[li].links) {
            const net_connection& c = connections_[ci];
            if (lanes_[c.to_lane].edge == to_index && lanes_[c.to_lane].drivable) out.push_back(&c);
        }
    }
    return out;
}

bool road_network::connected(const net_edge& from, const net_edge& to) const
{
    return !connections_between(from, to).empty();
}

const net_edge* road_network::find_edge(const std::string& id) const
{
    const auto it = edge_index_.find(id);
    return it == edge_index_.end() ? nullptr : &edges_[it->second];
}

const net_lane& road_network::lane(const std::string& edge_id, int index) const
{
    const net_edge* e = find_edge(edge_id);
    if (!e) {
        std::string some;
        int n = 0;
        for (const auto& ed : edges_) {
            if (ed.internal) continue;
            if (n++ == 8) {
                some += ", ...";
                break;
            }
            some += (some.empty() ? "" : ", ") + ed.id;
        }
        throw adas::error(file_.string() + ": no edge '" + edge_id + "' (set start_edge to one of: " + some + ")");
    }
    for (std::size_t li : e->lanes)
        if (lanes_[li].index == index) return lanes_[li];
    throw adas::error(file_.string() + ": edge '" + edge_id + "' has no lane " + std::to_string(index) +
                      " (it has lanes 0.." + std::to_string(static_cast<int>(e->lanes.size()) - 1) + ")");
}

pose2 road_network::lane_pose(const net_lane& lane, double pos_m) const
{
    if (!(pos_m >= 0) || pos_m > lane.length_m + 1e-9)
        throw adas::error(file_.string() + ": position " + std::to_string(pos_m) + " m is outside lane '" + lane.id +
                          "' (0 .. " + std::to_string(lane.length_m) + " m; set start_pos within it)");
    double left = pos_m;
    for (std::size_t i = 1; i < lane.shape.size(); ++i) {
        const vec2 d = lane.shape[i] - lane.shape[i - 1];
        const double len = d.norm();
        if (left <= len || i + 1 == lane.shape.size()) {
            const double t = std::min(left, len) / len;
            const vec2 p = lane.shape[i - 1] + d * t;
            const double z = lane.elevation[i - 1] + (lane.elevation[i] - lane.elevation[i - 1]) * t;
            return {p.x(), p.y(), std::atan2(d.y(), d.x()), z};
        }
        left -= len;
    }
    return {lane.shape.back().x(), lane.shape.back().y(), 0, lane.elevation.back()};
}

} // namespace adas::vehicle
