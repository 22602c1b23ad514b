#pragma once
/// The path of a driver that drives a route (docs/driver.md "Route mode"): for every edge of the route the lanes
/// that lead on to the next edge (the lane plan), the lane changes placed before the junction, and the chosen
/// lanes' centre lines joined through the junctions' internal lanes into one polyline with arc-length stations.
/// Geometry only: where the vehicle is on it (projection near a station), what lies ahead (curvature, speed
/// limits, turns, the end); the controller that drives along it is driver_model.
#include <cstddef>
#include <string>
#include <vector>

#include "adas/vehicle/road_network.h"

namespace adas::driver {

using vehicle::vec2;

/// How lane changes are placed on an edge (driver_params has the same values).
struct lane_change_rules {
    double time_s = 3.0;        ///< a change takes this long at the planning speed ...
    double min_length_m = 25.0; ///< ... but is at least this long
    double margin_m = 15.0;     ///< and is finished this far before the stop line (the end of the edge's lane)
    double speed_factor = 1.0;  ///< planning speed = speed_factor × the lane's speed limit
};

/// The lane plan of one edge of the route.
struct leg_plan {
    std::size_t edge = 0;           ///< index into road_network::edges()
    std::vector<int> allowed;       ///< SUMO lane indices that continue the route (on the last edge: every drivable one)
    int entry_lane = 0;             ///< SUMO index of the lane driven into the edge ...
    int exit_lane = 0;              ///< ... and of the lane it is left by (they differ: lane changes)
    double change_begin_m = 0.0;    ///< where the lane changes begin and end, along the entry lane (equal: none)
    double change_end_m = 0.0;
    char dir = 0;                   ///< SUMO direction of the connection to the next edge (0 on the last edge)
    bool squeezed = false;          ///< the edge was too short to place the changes by the rules (see notes())
};

/// A piece of the path: a stretch of one lane, a lane change, or an internal lane through a junction.
struct path_piece {
    enum class kind { lane, lane_change, internal };
    kind what = kind::lane;
    double begin_m = 0.0, end_m = 0.0; ///< stations on the path
    std::size_t lane = 0;              ///< index into road_network::lanes() (a change: the lane it goes to)
    std::size_t leg = 0;               ///< the route edge it belongs to (an internal lane: the edge it leaves)
    double speed_mps = 0.0;            ///< the lane's speed limit (a change: the lower of its two lanes)
    bool turn = false;                 ///< an internal lane of a connection that turns (SUMO dir other than s)
};

/// A position seen from the path.
struct path_projection {
    double station_m = 0.0; ///< of the nearest point of the path
    double offset_m = 0.0;  ///< the position left of the path there (negative: right)
};

/// The path of a route on a network, planned for a vehicle starting on a given lane of the route's first edge.
class route_path {
public:
    /// Plans `legs` (from vehicle::check_route) on `net` for a vehicle in lane `start_lane` (SUMO index; a lane
    /// that does not exist or is closed to the vehicle class is replaced by the nearest usable one) at
    /// `start_pos_m` along the first edge. The path starts at the beginning of that lane. Edges too short for the
    /// rules' lane changes get them as early as possible, with a note.
    static route_path plan(const vehicle::road_network& net, const std::vector<vehicle::route_leg>& legs, int start_lane,
                           double start_pos_m, const lane_change_rules& rules);

    /// Total length [m] (the last station).
    double length() const noexcept { return stations_.back(); }
    /// The polyline and its stations (arc length from the start).
    const std::vector<vec2>& points() const noexcept { return points_; }
    const std::vector<double>& stations() const noexcept { return stations_; }
    /// The pieces in path order, contiguous from 0 to length().
    const std::vector<path_piece>& pieces() const noexcept { return pieces_; }
    /// The lane plan, one per route edge.
    const std::vector<leg_plan>& legs() const noexcept { return legs_; }
    /// What the plan could not do by the rules, one sentence each (e.g. a lane change squeezed into a short edge).
    const std::vector<std::string>& notes() const noexcept { return notes_; }

    /// The point at station s; before 0 and beyond length() the path goes on straight along its first/last segment.
    vec2 point_at(double s) const;
    /// The direction of the path at station s [rad, 0 = +x, counter-clockwise].
    double heading_at(double s) const;
    /// The curvature at station s [1/m, left turn positive]: the change of heading over ±4 m (0 beyond the ends).
    double curvature_at(double s) const;
    /// The piece at station s (the first before 0, the last beyond the end).
    const path_piece& piece_at(double s) const;
    /// Projects p onto the path between stations from_m and to_m: the nearest point there (of equally near ones
    /// the lowest station). A search window around the last station keeps the projection from jumping to another
    /// part of the path that passes close by (the same junction crossed twice, overlapping internal lanes).
    path_projection project(const vec2& p, double from_m, double to_m) const;
    /// Junction turns (connections with a direction other than straight) whose internal lanes end at or before s.
    int turns_before(double s) const;
    /// Junction turns on the whole path.
    int turns() const noexcept { return static_cast<int>(turn_ends_.size()); }

private:
    std::size_t segment_at(double s) const;
    void append(const vec2& p);
    void finish();

    std::vector<vec2> points_;
    std::vector<double> stations_;
    std::vector<path_piece> pieces_;
    std::vector<leg_plan> legs_;
    std::vector<std::string> notes_;
    std::vector<double> turn_ends_;
    std::vector<double> curvature_; ///< at every metre of station
};

/// The edge ids of a route as SUMO writes them (separated by spaces; tabs and newlines count as spaces).
std::vector<std::string> split_route(const std::string& text);

/// Where a position is on an edge: its nearest drivable lane (SUMO index), the position along that lane and the
/// distance from its centre line.
struct lane_position {
    int lane = 0;
    double pos_m = 0.0;
    double distance_m = 0.0;
};
/// The drivable lane of `edge` whose centre line is nearest to p.
lane_position locate_on_edge(const vehicle::road_network& net, const vehicle::net_edge& edge, const vec2& p);

} // namespace adas::driver
