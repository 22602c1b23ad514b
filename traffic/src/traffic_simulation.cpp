#include "adas/traffic/traffic_simulation.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <string_view>
#include <unordered_set>

#include <pugixml.hpp>

#include "adas/core/error.h"
#include "adas/vehicle/road_network.h"

namespace fs = std::filesystem;

namespace adas::traffic {
namespace {

/// The shortest text that reads back to the same double (SUMO parses it with strtod).
std::string number(double v)
{
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

/// The edge pairs (from, to) that the net connects, junction-internal lanes left out.
std::set<std::pair<std::string, std::string>> edge_connections(const fs::path& net_file)
{
    pugi::xml_document doc;
    if (!doc.load_file(net_file.c_str()))
        throw adas::error(net_file.string() + ": not a readable SUMO network (rebuild it: ninja sumo_nets)");
    std::set<std::pair<std::string, std::string>> out;
    for (const auto& c : doc.child("net").children("connection")) {
        const std::string from = c.attribute("from").value();
        if (!from.starts_with(":")) out.emplace(from, c.attribute("to").value());
    }
    return out;
}

std::string where(double x, double y)
{
    return "(" + number(std::round(x * 100) / 100) + ", " + number(std::round(y * 100) / 100) + ")";
}

} // namespace

std::unordered_map<std::string, std::string> straight_continuations(const fs::path& net_file)
{
    pugi::xml_document doc;
    if (!doc.load_file(net_file.c_str()))
        throw adas::error(net_file.string() + ": not a readable SUMO network (rebuild it: ninja sumo_nets)");
    std::unordered_map<std::string, std::set<std::string>> straight, bends, other;
    for (const auto& c : doc.child("net").children("connection")) {
        const std::string from = c.attribute("from").value();
        if (from.starts_with(":")) continue;
        const std::string dir = c.attribute("dir").value();
        const std::string to = c.attribute("to").value();
        if (dir == "s") straight[from].insert(to);
        else if (dir == "l" || dir == "r" || dir == "L" || dir == "R") bends[from].insert(to);
        else other[from].insert(to);
    }
    std::unordered_map<std::string, std::string> out;
    for (const auto& [from, to] : straight)
        if (to.size() == 1) out.emplace(from, *to.begin());
    for (const auto& [from, to] : bends)
        if (!straight.count(from) && to.size() == 1 && !other.count(from)) out.emplace(from, *to.begin());
    return out;
}

double sumo_angle_from_yaw(double yaw_rad) noexcept
{
    double a = 90.0 - yaw_rad * (180.0 / std::numbers::pi);
    a = std::fmod(a, 360.0);
    if (a < 0) a += 360.0;
    return a;
}

double yaw_from_sumo_angle(double angle_deg) noexcept
{
    double y = (90.0 - angle_deg) * (std::numbers::pi / 180.0);
    y = std::remainder(y, 2 * std::numbers::pi);
    if (y <= -std::numbers::pi) y += 2 * std::numbers::pi;
    return y;
}

int tls_state_from_signal(char signal) noexcept
{
    switch (signal) {
    case 'G': case 'g': return 1;
    case 'y': case 'Y': return 2;
    case 'r': case 'R': case 'u': case 's': return 3;
    default: return 0; // 'o', 'O': signal off (yield / no signal)
    }
}

traffic_simulation::traffic_simulation(traffic_options options)
    : options_(std::move(options)), config_(read_sumo_config(options_.sumocfg))
{
    using namespace std::chrono;
    if (options_.step_length <= sim_duration::zero() || options_.step_length % milliseconds(1) != sim_duration::zero())
        throw adas::error("traffic step_length " + number(to_seconds(options_.step_length)) +
                          " s is not a positive whole number of milliseconds (SUMO counts time in ms; e.g. 0.02)");
    if (!(options_.scale >= 0))
        throw adas::error("traffic scale " + number(options_.scale) +
                          " is negative (0.01 light, 0.1 normal, 1 stress; 0 = no background traffic)");
    if (options_.keep_route < 0 || options_.keep_route > 7)
        throw adas::error("traffic keep_route " + std::to_string(options_.keep_route) +
                          " is not a moveToXY keepRoute bit set 0..7 (2: exact position, 1: stay on the route)");
    if (options_.gui) options_.backend = backend_kind::libtraci;
}

traffic_simulation::~traffic_simulation() { close(); }

std::vector<std::string> traffic_simulation::command(sim_time t0) const
{
    std::string binary = options_.gui ? "sumo-gui" : "sumo";
    if (!options_.sumo_home.empty() && fs::exists(options_.sumo_home / "bin" / binary))
        binary = (options_.sumo_home / "bin" / binary).string();
    std::vector<std::string> cmd{binary,
                                 "-c", config_.file.string(),
                                 "--seed", std::to_string(options_.seed),
                                 "--scale", number(options_.scale),
                                 "--step-length", number(to_seconds(options_.step_length)),
                                 "--begin", number(to_seconds(t0)),
                                 // determinism: one thread, no wall-clock anywhere
                                 "--threads", "1",
                                 // the ego must never be removed by SUMO's collision handling
                                 "--collision.action", "warn",
                                 "--no-step-log", "true",
                                 "--duration-log.disable", "true"};
    if (options_.gui) {
        for (const char* a : {"--start", "true", "--quit-on-end", "true"}) cmd.emplace_back(a);
    }
    cmd.insert(cmd.end(), options_.extra_args.begin(), options_.extra_args.end());
    return cmd;
}

void traffic_simulation::start(sim_time t0, const ego_input& ego0)
{
    if (api_ && api_->is_open()) throw adas::error("the traffic simulation is already started");
    // SUMO validates its XML against the schemas under SUMO_HOME and otherwise tries the web (and fails offline).
    if (!std::getenv("SUMO_HOME") && !options_.sumo_home.empty())
        ::setenv("SUMO_HOME", options_.sumo_home.c_str(), 0);
    if (options_.gui && !std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
        throw adas::error("gui=true runs sumo-gui, which needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is "
                          "set (run adas-cosim from a desktop session or with ssh -X, or set gui=false)");
    api_ = make_sumo_api(options_.backend);
    try {
        api_->start(command(t0));
    } catch (const adas::error& e) {
        api_.reset();
        const std::string how = options_.backend == backend_kind::libtraci
                                    ? "the sumo process quit, or did not listen within 20 s; "
                                    : "";
        throw adas::error("SUMO did not start with " + config_.file.string() + ": " + e.what() + " (" + how +
                          "run `sumo -c " + config_.file.string() + "` to see SUMO's own messages)");
    }
    now_ = t0;
    out_ = traffic_outputs{};
    colliding_.clear();
    lane_speed_cache_.clear();
    ego_added_ = ego_in_net_ = false;
    ego_reinsertions_ = 0;
    notes_.clear();
    peak_vehicles_ = 0;
    if (options_.ego) {
        define_ego_type();
        ego_min_gap_ = api_->vehicle_type_min_gap(options_.ego_type);
        define_ego_route(ego0);
        add_ego();
    }
    api_->subscribe_road_traffic();
    last_speed_limit_ = 0; // nothing known yet (speed_limit_at falls back to it off the road)
    last_speed_limit_ = speed_limit_at(ego0);
    out_.speed_limit = last_speed_limit_;
    out_.vehicles = api_->vehicle_count();
}

void traffic_simulation::define_ego_type()
{
    const auto types = api_->vehicle_type_ids();
    if (std::find(types.begin(), types.end(), options_.ego_type) != types.end()) return;
    // A configuration from elsewhere knows nothing of our ego: give it the project's ego type
    // (sumo_nets/common/vtypes.add.xml: a passenger car, minGap 0 so that leader gaps are bumper to bumper).
    api_->define_vehicle_type(options_.ego_type, 4.6, 1.85, 0.0, 3.0, 6.0, 9.0, 70.0);
    notes_.push_back("the files of " + config_.file.string() + " define no vehicle type '" + options_.ego_type +
                     "' for the ego: added the project's (passenger car, 4.6 m x 1.85 m, minGap 0)");
}

double traffic_simulation::yield_distance()
{
    if (ego_lane_.empty() || ego_lane_.starts_with(":")) return -1; // on a junction: already in it
    const auto cut = ego_lane_.rfind('_');
    if (cut == std::string::npos) return -1;
    const std::string edge = ego_lane_.substr(0, cut);
    const auto here = std::find(route_now_.begin(), route_now_.end(), edge);
    if (here == route_now_.end() || here + 1 == route_now_.end()) return -1; // the route ends before the junction
    const std::string& next = *(here + 1);
    for (const next_link_info& l : api_->lane_links(ego_lane_)) {
        const auto c = l.approached_lane.rfind('_');
        if (c == std::string::npos || l.approached_lane.substr(0, c) != next) continue;
        // traffic lights: tls_state / tls_dist; a major link, or one SUMO would let a vehicle arriving now pass
        if (std::string_view("GgyYrRu").find(l.state) != std::string_view::npos) return -1;
        if (l.has_priority || l.is_open) return -1;
        const double d = api_->driving_distance(options_.ego_id, next, 0.0);
        return d < 0 ? -1.0 : std::max(0.0, d - l.internal_length);
    }
    return -1;
}

void traffic_simulation::define_ego_route(const ego_input& ego0)
{
    const auto edges = api_->edge_ids();
    const std::unordered_set<std::string> known(edges.begin(), edges.end());
    ego_route_id_ = "adas_ego_route";
    if (!options_.ego_route.empty()) {
        for (const auto& e : options_.ego_route) {
            if (!known.count(e) || e.starts_with(":"))
                throw adas::error("ego_route: edge '" + e + "' is not in the network " + config_.net_file.string() +
                                  " (use edge ids of that network separated by spaces, like those of its route "
                                  "'ego'; or leave ego_route empty to drive that route)");
        }
        const auto connected = edge_connections(config_.net_file);
        for (std::size_t i = 1; i < options_.ego_route.size(); ++i) {
            const auto& a = options_.ego_route[i - 1];
            const auto& b = options_.ego_route[i];
            if (!connected.count({a, b}))
                throw adas::error("ego_route: edge '" + b + "' does not follow '" + a + "' in " +
                                  config_.net_file.string() + " (no lane of " + a + " connects to " + b +
                                  "; list the edges of the route one after another, as the vehicle drives them)");
        }
        // lanes the ego's class may use: a route along a bus lane or a footpath passes the checks above
        const std::string vclass = api_->vehicle_type_class(options_.ego_type);
        try {
            adas::vehicle::check_route(adas::vehicle::road_network::load(config_.net_file, vclass), options_.ego_route);
        } catch (const adas::error& e) {
            throw adas::error("ego_route (vehicle class " + vclass + "): " + e.what());
        }
        ego_route_ = options_.ego_route;
    } else {
        const auto routes = api_->route_ids();
        if (std::find(routes.begin(), routes.end(), "ego") != routes.end()) {
            ego_route_ = api_->route_edges("ego");
        } else {
            const auto at = api_->convert_road(ego0.x, ego0.y, "passenger");
            ego_route_ = {at.edge};
        }
    }
    api_->add_route(ego_route_id_, ego_route_);
    set_route_now(ego_route_);
}

void traffic_simulation::add_ego()
{
    try {
        api_->add_vehicle(options_.ego_id, ego_route_id_, options_.ego_type, "best", "base", "0");
    } catch (const adas::error& e) {
        throw adas::error("the ego cannot be added on its route (" + std::string(e.what()) +
                          "; check that the edges of ego_route follow each other in " + config_.net_file.string() + ")");
    }
    ego_added_ = true;
}

void traffic_simulation::place_ego(const ego_input& ego, double dt)
{
    // SUMO's reference point is the front bumper; dead-reckon to the end of the SUMO step about to run, so that
    // SUMO's picture at t + dt shows the ego where it will be then.
    const double c = std::cos(ego.yaw), s = std::sin(ego.yaw);
    const double ahead = options_.ego_front_offset + ego.speed * dt;
    const double x = ego.x + ahead * c, y = ego.y + ahead * s;
    placed_ = {x, y};
    try {
        api_->move_to_xy(options_.ego_id, x, y, sumo_angle_from_yaw(ego.yaw), options_.keep_route,
                         options_.match_threshold);
    } catch (const adas::error& e) {
        throw adas::error("the ego cannot be placed at " + where(x, y) + " heading " +
                          number(std::round(sumo_angle_from_yaw(ego.yaw) * 10) / 10) + " deg in " +
                          config_.net_file.string() + ": " + e.what() +
                          " (ego_x, ego_y are SUMO net coordinates; the nearest road must be within " +
                          number(options_.match_threshold) + " m)");
    }
}

void traffic_simulation::step(sim_duration h, const ego_input& ego)
{
    if (!api_ || !api_->is_open()) throw adas::error("the traffic simulation is not started");
    const auto dt = options_.step_length;
    if (h <= sim_duration::zero() || h % dt != sim_duration::zero())
        throw adas::error("traffic step of " + number(to_seconds(h)) + " s is not a multiple of the SUMO step_length " +
                          number(to_seconds(dt)) + " s (set the traffic component's stepMultiple so that it steps "
                          "every step_length, e.g. stepMultiple=10 at a 2 ms base step and 20 ms step_length; a stop time that "
                          "is not a multiple of step_length also shortens the last step)");
    const auto n = h / dt;
    for (std::int64_t k = 1; k <= n; ++k) {
        if (options_.ego) {
            const double since = to_seconds(dt * (k - 1));
            const ego_input now{ego.x + ego.speed * since * std::cos(ego.yaw),
                                ego.y + ego.speed * since * std::sin(ego.yaw), ego.yaw, ego.speed};
            if (!ego_added_) readd_ego(now);
            try {
                place_ego(ego, to_seconds(dt * k));
            } catch (const adas::error&) {
                if (ego_known()) throw;
                // removed since the last step (by SUMO or through the API): add it again where it is now
                readd_ego(now);
                place_ego(ego, to_seconds(dt * k));
            }
        }
        now_ += dt;
        api_->step_to(to_seconds(now_));
        after_sumo_step();
    }
    if (options_.ego && ego_added_ && !ego_in_net_) check_off_network();
    read_outputs(ego);
}

bool traffic_simulation::ego_known()
{
    try {
        api_->lane_id(options_.ego_id);
        return true;
    } catch (const adas::error&) {
        return false;
    }
}

void traffic_simulation::readd_ego(const ego_input& now)
{
    // SUMO no longer has the ego (it arrived at the end of its route, or was removed): add it where it is now,
    // on the rest of its route if it is still on it
    const auto at = api_->convert_road(now.x, now.y, "passenger");
    std::vector<std::string> route{at.edge};
    const auto it = std::find(ego_route_.begin(), ego_route_.end(), at.edge);
    if (it != ego_route_.end()) route.assign(it, ego_route_.end());
    else if (at.edge.starts_with(":")) route = ego_route_; // on a junction: the router gets it back on
    else route = straight_on(std::move(route));
    ego_route_id_ = "adas_ego_route_" + std::to_string(++ego_reinsertions_);
    api_->add_route(ego_route_id_, route);
    add_ego();
    set_route_now(std::move(route));
}

void traffic_simulation::set_route_now(std::vector<std::string> route)
{
    route_now_ = std::move(route);
    route_end_pos_ = route_now_.empty() ? 0.0 : api_->lane_length(route_now_.back() + "_0");
}

std::vector<std::string> traffic_simulation::straight_on(std::vector<std::string> route)
{
    if (!straight_) straight_ = straight_continuations(config_.net_file);
    std::unordered_set<std::string> seen(route.begin(), route.end());
    // a ring of straight roads ends where it closes
    for (auto next = straight_->find(route.back()); next != straight_->end() && seen.insert(next->second).second;
         next = straight_->find(route.back()))
        route.push_back(next->second);
    return route;
}

void traffic_simulation::follow_ego_route()
{
    // SUMO replaces the route of a vehicle placed off it (keepRoute 2) by the edge it is on, or by the two edges of
    // the junction's connection it is on. The ego then drives where its driver steers; the driver model keeps
    // straight through junctions, so the roads straight ahead are the best guess of where it goes, and where they
    // end (a dead end, the map's edge) is the end of its route.
    auto route = api_->vehicle_route(options_.ego_id);
    if (route == route_now_ || route.empty()) return;
    auto ahead = straight_on(route);
    if (ahead.size() > route.size()) api_->set_route(options_.ego_id, ahead);
    set_route_now(std::move(ahead));
}

double traffic_simulation::route_left()
{
    if (route_now_.empty()) return -1;
    return api_->driving_distance(options_.ego_id, route_now_.back(), route_end_pos_);
}

void traffic_simulation::after_sumo_step()
{
    out_.teleports += api_->starting_teleports();
    // A collision lasts while the vehicles overlap and involves two of them: count the vehicles that were not in
    // one the step before, two to a collision.
    auto ids = api_->colliding_vehicles();
    std::set<std::string> now(ids.begin(), ids.end());
    int fresh = 0;
    for (const auto& id : now) fresh += colliding_.count(id) == 0;
    out_.collisions += (fresh + 1) / 2;
    if (options_.ego && now.count(options_.ego_id) && !colliding_.count(options_.ego_id)) ++out_.ego_collisions;
    colliding_ = std::move(now);
    if (options_.ego && ego_added_) {
        const std::string before = ego_lane_;
        try {
            ego_lane_ = api_->lane_id(options_.ego_id);
        } catch (const adas::error&) {
            ego_lane_.clear(); // not known any more: SUMO let it arrive; step() adds it again
            ego_added_ = false;
        }
        ego_in_net_ = !ego_lane_.empty();
        // SUMO changes the route only when the ego is put on another lane
        if (ego_in_net_ && ego_lane_ != before) follow_ego_route();
    }
}

void traffic_simulation::check_off_network()
{
    const double x = placed_.x, y = placed_.y;
    // With keepRoute bit 2 SUMO leaves a vehicle wherever it is put, however far from any road; that is a vehicle
    // that left the road (fine) or a frame mismatch (not fine): refuse beyond match_threshold.
    const auto at = api_->convert_road(x, y, "passenger");
    const auto p = api_->convert_2d(at.edge, at.pos, at.lane);
    const double d = std::hypot(p.x - x, p.y - y);
    if (d > options_.match_threshold)
        throw adas::error("the ego at " + where(x, y) + " is " + number(std::round(d)) +
                          " m from the nearest road of " + config_.net_file.string() +
                          " (ego_x, ego_y are SUMO net coordinates; farther than " +
                          number(options_.match_threshold) + " m is taken for a wrong frame)");
}

double traffic_simulation::lane_speed(const std::string& lane)
{
    auto it = lane_speed_cache_.find(lane);
    if (it == lane_speed_cache_.end()) it = lane_speed_cache_.emplace(lane, api_->lane_max_speed(lane)).first;
    return it->second;
}

double traffic_simulation::speed_limit_at(const ego_input& ego)
{
    try {
        const auto at = api_->convert_road(ego.x, ego.y, "passenger");
        // on a junction: the road it came from, or at the start the first road of its route
        if (at.edge.starts_with(":")) return last_speed_limit_ > 0 || ego_route_.empty()
                                                 ? last_speed_limit_ : lane_speed(ego_route_.front() + "_0");
        return lane_speed(at.edge + "_" + std::to_string(at.lane));
    } catch (const adas::error&) {
        return last_speed_limit_; // off the network: keep what was last known
    }
}

std::string traffic_simulation::vehicle_states()
{
    std::string out;
    char buf[160];
    for (const auto& id : api_->vehicle_ids()) {
        if (options_.ego && id == options_.ego_id) continue;
        const std::string type = api_->vehicle_type(id);
        auto len = type_length_.find(type);
        if (len == type_length_.end()) len = type_length_.emplace(type, api_->vehicle_type_length(type)).first;
        const auto p = api_->position(id);
        const int n = std::snprintf(buf, sizeof buf, ",%.2f,%.2f,%.3f,%.1f;", p.x, p.y,
                                    yaw_from_sumo_angle(api_->angle(id)), len->second);
        out += type;
        out.append(buf, static_cast<std::size_t>(n));
    }
    if (!out.empty()) out.pop_back();
    return out;
}

std::string traffic_simulation::tls_states()
{
    if (!tls_ids_) {
        tls_ids_ = api_->traffic_light_ids();
        std::sort(tls_ids_->begin(), tls_ids_->end());
    }
    std::string out;
    for (const auto& id : *tls_ids_) {
        if (!out.empty()) out += ';';
        out += id;
        out += ',';
        out += api_->traffic_light_state(id);
    }
    return out;
}

void traffic_simulation::read_outputs(const ego_input& ego)
{
    int ego_counted = ego_in_net_ ? 1 : 0;
    if (options_.ego && ego_added_ && !ego_in_net_) {
        // off the road SUMO may or may not count it: look (rare, so the list's cost does not matter)
        const auto ids = api_->vehicle_ids();
        ego_counted = std::find(ids.begin(), ids.end(), options_.ego_id) != ids.end() ? 1 : 0;
    }
    out_.vehicles = api_->vehicle_count() - ego_counted;
    peak_vehicles_ = std::max(peak_vehicles_, out_.vehicles);
    // The vehicles on lanes (teleporting ones are not) and their speeds, the ego taken out.
    auto road = api_->road_traffic_totals();
    if (ego_in_net_ && road.vehicles > 0) {
        road.vehicles -= 1;
        road.speed_sum -= api_->speed(options_.ego_id);
    }
    out_.mean_speed = road.vehicles > 0 ? std::max(0.0, road.speed_sum / road.vehicles) : 0.0;
    if (!options_.ego) return;
    if (!ego_in_net_) {
        out_.leader_gap = -1;
        out_.leader_speed = 0;
        out_.tls_state = 0;
        out_.tls_dist = -1;
        out_.yield_dist = -1;
        out_.route_left = -1;
        last_speed_limit_ = speed_limit_at(ego);
        out_.speed_limit = last_speed_limit_;
        return;
    }
    // On a junction (internal lane) the limit is the turn's comfortable speed, not a sign: keep the road's.
    if (!ego_lane_.starts_with(":")) last_speed_limit_ = lane_speed(ego_lane_);
    out_.speed_limit = last_speed_limit_;

    // SUMO looks at least leader_range ahead and may report a leader beyond it: cut at the range.
    const auto l = api_->leader(options_.ego_id, options_.leader_range);
    if (l && l->gap + ego_min_gap_ <= options_.leader_range) {
        out_.leader_gap = l->gap + ego_min_gap_;
        out_.leader_speed = api_->speed(l->id);
    } else {
        out_.leader_gap = -1;
        out_.leader_speed = 0;
    }
    const auto tls = api_->next_tls(options_.ego_id);
    if (tls.empty()) {
        out_.tls_state = 0;
        out_.tls_dist = -1;
    } else {
        out_.tls_state = tls_state_from_signal(tls.front().state);
        out_.tls_dist = tls.front().distance;
    }
    out_.yield_dist = yield_distance();
    out_.route_left = route_left();
}

void traffic_simulation::close() noexcept
{
    if (api_) api_->close();
}

} // namespace adas::traffic
