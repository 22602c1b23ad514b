// adas-cosim scenario (docs/own-network.md): a map or SUMO configuration → a runnable .ssd.
#include "scenario.h"

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/traffic/sumo_config.h"
#include "adas/vehicle/road_network.h"
#include "child_process.h"
#include "validators.h"

namespace fs = std::filesystem;
using adas::vehicle::road_network;

namespace adas::cli {
namespace {

const char* const ego_vclass = "passenger";

std::vector<std::string> split(const std::string& text, char sep)
{
    std::vector<std::string> out;
    std::stringstream in(text);
    for (std::string item; std::getline(in, item, sep);)
        if (!item.empty()) out.push_back(item);
    return out;
}

std::string join(const std::vector<std::string>& items, const std::string& sep)
{
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : sep) + i;
    return out;
}

std::string number(double v)
{
    std::ostringstream s;
    s << std::setprecision(10) << v;
    return s.str();
}

/// SUMO's tools need SUMO_HOME (netconvert's built-in type maps, the XML schemas).
std::string sumo_home()
{
    if (const char* h = std::getenv("SUMO_HOME"); h && *h) return h;
    std::error_code ec;
    if (fs::is_directory("/usr/share/sumo", ec)) {
        ::setenv("SUMO_HOME", "/usr/share/sumo", 0);
        return "/usr/share/sumo";
    }
    throw adas::error("SUMO_HOME is not set and /usr/share/sumo does not exist (install the Debian packages sumo and "
                      "sumo-tools, or set SUMO_HOME to SUMO's share folder)");
}

/// A program in PATH (then /usr/bin), or an error saying which package has it.
fs::path find_program(const std::string& name, const std::string& package)
{
    std::error_code ec;
    // Debian's interpreter first: SUMO's tools are written for it (a pyenv or venv python3 earlier in PATH may lack
    // what they import)
    if (name == "python3" && fs::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
    if (const char* path = std::getenv("PATH"))
        for (const auto& dir : split(path, ':'))
            if (fs::exists(fs::path(dir) / name, ec)) return fs::path(dir) / name;
    if (fs::exists(fs::path("/usr/bin") / name, ec)) return fs::path("/usr/bin") / name;
    throw adas::error(name + " not found in PATH (install the Debian package " + package + ")");
}

/// Runs `argv` with its output into `log`; returns the exit status (128 + signal).
int run_tool(const std::vector<std::string>& argv, const fs::path& log)
{
    const pid_t pid = spawn_process(argv, log);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) throw adas::error("waiting for " + argv[0] + ": " + std::strerror(errno));
    return exit_code_of(status);
}

std::string read_text(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The tool's own error lines (SUMO writes "Error: ..."), else its last lines.
std::string tool_errors(const fs::path& log)
{
    std::vector<std::string> errors, all;
    std::istringstream in(read_text(log));
    for (std::string line; std::getline(in, line);) {
        if (line.empty()) continue;
        all.push_back(line);
        if (line.rfind("Error", 0) == 0 || line.find("error:") != std::string::npos) errors.push_back(line);
    }
    if (errors.empty() && all.size() > 5) all.erase(all.begin(), all.end() - 5);
    return join(errors.empty() ? all : errors, "; ");
}

std::string command_line(const std::vector<std::string>& argv)
{
    std::string out;
    for (const auto& a : argv) out += (out.empty() ? "" : " ") + shell_quote(a);
    return out;
}

/// FNV-1a over the file's bytes: the import cache's key (not security).
std::string file_digest(const fs::path& p)
{
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : read_text(p)) h = (h ^ c) * 1099511628211ull;
    std::ostringstream s;
    s << std::hex << std::setw(16) << std::setfill('0') << h;
    return s.str();
}

void require_file(const std::string& option, const std::string& file)
{
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
        throw adas::error(option + " " + file + ": no such file (give the path of the " +
                          (option == "--osm" ? "OpenStreetMap .osm" : option == "--opendrive" ? "OpenDRIVE .xodr" :
                           option == "--sumocfg" ? "SUMO .sumocfg" : "SUMO network .net.xml") + " file)");
}

/// `path` as the .ssd in `dir` names it: relative when it can be.
std::string relative_to(const fs::path& path, const fs::path& dir)
{
    const fs::path abs = fs::absolute(path).lexically_normal();
    const fs::path rel = abs.lexically_relative(fs::absolute(dir).lexically_normal());
    return rel.empty() ? abs.string() : rel.string();
}

/// netconvert of an .osm or .xodr into `net`, skipped when `net` was made from the same input with the same command
/// (`<net>.import.json` records both).
void import_map(const std::string& kind, const fs::path& input, const fs::path& net, std::vector<std::string>& log)
{
    std::vector<std::string> argv{find_program("netconvert", "sumo").string()};
    if (kind == "osm") {
        // the options the vehicle model needs: junctions joined and their internal lanes (no turnarounds), ramps
        // and traffic lights guessed, only roads for cars; coordinates relative to the map (SUMO's default)
        for (const char* a : {"--osm-files"}) argv.emplace_back(a);
        argv.push_back(fs::absolute(input).string());
        for (const char* a : {"--geometry.remove", "--ramps.guess", "--junctions.join", "--tls.guess-signals",
                              "--tls.discard-simple", "--tls.join", "--roundabouts.guess", "--remove-edges.isolated",
                              "--keep-edges.by-vclass", "passenger", "--no-turnarounds", "true"})
            argv.emplace_back(a);
    } else {
        argv.emplace_back("--opendrive-files");
        argv.push_back(fs::absolute(input).string());
        for (const char* a : {"--offset.disable-normalization", "true", "--no-turnarounds", "true",
                              "--junctions.corner-detail", "5", "--opendrive.import-all-lanes", "false"})
            argv.emplace_back(a);
    }
    argv.emplace_back("--output-file");
    argv.push_back(fs::absolute(net).string());
    const fs::path record = fs::path(net.string() + ".import.json");
    const std::string digest = file_digest(input);
    std::error_code ec;
    if (fs::is_regular_file(net, ec) && fs::is_regular_file(record, ec)) {
        try {
            const auto j = nlohmann::json::parse(read_text(record));
            if (j.value("input_digest", "") == digest && j.value("command", nlohmann::json::array()) == nlohmann::json(argv)) {
                log.push_back("network: " + net.string() + " (imported before from the same " + input.string() +
                              "; delete it to import again)");
                return;
            }
        } catch (const std::exception&) {
            // a damaged record: import again
        }
    }
    sumo_home();
    const fs::path out_log = fs::path(net.string() + ".netconvert.log");
    const int rc = run_tool(argv, out_log);
    if (rc != 0)
        throw adas::error(input.string() + ": netconvert could not import it (exit " + std::to_string(rc) + "): " +
                          tool_errors(out_log) + " (its whole output: " + out_log.string() +
                          "; fix the map, or import it yourself and give the .net.xml with --net)");
    nlohmann::json j{{"input", fs::absolute(input).string()}, {"input_digest", digest}, {"command", argv}};
    std::ofstream(record) << j.dump(2) << "\n";
    log.push_back("network: " + net.string() + " imported by `" + command_line(argv) + "` (output in " +
                  out_log.string() + ")");
}

/// Random background trips for a map without demand: SUMO's randomTrips.py, validated by duarouter.
void random_trips(const fs::path& net, const fs::path& trips, double per_hour, int seed, double end_s,
                  std::vector<std::string>& log)
{
    const std::string home = sumo_home();
    const fs::path script = fs::path(home) / "tools" / "randomTrips.py";
    std::error_code ec;
    if (!fs::is_regular_file(script, ec))
        throw adas::error(script.string() + " not found (install the Debian package sumo-tools, or give the map's own "
                          "demand with --routes, or no background traffic with --random-traffic 0)");
    const std::vector<std::string> argv{find_program("python3", "python3").string(), script.string(),
                                        "-n", fs::absolute(net).string(), "-o", fs::absolute(trips).string(),
                                        "--seed", std::to_string(seed), "--begin", "0", "--end", number(end_s),
                                        "--period", number(3600.0 / per_hour), "--fringe-factor", "10",
                                        "--vehicle-class", "passenger", "--validate", "--prefix", "bg",
                                        // --validate routes the trips with duarouter into this file (by default
                                        // routes.rou.xml in the working directory)
                                        "--route-file", fs::absolute(trips).string() + ".rou.xml",
                                        "--trip-attributes", "departLane=\"best\" departSpeed=\"max\""};
    const fs::path out_log = fs::path(trips.string() + ".log");
    const int rc = run_tool(argv, out_log);
    if (rc != 0)
        throw adas::error("randomTrips.py could not make background traffic on " + net.string() + " (exit " +
                          std::to_string(rc) + "): " + tool_errors(out_log) + " (its output: " + out_log.string() +
                          "; or run without background traffic: --random-traffic 0)");
    log.push_back("background traffic: " + number(per_hour) + " random trips per hour by `" + command_line(argv) + "`");
}

/// A .sumocfg next to `dir` naming the net and demand files (relative to it).
void write_sumocfg(const fs::path& cfg, const fs::path& net, const std::vector<fs::path>& routes,
                   const std::vector<fs::path>& additional)
{
    const fs::path dir = cfg.parent_path();
    auto list = [&](const std::vector<fs::path>& files) {
        std::vector<std::string> names;
        for (const auto& f : files) names.push_back(relative_to(f, dir));
        return join(names, ",");
    };
    std::ofstream out(cfg);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<!-- written by adas-cosim scenario -->\n<configuration>\n"
        << "    <input>\n        <net-file value=\"" << relative_to(net, dir) << "\"/>\n";
    if (!routes.empty()) out << "        <route-files value=\"" << list(routes) << "\"/>\n";
    if (!additional.empty()) out << "        <additional-files value=\"" << list(additional) << "\"/>\n";
    out << "    </input>\n</configuration>\n";
    if (!out) throw adas::error(cfg.string() + ": cannot be written");
}

/// SUMO's router (duarouter) from `from` to `to` for a passenger car.
std::vector<std::string> sumo_route(const fs::path& net, const std::string& from, const std::string& to,
                                    const fs::path& work, int seed)
{
    const fs::path trips = work / "ego.trips.xml", routes = work / "ego.rou.xml", log = work / "ego.duarouter.log";
    {
        std::ofstream t(trips);
        t << "<routes>\n    <trip id=\"ego\" depart=\"0\" from=\"" << from << "\" to=\"" << to << "\"/>\n</routes>\n";
    }
    sumo_home();
    const std::vector<std::string> argv{find_program("duarouter", "sumo").string(), "--net-file", fs::absolute(net).string(),
                                        "--route-files", trips.string(), "--output-file", routes.string(), "--seed",
                                        std::to_string(seed), "--no-step-log", "true", "--ignore-errors", "false"};
    const int rc = run_tool(argv, log);
    pugi::xml_document doc;
    const auto route = doc.load_file(routes.c_str()) ? doc.child("routes").child("vehicle").child("route") : pugi::xml_node();
    if (rc != 0 || !route)
        throw adas::error("--ego-route " + from + "," + to + ": SUMO's router found no route on " + net.string() + ": " +
                          tool_errors(log) + " (choose edges that are connected for a passenger car, or give the whole "
                          "route as EDGE,EDGE,...)");
    return split(route.attribute("edges").value(), ' ');
}

struct route_choice {
    std::vector<std::string> edges;
    double length = 0;
    int turns = 0;
};

/// A turn tighter than a car can drive: the junction's internal lanes turn by more than their length allows at a
/// radius of min_turn_radius (the car preset's front axle needs 2.65 m / sin 0.6 rad = 4.7 m at full lock).
/// Random and OSM junctions have such corners (a 9.5 m right turn through 110°); --ego-route auto avoids them, a
/// route given by the user is driven as well as it goes.
bool too_tight(const road_network& net, const adas::vehicle::net_connection& c)
{
    constexpr double min_turn_radius = 6.0;
    if (c.via.empty()) return false;
    const auto& first = net.lanes()[c.via.front()].shape;
    const auto& last = net.lanes()[c.via.back()].shape;
    const auto a = first[1] - first[0], b = last[last.size() - 1] - last[last.size() - 2];
    const double turn = std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)));
    double length = 0;
    for (std::size_t v : c.via) length += net.lanes()[v].length_m;
    return turn > 0.3 && length / turn < min_turn_radius;
}

/// The road graph a passenger car may use, built once for every start of --ego-route auto: per edge its length and
/// speed (first drivable lane) and where it leads (edge, direction, internal lanes' length; first connection each),
/// turnarounds and turns tighter than a car can drive left out.
struct road_graph {
    struct arc {
        std::size_t to;
        char dir;
        double via_m;
    };
    std::vector<double> length_m, speed_mps;
    std::vector<std::vector<arc>> next;

    explicit road_graph(const road_network& net)
    {
        const auto& edges = net.edges();
        const auto& lanes = net.lanes();
        length_m.assign(edges.size(), 0.0);
        speed_mps.assign(edges.size(), 1.0);
        next.resize(edges.size());
        for (std::size_t e = 0; e < edges.size(); ++e) {
            for (std::size_t li : edges[e].lanes)
                if (lanes[li].drivable) {
                    length_m[e] = lanes[li].length_m;
                    speed_mps[e] = std::max(lanes[li].speed_mps, 1.0);
                    break;
                }
            std::map<std::size_t, arc> first; // by target edge: the first connection
            for (std::size_t li : edges[e].lanes) {
                if (!lanes[li].drivable) continue;
                for (std::size_t ci : lanes[li].links) {
                    const auto& c = net.connections()[ci];
                    if (!lanes[c.to_lane].drivable || c.dir == 't' || too_tight(net, c)) continue;
                    double via = 0;
                    for (std::size_t v : c.via) via += lanes[v].length_m;
                    first.emplace(lanes[c.to_lane].edge, arc{lanes[c.to_lane].edge, c.dir, via});
                }
            }
            for (const auto& [to, a] : first) next[e].push_back(a);
        }
    }
};

/// Routes by travel time from `start` to every edge (Dijkstra over `graph`), with their length and junction turns:
/// the candidates of --ego-route auto.
std::vector<route_choice> routes_from(const road_network& net, const road_graph& graph, std::size_t start)
{
    const auto& edges = net.edges();
    const std::size_t n = edges.size();
    std::vector<double> time(n, INFINITY), length(n, 0);
    std::vector<int> turns(n, 0);
    std::vector<std::size_t> pred(n, n);
    using item = std::pair<double, std::size_t>;
    std::priority_queue<item, std::vector<item>, std::greater<>> queue;
    time[start] = 0;
    length[start] = graph.length_m[start];
    queue.push({0, start});
    while (!queue.empty()) {
        const auto [t, e] = queue.top();
        queue.pop();
        if (t > time[e]) continue;
        for (const auto& a : graph.next[e]) {
            const double nt = t + (graph.length_m[a.to] + a.via_m) / graph.speed_mps[a.to];
            if (nt < time[a.to]) {
                time[a.to] = nt;
                length[a.to] = length[e] + a.via_m + graph.length_m[a.to];
                turns[a.to] = turns[e] + (a.dir != 's' ? 1 : 0);
                pred[a.to] = e;
                queue.push({nt, a.to});
            }
        }
    }
    std::vector<route_choice> out;
    for (std::size_t e = 0; e < n; ++e) {
        if (e == start || !std::isfinite(time[e])) continue;
        route_choice r;
        r.length = length[e];
        r.turns = turns[e];
        for (std::size_t k = e; k != n; k = pred[k]) r.edges.push_back(edges[k].id);
        std::reverse(r.edges.begin(), r.edges.end());
        out.push_back(std::move(r));
    }
    return out;
}

/// --ego-route auto: a route of at least min_length with at least min_turns, as SUMO's router drives it between the
/// ends that a search by travel time proposes (the shortest such, from start edges in an order drawn from the seed).
route_choice choose_route(const road_network& net, const scenario_args& a, const fs::path& work)
{
    std::vector<std::size_t> starts;
    for (std::size_t e = 0; e < net.edges().size(); ++e) {
        const auto& edge = net.edges()[e];
        if (edge.internal) continue;
        for (std::size_t li : edge.lanes)
            if (net.lanes()[li].drivable && net.lanes()[li].length_m >= 30) {
                starts.push_back(e);
                break;
            }
    }
    std::mt19937_64 rng(static_cast<std::uint64_t>(a.seed));
    std::shuffle(starts.begin(), starts.end(), rng);
    const road_graph graph(net);
    route_choice longest;
    int routed = 0;
    for (std::size_t s : starts) {
        auto candidates = routes_from(net, graph, s);
        std::sort(candidates.begin(), candidates.end(), [](const route_choice& x, const route_choice& y) {
            return x.length != y.length ? x.length < y.length : x.edges < y.edges;
        });
        if (!candidates.empty() && candidates.back().length > longest.length) longest = candidates.back();
        const auto fits = std::find_if(candidates.begin(), candidates.end(), [&](const route_choice& c) {
            return c.length >= a.min_route_length && c.turns >= a.min_turns;
        });
        if (fits == candidates.end()) continue;
        // SUMO's router between the same ends: the route the traffic and the driver get
        route_choice r;
        r.edges = sumo_route(net.file(), fits->edges.front(), fits->edges.back(), work, a.seed);
        const auto legs = adas::vehicle::check_route(net, r.edges);
        r.length = adas::vehicle::route_length(net, legs);
        r.turns = adas::vehicle::route_turns(legs);
        const bool drivable = std::none_of(legs.begin(), legs.end() - 1, [&](const adas::vehicle::route_leg& leg) {
            const auto cons = net.connections_between(net.edges()[leg.edge], net.edges()[(&leg + 1)->edge]);
            return std::all_of(cons.begin(), cons.end(), [&](const auto* c) { return too_tight(net, *c); });
        });
        if (drivable && r.length >= a.min_route_length && r.turns >= a.min_turns) return r;
        if (++routed >= 20) break; // SUMO's router keeps choosing other ways: give up with the message below
    }
    throw adas::error(net.file().string() + ": no route of at least " + number(a.min_route_length) + " m with " +
                      std::to_string(a.min_turns) + " junction turns for a passenger car (the longest found: " +
                      number(std::round(longest.length)) + " m with " + std::to_string(longest.turns) +
                      " turns; lower --min-route-length or --min-turns, or give --ego-route FROM,TO)");
}

struct ego_start {
    std::string edge;
    int lane = 0;
    double pos = 10;
};

ego_start parse_start(const std::string& text, const road_network& net, const std::vector<std::string>& route)
{
    ego_start s;
    const auto parts = split(text, ':');
    if (parts.empty() || parts.size() > 3)
        throw adas::error("--ego-start '" + text + "': write EDGE, EDGE:LANE or EDGE:LANE:POS");
    s.edge = parts[0];
    const auto* e = net.find_edge(s.edge);
    if (!e || e->internal) throw adas::error("--ego-start '" + text + "': " + net.file().string() + " has no edge '" + s.edge + "'");
    try {
        if (parts.size() > 1) s.lane = std::stoi(parts[1]);
        if (parts.size() > 2) s.pos = std::stod(parts[2]);
    } catch (const std::exception&) {
        throw adas::error("--ego-start '" + text + "': LANE is a whole number (0 = rightmost) and POS metres");
    }
    const auto& lane = net.lane(s.edge, s.lane); // names the lanes there are
    if (!lane.drivable)
        throw adas::error("--ego-start '" + text + "': lane " + std::to_string(s.lane) + " of edge '" + s.edge +
                          "' is closed to a passenger car (its allow/disallow in " + net.file().string() +
                          "; choose another lane)");
    if (!(s.pos >= 0) || s.pos > lane.length_m)
        throw adas::error("--ego-start '" + text + "': position " + number(s.pos) + " m is outside the lane (0 .. " +
                          number(std::floor(lane.length_m)) + " m)");
    if (std::find(route.begin(), route.end(), s.edge) == route.end())
        throw adas::error("--ego-start '" + text + "': edge '" + s.edge + "' is not on the ego's route (" +
                          join(route, " ") + ")");
    return s;
}

/// The default start: the route's first edge, a lane that continues the route, 10 m in (less on a short edge).
ego_start default_start(const road_network& net, const std::vector<std::string>& route)
{
    ego_start s;
    s.edge = route.front();
    const auto& edge = *net.find_edge(s.edge);
    const adas::vehicle::net_lane* lane = nullptr;
    if (route.size() > 1) {
        const auto cons = net.connections_between(edge, *net.find_edge(route[1]));
        if (!cons.empty()) lane = &net.lanes()[cons.front()->from_lane];
    }
    if (!lane)
        for (std::size_t li : edge.lanes)
            if (net.lanes()[li].drivable) {
                lane = &net.lanes()[li];
                break;
            }
    s.lane = lane->index;
    s.pos = std::min(10.0, 0.3 * lane->length_m);
    return s;
}

// --- the .ssd from a template ---------------------------------------------------------------------------------------

pugi::xml_node component(pugi::xml_node system, const std::string& name)
{
    return system.child("ssd:Elements").find_child_by_attribute("ssd:Component", "name", name.c_str());
}

/// Sets (or adds) parameter `name` of a component's parameter set to `value` of SSP type `type` (String, Real, ...).
void set_parameter(pugi::xml_node comp, const std::string& name, const std::string& type, const std::string& value)
{
    pugi::xml_node params = comp.child("ssd:ParameterBindings").child("ssd:ParameterBinding").child("ssd:ParameterValues")
                                .child("ssv:ParameterSet").child("ssv:Parameters");
    if (!params) {
        auto set = comp.prepend_child("ssd:ParameterBindings").append_child("ssd:ParameterBinding")
                       .append_child("ssd:ParameterValues").append_child("ssv:ParameterSet");
        set.append_attribute("version") = "1.0";
        set.append_attribute("name") = comp.attribute("name").value();
        params = set.append_child("ssv:Parameters");
    }
    pugi::xml_node p = params.find_child_by_attribute("ssv:Parameter", "name", name.c_str());
    if (!p) {
        p = params.append_child("ssv:Parameter");
        p.append_attribute("name") = name.c_str();
    }
    p.remove_children();
    p.append_child(("ssv:" + type).c_str()).append_attribute("value") = value.c_str();
}

void connect(pugi::xml_node system, const std::string& from, const std::string& out, const std::string& to,
             const std::string& in)
{
    auto conns = system.child("ssd:Connections");
    for (auto c : conns.children("ssd:Connection"))
        if (c.attribute("endElement").value() == to && c.attribute("endConnector").value() == in) return;
    auto c = conns.append_child("ssd:Connection");
    c.append_attribute("startElement") = from.c_str();
    c.append_attribute("startConnector") = out.c_str();
    c.append_attribute("endElement") = to.c_str();
    c.append_attribute("endConnector") = in.c_str();
}

struct weather_values {
    double precipitation, visibility, friction;
};

weather_values weather_of(const std::string& w)
{
    if (w == "clear") return {0, 1000, 1.0};
    if (w == "rain") return {5, 400, 1.0};
    if (w == "heavy-rain") return {30, 150, 1.0};
    if (w == "fog") return {0, 60, 1.0};
    if (w == "snow") return {2, 200, 0.35};
    throw adas::error("--weather '" + w + "': use clear, rain, heavy-rain, fog or snow");
}

/// The map input given (the first of --sumocfg, --net, --osm, --opendrive) and its option's name.
std::pair<std::string, std::string> map_input(const scenario_args& a)
{
    if (!a.sumocfg.empty()) return {"--sumocfg", a.sumocfg};
    if (!a.net.empty()) return {"--net", a.net};
    if (!a.osm.empty()) return {"--osm", a.osm};
    return {"--opendrive", a.opendrive};
}

} // namespace

std::string scenario_name(const scenario_args& a)
{
    if (!a.name.empty()) return a.name;
    const std::string input = map_input(a).second;
    std::string name = fs::path(input).filename().string();
    name = name.substr(0, name.find('.'));
    for (char& c : name)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-') c = '_';
    return name.empty() ? "scenario" : name;
}

bool has_scenario_input(const scenario_args& a)
{
    return !a.sumocfg.empty() || !a.net.empty() || !a.osm.empty() || !a.opendrive.empty();
}

scenario_files make_scenario(const scenario_args& a)
{
    const int inputs = !a.sumocfg.empty() + !a.net.empty() + !a.osm.empty() + !a.opendrive.empty();
    if (inputs != 1)
        throw adas::error("give exactly one of --sumocfg, --net, --osm, --opendrive (" + std::to_string(inputs) + " given)");
    if ((!a.routes.empty() || !a.additional.empty()) && a.net.empty())
        throw adas::error("--routes and --additional go with --net (a .sumocfg names its own files)");
    static const std::map<std::string, std::string> templates{
        {"none", "city_driver.ssd"}, {"adas", "city_adas.ssd"}, {"sca", "city_sca.ssd"},
        {"scb", "city_scb.ssd"},     {"scc", "city_scc.ssd"},   {"scd", "city_scd.ssd"}};
    const auto tmpl = templates.find(a.sc);
    if (tmpl == templates.end()) throw adas::error("--sc '" + a.sc + "': use none, adas, sca, scb, scc or scd");
    const weather_values weather = weather_of(a.weather);

    const auto [option, input] = map_input(a);
    require_file(option, input);
    const std::string name = scenario_name(a);
    const fs::path out = fs::absolute(a.out.empty() ? fs::path("scenarios") / name : fs::path(a.out)).lexically_normal();
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) throw adas::error("cannot create " + out.string() + ": " + ec.message());
    const fs::path work = out / "work";
    fs::create_directories(work, ec);

    std::vector<std::string> log;
    scenario_files files;
    std::vector<fs::path> routes, additional;
    bool has_demand = false;
    if (!a.sumocfg.empty()) {
        const auto cfg = adas::traffic::read_sumo_config(a.sumocfg);
        files.sumocfg = cfg.file;
        files.net = cfg.net_file;
        has_demand = true; // its demand is its own, even if it has none
    } else {
        if (!a.net.empty()) {
            files.net = fs::absolute(a.net).lexically_normal();
            for (const auto& r : a.routes) {
                require_file("--routes", r);
                routes.push_back(fs::absolute(r));
            }
            for (const auto& r : a.additional) {
                require_file("--additional", r);
                additional.push_back(fs::absolute(r));
            }
            has_demand = !routes.empty();
        } else {
            files.net = out / (name + ".net.xml");
            import_map(!a.osm.empty() ? "osm" : "xodr", input, files.net, log);
        }
        files.sumocfg = out / (name + ".sumocfg");
    }

    const road_network net = road_network::load(files.net, ego_vclass);
    // the ego's route
    const auto given = split(a.ego_route, ',');
    route_choice route;
    if (a.ego_route == "auto") {
        route = choose_route(net, a, work);
    } else if (given.size() == 2) {
        route.edges = sumo_route(files.net, given[0], given[1], work, a.seed);
    } else if (given.size() >= 3) {
        route.edges = given;
    } else {
        throw adas::error("--ego-route '" + a.ego_route + "': give auto, FROM,TO (SUMO's router finds the way) or the "
                          "whole route EDGE,EDGE,EDGE,...");
    }
    const auto legs = adas::vehicle::check_route(net, route.edges);
    route.length = adas::vehicle::route_length(net, legs);
    route.turns = adas::vehicle::route_turns(legs);
    ego_start start = a.ego_start.empty() ? default_start(net, route.edges) : parse_start(a.ego_start, net, route.edges);
    route.edges.erase(route.edges.begin(), std::find(route.edges.begin(), route.edges.end(), start.edge));
    files.route = route.edges;
    files.route_length_m = route.length;
    files.turns = route.turns;
    // Long enough to finish the route: its lanes at 80 % of their limits (or of --ego-speed), 15 s for each turn or
    // light to wait at, 30 s to spare, in whole tens of seconds.
    double drive_s = 0;
    for (const auto& leg : legs) {
        const auto& edge = net.edges()[leg.edge];
        for (std::size_t li : edge.lanes)
            if (net.lanes()[li].drivable) {
                double v = std::max(net.lanes()[li].speed_mps, 2.0);
                if (a.ego_speed_kmh > 0) v = std::min(v, a.ego_speed_kmh / 3.6);
                drive_s += net.lanes()[li].length_m / (0.8 * v) + (leg.dir != 0 ? 15.0 : 0.0);
                break;
            }
    }
    const double stop = a.stop.value_or(std::max(60.0, std::ceil((drive_s + 30.0) / 10.0) * 10.0));

    if (a.sumocfg.empty()) {
        const bool want = a.random_traffic != 0 && !has_demand;
        if (want) {
            const fs::path trips = out / (name + ".trips.xml");
            random_trips(files.net, trips, a.random_traffic < 0 ? 600.0 : a.random_traffic, a.seed, stop, log);
            routes.push_back(trips);
        }
        write_sumocfg(files.sumocfg, files.net, routes, additional);
    }

    // the .ssd: the project's scenario of the chosen ECU stack, pointed at this map and route
    const fs::path template_file = fs::path(ADAS_SCENARIO_TEMPLATE_DIR) / tmpl->second;
    pugi::xml_document doc;
    if (!doc.load_file(template_file.c_str(), pugi::parse_default | pugi::parse_comments))
        throw adas::error(template_file.string() + ": the scenario template cannot be read (a source checkout's "
                          "scenarios/ folder is needed)");
    auto root = doc.child("ssd:SystemStructureDescription");
    auto system = root.child("ssd:System");
    root.attribute("name") = name.c_str();
    system.attribute("name") = name.c_str();
    const fs::path fmu_dir = a.fmu_dir.empty() ? fs::path(ADAS_DEFAULT_FMU_DIR) : fs::path(a.fmu_dir);
    for (auto c : system.child("ssd:Elements").children("ssd:Component")) {
        const fs::path fmu = fmu_dir / fs::path(c.attribute("source").value()).filename();
        if (!fs::is_regular_file(fmu, ec))
            throw adas::error(fmu.string() + " not found (build the FMUs: scripts/build.sh, or give their folder with "
                              "--fmu-dir)");
        c.attribute("source") = relative_to(fmu, out).c_str();
    }
    auto traffic = component(system, "traffic"), vehicle = component(system, "vehicle"), driver = component(system, "driver");
    set_parameter(traffic, "sumocfg", "String", relative_to(files.sumocfg, out));
    set_parameter(traffic, "seed", "Integer", std::to_string(a.seed));
    set_parameter(traffic, "scale", "Real", number(a.traffic_scale.value_or(1.0)));
    set_parameter(traffic, "ego_route", "String", join(route.edges, " "));
    set_parameter(vehicle, "net", "String", relative_to(files.net, out));
    set_parameter(vehicle, "start_edge", "String", start.edge);
    set_parameter(vehicle, "start_lane", "Integer", std::to_string(start.lane));
    set_parameter(vehicle, "start_pos", "Real", number(start.pos));
    set_parameter(vehicle, "precipitation", "Real", number(weather.precipitation));
    set_parameter(vehicle, "visibility", "Real", number(weather.visibility));
    set_parameter(vehicle, "surface_friction", "Real", number(weather.friction));
    set_parameter(driver, "scenario", "String", name);
    set_parameter(driver, "seed", "Integer", std::to_string(a.seed));
    set_parameter(driver, "net", "String", relative_to(files.net, out));
    set_parameter(driver, "route", "String", join(route.edges, " "));
    if (a.ego_speed_kmh > 0) set_parameter(driver, "max_speed", "Real", number(a.ego_speed_kmh / 3.6));
    // the car preset's steering limit (vehicle_dyn/vehicles/car.json): tight junction turns of foreign maps need it
    set_parameter(driver, "max_steer", "Real", "0.6");
    if (auto vp = component(system, "vp")) {
        const fs::path platform = a.platform.empty() ? fs::path(ADAS_SC_DIR) / a.sc / "platform.json" : fs::path(a.platform);
        if (!fs::is_regular_file(platform, ec)) throw adas::error("--platform " + platform.string() + ": no such file");
        set_parameter(vp, "platform", "String", relative_to(platform, out));
    } else if (!a.platform.empty()) {
        throw adas::error("--platform goes with a vECU stack (--sc sca, scb, scc or scd)");
    }
    // the route driver's inputs (docs/driver.md "Route mode")
    connect(system, "vehicle", "x", "driver", "x");
    connect(system, "vehicle", "y", "driver", "y");
    connect(system, "traffic", "yield_dist", "driver", "yield_dist");
    auto experiment = doc.child("ssd:SystemStructureDescription").child("ssd:DefaultExperiment");
    experiment.attribute("stopTime") = number(stop).c_str();
    // the route driver's figures for scripts/drive_metrics.py, recorded besides the outputs
    for (auto ann : experiment.child("ssd:Annotations").children("ssc:Annotation"))
        if (auto m = ann.child("adas:Master")) {
            if (!m.attribute("record")) m.append_attribute("record");
            m.attribute("record") = "+driver.path_offset +driver.route_length +driver.route_progress +driver.route_done "
                                    "+driver.lane_changing +driver.turns_done +driver.curve_speed +driver.target_speed";
        }
    // the template's comment describes the template: say what this file is instead
    for (auto n = doc.first_child(); n; n = n.next_sibling())
        if (n.type() == pugi::node_comment) {
            n.set_value((" " + name + ": written by adas-cosim scenario from " + fs::absolute(input).string() +
                         " (docs/own-network.md). ECU stack " + a.sc + ", ego route " + std::to_string(route.edges.size()) +
                         " edges, " + number(std::round(route.length)) + " m, " + std::to_string(route.turns) +
                         " turns. Run: adas-cosim run " + (out / (name + ".ssd")).string() + " ").c_str());
            break;
        }
    files.ssd = out / (name + ".ssd");
    if (!doc.save_file(files.ssd.c_str(), "  ", pugi::format_default, pugi::encoding_utf8))
        throw adas::error(files.ssd.string() + ": cannot be written");

    nlohmann::json record{{"input", fs::absolute(input).string()}, {"ssd", files.ssd.string()},
                          {"sumocfg", files.sumocfg.string()}, {"net", files.net.string()},
                          {"ecu_stack", a.sc}, {"route", route.edges}, {"route_length_m", route.length},
                          {"turns", route.turns}, {"start", {{"edge", start.edge}, {"lane", start.lane}, {"pos", start.pos}}},
                          {"stop_s", stop}, {"seed", a.seed}, {"weather", a.weather}, {"log", log}};
    std::ofstream(out / "scenario.json") << record.dump(2) << "\n";
    if (!a.quiet) {
        for (const auto& l : log) std::cerr << "adas-cosim scenario: " << l << "\n";
        std::cerr << "adas-cosim scenario: ego route " << route.edges.front() << " → " << route.edges.back() << ": "
                  << route.edges.size() << " edges, " << std::lround(route.length) << " m, " << route.turns
                  << " junction turns; start " << start.edge << " lane " << start.lane << " at " << number(start.pos)
                  << " m\n";
    }
    return files;
}

void add_scenario_options(CLI::App* app, scenario_args& a, bool with_out)
{
    app->add_option("--sumocfg", a.sumocfg, "A SUMO configuration (.sumocfg): its network and demand");
    app->add_option("--net", a.net, "A SUMO network (.net.xml)");
    app->add_option("--routes", a.routes, "With --net: route/trip files of the demand (repeatable)");
    app->add_option("--additional", a.additional, "With --net: additional files (repeatable)");
    app->add_option("--osm", a.osm, "An OpenStreetMap file (.osm), imported with netconvert (cached)");
    app->add_option("--opendrive", a.opendrive, "An OpenDRIVE file (.xodr), imported with netconvert (cached)");
    if (with_out) app->add_option("--out", a.out, "Folder to write the scenario into (default scenarios/<name>)");
    app->add_option("--name", a.name, "The system's name (default: the input's file name)");
    app->add_option("--ego-route", a.ego_route,
                    "auto (SUMO's router between ends that give --min-route-length and --min-turns), FROM,TO, or the "
                    "whole route EDGE,EDGE,EDGE,...");
    app->add_option("--ego-start", a.ego_start, "EDGE[:LANE[:POS]] on the route (default: its first edge)");
    app->add_option("--ego-speed", a.ego_speed_kmh, "The driver's highest wanted speed in km/h (default: the limits)")
        ->check(CLI::Range(0.0, 300.0));
    app->add_option("--sc", a.sc, "ECU stack: none (driver only), adas (native FMU), sca, scb, scc, scd (vECUs)")
        ->check(CLI::IsMember({"none", "adas", "sca", "scb", "scc", "scd"}));
    app->add_option("--traffic-scale", a.traffic_scale, "SUMO --scale of the demand (default 1: as it is)")
        ->check(CLI::Range(0.0, 100.0));
    app->add_option("--random-traffic", a.random_traffic,
                    "Random background trips per hour for a map without demand (default 600; 0 none)")
        ->check(CLI::Range(-1.0, 1e6));
    app->add_option("--seed", a.seed, "Seed of SUMO, the driver and the route choice (default 42)");
    app->add_option("--weather", a.weather, "clear, rain, heavy-rain, fog or snow")
        ->check(CLI::IsMember({"clear", "rain", "heavy-rain", "fog", "snow"}));
    app->add_option("--min-route-length", a.min_route_length, "--ego-route auto: at least this long [m] (default 1000)")
        ->check(CLI::Range(0.0, 1e6));
    app->add_option("--min-turns", a.min_turns, "--ego-route auto: at least this many junction turns (default 3)")
        ->check(CLI::Range(0, 1000));
    app->add_option("--fmu-dir", a.fmu_dir, "Where the FMUs are (default: the build's fmus/)");
    app->add_option("--platform", a.platform, "The vp platform file (default: ecu_apps/sc/<sc>/platform.json)");
}

CLI::App* add_scenario_command(CLI::App& app, scenario_args& a)
{
    auto* cmd = app.add_subcommand("scenario", "Make a runnable scenario (.ssd) from a SUMO configuration, a SUMO "
                                               "network, an OpenStreetMap or an OpenDRIVE file (docs/own-network.md)");
    add_scenario_options(cmd, a, true);
    cmd->add_option("--stop", a.stop, "Stop time in seconds (default: from the route's length)")->check(positive());
    cmd->add_flag("-q,--quiet", a.quiet, "No summary on stderr");
    return cmd;
}

int scenario_command(const scenario_args& a)
{
    const auto files = make_scenario(a);
    std::cout << files.ssd.string() << "\n";
    return 0;
}

} // namespace adas::cli
