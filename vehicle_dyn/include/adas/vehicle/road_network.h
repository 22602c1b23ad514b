#pragma once
/// The lanes of a SUMO network (.net.xml): every edge's lanes with centre-line shape and width, internal junction
/// lanes included, in the net's own coordinates (with netconvert --offset.disable-normalization these are the
/// source coordinates that SUMO, the ODE vehicle and the scenario share). x and y are the plan; z (the shapes' third
/// coordinate, 0 where a point has none) is kept per point as the lane's elevation (grades and crests of OpenDRIVE
/// imports, nodes with z). Lengths and positions along a lane are measured in the plan (x, y).
#include <cstddef>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace pugi {
class xml_node;
}

namespace adas::vehicle {

using vec2 = Eigen::Vector2d;

/// One lane.
struct net_lane {
    std::string id;         ///< e.g. "main_e0_0"
    std::size_t edge = 0;   ///< index into road_network::edges()
    int index = 0;          ///< SUMO lane index: 0 is the rightmost lane of its edge
    double width_m = 3.2;   ///< SUMO's default when the net gives none
    std::vector<vec2> shape; ///< centre line in driving direction (at least two distinct points)
    std::vector<double> elevation; ///< z of each point of `shape` [m] (0 where the net gives none)
    bool drivable = true;   ///< open to the vehicle's SUMO class (allow/disallow)
    double length_m = 0;    ///< length of `shape` in the plan (x, y; SUMO's own length attribute includes z)
    double speed_mps = 13.89; ///< the lane's speed limit (SUMO's attribute `speed`)
    std::vector<std::size_t> links; ///< indices into road_network::connections() of the connections leaving this lane
};

/// A connection: which lane of an edge leads into which lane of the next edge through the junction, and the
/// internal lane that carries a vehicle across (`<connection from to fromLane toLane via dir state>` of a normal
/// edge; connections between internal lanes are folded into `via`).
struct net_connection {
    std::size_t from_lane = 0;        ///< index into road_network::lanes()
    std::size_t to_lane = 0;          ///< index into road_network::lanes() (a lane of a normal edge)
    std::vector<std::size_t> via;     ///< the internal lanes crossed, in order (empty: none, e.g. a dead-end net)
    char dir = 's';                   ///< SUMO's direction: s straight, l/r left/right, L/R partly, t turnaround
    char state = 'M';                 ///< SUMO's link state: M/m major/minor (priority), = all-way, s stop, O/o off, G/g/y/r TLS
    bool turn() const noexcept { return dir != 's'; } ///< any direction but straight
};

/// One edge (road section in one direction) or internal junction edge.
struct net_edge {
    std::string id;
    std::string from, to;            ///< junction ids (empty for internal edges)
    bool internal = false;           ///< function="internal": a lane through a junction
    std::vector<std::size_t> lanes;  ///< indices into road_network::lanes(), by SUMO index (rightmost first)
};

/// A pose on the ground.
struct pose2 {
    double x_m = 0, y_m = 0;
    double yaw_rad = 0; ///< 0 = +x (east), counter-clockwise
    double z_m = 0;     ///< height of the ground there (the lane's elevation; 0 on a flat net) [m]
};

/// The parsed network.
class road_network {
public:
    /// Reads `file` (a SUMO .net.xml). `vclass` decides which lanes are drivable (SUMO vehicle class such as
    /// "passenger" or "truck"); walking areas and crossings are skipped. Throws adas::error with file:line on a
    /// missing file, bad XML, or a lane without a usable shape.
    static road_network load(const std::filesystem::path& file, const std::string& vclass = "passenger");

    /// The file read, its edges (normal and internal) and all their lanes.
    const std::filesystem::path& file() const noexcept { return file_; }
    const std::vector<net_edge>& edges() const noexcept { return edges_; }
    const std::vector<net_lane>& lanes() const noexcept { return lanes_; }
    /// The edge with this id, or nullptr.
    const net_edge* find_edge(const std::string& id) const;
    /// The lane `index` of `edge_id`; throws adas::error naming the edges or lane indices there are.
    const net_lane& lane(const std::string& edge_id, int index) const;
    /// Every connection between normal edges (dead-end and internal-to-internal ones left out).
    const std::vector<net_connection>& connections() const noexcept { return connections_; }
    /// True when some lane point has a z other than 0 (the road is not the plane z = 0).
    bool has_elevation() const noexcept { return has_elevation_; }
    /// The index of `edge` in edges().
    std::size_t edge_index(const net_edge& edge) const noexcept { return static_cast<std::size_t>(&edge - edges_.data()); }
    /// True when some drivable lane of edge `from` connects to a drivable lane of edge `to`.
    bool connected(const net_edge& from, const net_edge& to) const;
    /// The connections from drivable lanes of `from` to drivable lanes of `to`, by from-lane index.
    std::vector<const net_connection*> connections_between(const net_edge& from, const net_edge& to) const;
    /// The point `pos_m` along the lane's centre line (from its start), its height and the lane's heading there.
    /// Throws adas::error when pos_m is outside 0 .. length.
    pose2 lane_pose(const net_lane& lane, double pos_m) const;

private:
    void read_connections(const pugi::xml_node& root);

    std::filesystem::path file_;
    std::vector<net_edge> edges_;
    std::vector<net_lane> lanes_;
    std::vector<net_connection> connections_;
    std::map<std::string, std::size_t> edge_index_;
    bool has_elevation_ = false;
};

/// An edge of a route with how the route leaves it.
struct route_leg {
    std::size_t edge = 0;      ///< index into road_network::edges()
    char dir = 0;              ///< direction of the connection to the next edge (0 on the last)
};

/// Checks a route (normal edge ids in driving order) on `net`: every edge exists and has a drivable lane, and each
/// edge connects to the next through drivable lanes. Returns the legs; throws adas::error naming the first unknown
/// edge or broken pair and what the edge does connect to.
std::vector<route_leg> check_route(const road_network& net, const std::vector<std::string>& edges);
/// Junction turns of a route (connections with a direction other than straight).
int route_turns(const std::vector<route_leg>& legs);
/// Length of a route: the lane-0 lengths of its edges plus the internal lanes between them [m].
double route_length(const road_network& net, const std::vector<route_leg>& legs);

/// Length of a polyline.
double polyline_length(const std::vector<vec2>& points);
/// The polyline moved sideways by `offset_m` (positive = to the left of its direction), corners mitred (limited
/// to 4× the offset at very sharp corners).
std::vector<vec2> offset_polyline(const std::vector<vec2>& points, double offset_m);

} // namespace adas::vehicle
