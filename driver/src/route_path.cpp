// The path of a route: lane plan, lane changes, lanes joined through the junctions (docs/driver.md "Route mode").
#include "adas/driver/route_path.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "adas/core/error.h"

namespace adas::driver {

using vehicle::net_connection;
using vehicle::net_edge;
using vehicle::net_lane;
using vehicle::road_network;
using vehicle::route_leg;

namespace {

double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }
double cross(const vec2& a, const vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The point `s` metres along a lane's centre line (clamped to the line).
vec2 lane_point(const net_lane& lane, double s)
{
    const auto& p = lane.shape;
    if (s <= 0) return p.front();
    for (std::size_t i = 1; i < p.size(); ++i) {
        const double len = (p[i] - p[i - 1]).norm();
        if (s <= len) return p[i - 1] + (p[i] - p[i - 1]) * (s / len);
        s -= len;
    }
    return p.back();
}

/// The lane of `edge` with SUMO index `index`, or nothing.
std::optional<std::size_t> lane_of(const road_network& net, const net_edge& edge, int index)
{
    for (std::size_t li : edge.lanes)
        if (net.lanes()[li].index == index) return li;
    return std::nullopt;
}

/// Distance from `lane` to the nearest index in `set` (0 inside it).
int distance_to(int lane, const std::vector<int>& set)
{
    int best = std::numeric_limits<int>::max();
    for (int a : set) best = std::min(best, std::abs(a - lane));
    return best;
}

std::string metres(double m)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f m", m);
    return buf;
}

} // namespace

std::vector<std::string> split_route(const std::string& text)
{
    std::vector<std::string> edges;
    std::istringstream in(text);
    for (std::string id; in >> id;) edges.push_back(id);
    return edges;
}

lane_position locate_on_edge(const road_network& net, const net_edge& edge, const vec2& p)
{
    lane_position best;
    best.distance_m = std::numeric_limits<double>::infinity();
    for (std::size_t li : edge.lanes) {
        const net_lane& lane = net.lanes()[li];
        if (!lane.drivable) continue;
        double along = 0.0;
        for (std::size_t i = 1; i < lane.shape.size(); ++i) {
            const vec2 a = lane.shape[i - 1], d = lane.shape[i] - a;
            const double len = d.norm();
            const double t = std::clamp((p - a).dot(d) / (len * len), 0.0, 1.0);
            const double dist = (p - (a + t * d)).norm();
            if (dist < best.distance_m) best = {lane.index, along + t * len, dist};
            along += len;
        }
    }
    return best;
}

route_path route_path::plan(const road_network& net, const std::vector<route_leg>& legs, int start_lane,
                            double start_pos_m, const lane_change_rules& rules)
{
    if (legs.empty()) throw adas::error(net.file().string() + ": the route has no edges (give at least one edge id)");
    const auto& lanes = net.lanes();
    const std::size_t n = legs.size();
    auto edge_of = [&](std::size_t i) -> const net_edge& { return net.edges()[legs[i].edge]; };

    // The lanes of each edge that continue the route.
    std::vector<std::vector<int>> allowed(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::set<int> set;
        if (i + 1 < n) {
            for (const net_connection* c : net.connections_between(edge_of(i), edge_of(i + 1))) set.insert(lanes[c->from_lane].index);
        } else {
            for (std::size_t li : edge_of(i).lanes)
                if (lanes[li].drivable) set.insert(lanes[li].index);
        }
        if (set.empty())
            throw adas::error(net.file().string() + ": no lane of edge '" + edge_of(i).id + "' leads on along the route "
                              "(check the route with vehicle::check_route first)");
        allowed[i].assign(set.begin(), set.end());
    }

    route_path path;
    int entry = start_lane;
    {
        // a lane that is not there or closed to the vehicle: the nearest usable one
        std::vector<int> usable;
        for (std::size_t li : edge_of(0).lanes)
            if (lanes[li].drivable) usable.push_back(lanes[li].index);
        if (std::find(usable.begin(), usable.end(), entry) == usable.end()) {
            int best = usable.front();
            for (int u : usable)
                if (std::abs(u - entry) < std::abs(best - entry)) best = u;
            entry = best;
        }
    }

    for (std::size_t i = 0; i < n; ++i) {
        const net_edge& edge = edge_of(i);
        leg_plan lp;
        lp.edge = legs[i].edge;
        lp.allowed = allowed[i];
        lp.entry_lane = entry;

        // The lane to leave by: the nearest one that continues the route; of two as near, the one whose
        // connection lands in a lane that continues the route after the next edge too, then the rightmost.
        const net_connection* next = nullptr;
        auto connection_from = [&](int lane_index) -> const net_connection* {
            const net_connection* best = nullptr;
            int best_d = std::numeric_limits<int>::max();
            for (const net_connection* c : net.connections_between(edge, edge_of(i + 1))) {
                if (lanes[c->from_lane].index != lane_index) continue;
                const int d = distance_to(lanes[c->to_lane].index, allowed[i + 1]);
                if (d < best_d || (d == best_d && lanes[c->to_lane].index < lanes[best->to_lane].index)) {
                    best = c;
                    best_d = d;
                }
            }
            return best;
        };
        int target = -1, target_score = std::numeric_limits<int>::max();
        for (int a : lp.allowed) {
            int score = 4 * std::abs(a - entry);
            if (i + 1 < n) {
                const net_connection* c = connection_from(a);
                score += c ? std::min(distance_to(lanes[c->to_lane].index, allowed[i + 1]), 3) : 3;
            }
            if (score < target_score) {
                target = a;
                target_score = score;
            }
        }
        lp.exit_lane = target;
        if (i + 1 < n) {
            next = connection_from(target);
            lp.dir = next->dir;
        }

        const std::size_t entry_li = *lane_of(net, edge, entry);
        const net_lane& entry_lane = lanes[entry_li];
        const double len = entry_lane.length_m;
        const int changes = std::abs(target - entry);
        const int step = target > entry ? 1 : -1;
        double per = 0.0;
        if (changes > 0) {
            // Lane changes finish lane_change margin before the stop line, with one change length to spare when
            // there is room; on a short edge as early as possible (after the start position on the first edge).
            const double s_min = i == 0 ? std::clamp(start_pos_m, 0.0, len) : 0.0;
            const double s_max = len - rules.margin_m;
            const double lc = std::max(rules.min_length_m, rules.time_s * rules.speed_factor * entry_lane.speed_mps);
            const double need = changes * lc;
            if (s_max - s_min >= need) {
                lp.change_begin_m = std::max(s_min, s_max - need - lc);
                per = lc;
            } else {
                lp.squeezed = true;
                lp.change_begin_m = s_min;
                per = std::max(s_max - s_min, 0.0) / changes;
                if (per < 10.0) per = std::max((len - s_min) / changes, 1.0); // not even 10 m each: up to the stop line
                path.notes_.push_back("edge '" + edge.id + "' (" + metres(len) + ") is too short for " +
                                      std::to_string(changes) + " lane change(s) of " + metres(lc) + " from lane " +
                                      std::to_string(entry) + " to " + std::to_string(target) + " finished " +
                                      metres(rules.margin_m) + " before its end: they begin at " +
                                      metres(lp.change_begin_m) + " and take " + metres(per) + " each (finished " +
                                      metres(std::max(len - lp.change_begin_m - changes * per, 0.0)) +
                                      " before the stop line)");
            }
            lp.change_end_m = lp.change_begin_m + changes * per;
            for (int k = 1; k < changes; ++k) {
                const auto mid = lane_of(net, edge, entry + k * step);
                if (mid && !lanes[*mid].drivable)
                    path.notes_.push_back("edge '" + edge.id + "': the lane change from lane " + std::to_string(entry) +
                                          " to " + std::to_string(target) + " crosses lane " +
                                          std::to_string(entry + k * step) + ", which the vehicle class may not use");
            }
        }

        auto add_piece = [&](path_piece::kind what, std::size_t lane, double speed, bool turn, double begin) {
            if (path.stations_.empty() || path.stations_.back() <= begin + 1e-9) return;
            path_piece pc;
            pc.what = what;
            pc.begin_m = begin;
            pc.end_m = path.stations_.back();
            pc.lane = lane;
            pc.leg = i;
            pc.speed_mps = speed;
            pc.turn = turn;
            path.pieces_.push_back(pc);
        };
        auto here = [&] { return path.stations_.empty() ? 0.0 : path.stations_.back(); };
        // A stretch a .. b of a lane: its end points and the shape's points between them.
        auto lane_stretch = [&](std::size_t li, double a, double b) {
            const net_lane& lane = lanes[li];
            const double begin = here();
            path.append(lane_point(lane, a));
            double along = 0.0;
            for (std::size_t k = 1; k + 1 < lane.shape.size(); ++k) {
                along += (lane.shape[k] - lane.shape[k - 1]).norm();
                if (along > a && along < b) path.append(lane.shape[k]);
            }
            path.append(lane_point(lane, b));
            add_piece(path_piece::kind::lane, li, lane.speed_mps, false, begin);
        };

        if (changes == 0) {
            lane_stretch(entry_li, 0.0, len);
        } else {
            if (lp.change_begin_m > 0) lane_stretch(entry_li, 0.0, lp.change_begin_m);
            std::size_t from = entry_li;
            double s = lp.change_begin_m; // along the entry lane; other lanes by the same fraction of their length
            for (int k = 1; k <= changes; ++k) {
                const std::size_t to = *lane_of(net, edge, entry + k * step);
                const double fa = lanes[from].length_m / len, fb = lanes[to].length_m / len;
                const double begin = here();
                if (path.points_.empty()) path.append(lane_point(lanes[from], s * fa));
                const int samples = std::max(1, static_cast<int>(std::ceil(per / 1.0)));
                for (int j = 1; j <= samples; ++j) {
                    const double u = static_cast<double>(j) / samples, sj = s + u * per;
                    const vec2 pa = lane_point(lanes[from], sj * fa), pb = lane_point(lanes[to], sj * fb);
                    const double w = 0.5 * (1.0 - std::cos(std::numbers::pi * u)); // lateral: half a cosine wave
                    path.append(pa + w * (pb - pa));
                }
                add_piece(path_piece::kind::lane_change, to, std::min(lanes[from].speed_mps, lanes[to].speed_mps), false, begin);
                from = to;
                s += per;
            }
            const double f = lanes[from].length_m / len;
            if (s * f < lanes[from].length_m - 1e-6) lane_stretch(from, s * f, lanes[from].length_m);
        }
        if (next) {
            for (std::size_t v : next->via) {
                const double begin = here();
                for (const vec2& p : lanes[v].shape) path.append(p);
                add_piece(path_piece::kind::internal, v, lanes[v].speed_mps, next->turn(), begin);
            }
            if (next->turn()) path.turn_ends_.push_back(here());
            entry = lanes[next->to_lane].index;
        }
        path.legs_.push_back(std::move(lp));
    }
    path.finish();
    return path;
}

void route_path::append(const vec2& p)
{
    // points closer than 10 cm (an internal lane ends where the next lane begins, give or take centimetres) are
    // dropped: a segment that short has no useful direction
    if (!points_.empty() && (p - points_.back()).norm() < 0.1) return;
    stations_.push_back(points_.empty() ? 0.0 : stations_.back() + (p - points_.back()).norm());
    points_.push_back(p);
}

void route_path::finish()
{
    if (points_.size() < 2) throw adas::error("the route's path has no length (a route of one edge shorter than 10 cm?)");
    // the last piece ends at the last point (a dropped point may have left it a little short)
    pieces_.back().end_m = length();
    for (std::size_t k = 1; k < pieces_.size(); ++k) pieces_[k].begin_m = pieces_[k - 1].end_m;
    // Curvature at every metre: the change of the chord direction (over ±1 m, so that a short segment's direction
    // does not count) over ±3 m.
    const auto count = static_cast<std::size_t>(std::floor(length())) + 1;
    curvature_.resize(count);
    auto chord = [&](double s) {
        const vec2 d = point_at(s + 1.0) - point_at(s - 1.0);
        return std::atan2(d.y(), d.x());
    };
    for (std::size_t k = 0; k < count; ++k) {
        const double s = static_cast<double>(k);
        curvature_[k] = wrap(chord(s + 3.0) - chord(s - 3.0)) / 6.0;
    }
}

std::size_t route_path::segment_at(double s) const
{
    const auto it = std::upper_bound(stations_.begin(), stations_.end(), s);
    const auto i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - stations_.begin() - 1, 0));
    return std::min(i, points_.size() - 2);
}

vec2 route_path::point_at(double s) const
{
    const std::size_t i = segment_at(s);
    const vec2 d = points_[i + 1] - points_[i];
    const double len = stations_[i + 1] - stations_[i];
    return points_[i] + d * ((s - stations_[i]) / len); // beyond the ends: the end segments extended
}

double route_path::heading_at(double s) const
{
    const std::size_t i = segment_at(s);
    const vec2 d = points_[i + 1] - points_[i];
    return std::atan2(d.y(), d.x());
}

double route_path::curvature_at(double s) const
{
    if (!(s >= 0) || s > length()) return 0.0;
    const auto k = static_cast<std::size_t>(s);
    if (k + 1 >= curvature_.size()) return curvature_.back();
    const double f = s - static_cast<double>(k);
    return curvature_[k] + f * (curvature_[k + 1] - curvature_[k]);
}

const path_piece& route_path::piece_at(double s) const
{
    const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s,
                                     [](double v, const path_piece& p) { return v < p.begin_m; });
    return it == pieces_.begin() ? pieces_.front() : *(it - 1);
}

path_projection route_path::project(const vec2& p, double from_m, double to_m) const
{
    const double from = std::clamp(from_m, 0.0, length());
    const double to = std::clamp(to_m, from, length());
    path_projection best;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = segment_at(from), last = segment_at(to); i <= last; ++i) {
        const vec2 a = points_[i], d = points_[i + 1] - a;
        const double len = stations_[i + 1] - stations_[i];
        const double s = std::clamp(stations_[i] + (p - a).dot(d) / len, std::max(from, stations_[i]), std::min(to, stations_[i + 1]));
        const vec2 q = a + d * ((s - stations_[i]) / len);
        const double d2 = (p - q).squaredNorm();
        if (d2 < best_d2) {
            best_d2 = d2;
            best.station_m = s;
            best.offset_m = cross(d / len, p - q);
        }
    }
    return best;
}

int route_path::turns_before(double s) const
{
    return static_cast<int>(std::upper_bound(turn_ends_.begin(), turn_ends_.end(), s) - turn_ends_.begin());
}

} // namespace adas::driver
