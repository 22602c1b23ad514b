#pragma once
/// The part of SUMO's client API that the traffic tool uses, behind one interface with two implementations:
/// libsumo (SUMO inside this process) and libtraci (a `sumo` or `sumo-gui` process driven over TraCI). Both libraries
/// ship the same API in different namespaces (libsumo:: and libtraci::); they are compiled in separate translation
/// units from one source (src/sumo_api_impl.inc), so one binary can hold both (docs/traffic.md, "Backends").
///
/// Every call may throw adas::error (SUMO's TraCIException, with the call named); libsumo is one simulation per
/// process, so at most one libsumo-backed sumo_api may be started at a time.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace adas::traffic {

/// Which SUMO client library talks to the simulation.
enum class backend_kind {
    libsumo, ///< SUMO runs inside this process (fastest; no GUI)
    libtraci ///< SUMO runs as a child process (`sumo` or `sumo-gui`) over a local TraCI socket
};
/// "libsumo" / "libtraci".
std::string_view to_string(backend_kind k) noexcept;
/// Parses "libsumo" or "libtraci" (also "traci"); throws adas::error listing the choices otherwise.
backend_kind backend_from_string(std::string_view text);

/// The closest leader ahead of a vehicle along its route (vehicle.getLeader).
struct leader_info {
    std::string id;
    double gap = 0;   ///< SUMO's value: leader's back to this vehicle's front, minus this vehicle's minGap [m]
};

/// One traffic light ahead of a vehicle along its route (vehicle.getNextTLS).
struct next_tls_info {
    std::string id;
    int link_index = 0;
    double distance = 0; ///< to the stop line [m]
    char state = 'O';    ///< the link's signal: G g y Y r R u o O s
};

/// One link of a lane into the junction at its end (lane.getLinks).
struct next_link_info {
    std::string approached_lane; ///< the lane after the junction
    bool has_priority = true;    ///< the link is major (no need to yield)
    bool is_open = true;         ///< SUMO would let a vehicle arriving now pass (no foe it must yield to)
    bool has_foe = false;        ///< a foe approaches the junction now
    double internal_length = 0;  ///< length of the link's internal lanes [m]
    char state = 'M';            ///< SUMO's link state (M, m, =, s, w, G, g, y, r, ...)
    char dir = 's';              ///< s, l, r, L, R, t
};

/// A position on the road network (simulation.convertRoad).
struct road_position {
    std::string edge;
    double pos = 0;
    int lane = 0;
};

/// What the vehicles on the roads add up to (edge.getLastStepVehicleNumber and getLastStepMeanSpeed over every
/// normal and internal edge): vehicles on a lane, and the sum of their speeds.
struct road_traffic {
    int vehicles = 0;
    double speed_sum = 0; ///< [m/s], summed over those vehicles
};

/// A planar position in network coordinates [m].
struct position_2d {
    double x = 0, y = 0;
};

/// The SUMO calls of the traffic tool. Names follow SUMO's (domain.getX → domain_x).
class sumo_api {
public:
    virtual ~sumo_api() = default;

    /// Which library this is.
    virtual backend_kind kind() const noexcept = 0;
    /// Starts SUMO with `command` (command[0] is the binary: libtraci runs it, libsumo ignores it).
    virtual void start(const std::vector<std::string>& command) = 0;
    /// Ends the simulation (and the process, for libtraci). Never throws; safe to call twice.
    virtual void close() noexcept = 0;
    /// True between start() and close().
    virtual bool is_open() const noexcept = 0;

    /// simulation.step(t): runs SUMO steps until its time reaches t [s].
    virtual void step_to(double t) = 0;
    /// simulation.getTime [s].
    virtual double time() = 0;
    /// simulation.getDeltaT [s].
    virtual double delta_t() = 0;
    /// simulation.getCollidingVehiclesIDList: the vehicles in a collision in the last step (both parties).
    /// (simulation.getCollisions would say more, but libtraci 1.15 answers it with an empty list.)
    virtual std::vector<std::string> colliding_vehicles() = 0;
    /// simulation.getStartingTeleportNumber of the last step.
    virtual int starting_teleports() = 0;
    /// simulation.convertRoad for a vehicle class: the nearest road position, however far (may be a junction's
    /// internal lane).
    virtual road_position convert_road(double x, double y, const std::string& vclass) = 0;
    /// simulation.convert2D: the point of a road position.
    virtual position_2d convert_2d(const std::string& edge, double pos, int lane) = 0;

    /// edge.getIDList (normal and internal edges).
    virtual std::vector<std::string> edge_ids() = 0;
    /// Prepares road_traffic_totals (libtraci: forgets the vehicles subscribed to).
    virtual void subscribe_road_traffic() = 0;
    /// The vehicles on a lane (not teleporting) after the last step and the sum of their speeds, in
    /// vehicle.getIDList's order: the same bits from both backends.
    virtual road_traffic road_traffic_totals() = 0;
    /// lane.getMaxSpeed [m/s].
    virtual double lane_max_speed(const std::string& lane) = 0;
    /// lane.getLength [m].
    virtual double lane_length(const std::string& lane) = 0;
    /// route.getIDList.
    virtual std::vector<std::string> route_ids() = 0;
    /// route.getEdges.
    virtual std::vector<std::string> route_edges(const std::string& route) = 0;
    /// route.add.
    virtual void add_route(const std::string& id, const std::vector<std::string>& edges) = 0;
    /// vehicletype.getIDList.
    virtual std::vector<std::string> vehicle_type_ids() = 0;
    /// vehicletype.getMinGap [m].
    virtual double vehicle_type_min_gap(const std::string& type) = 0;
    /// vehicletype.getVehicleClass ("passenger", "truck", ...).
    virtual std::string vehicle_type_class(const std::string& type) = 0;
    /// Defines vehicle type `id` as a copy of SUMO's DEFAULT_VEHTYPE with these values (vehicletype.copy and setters):
    /// length, width, minGap [m], accel, decel, emergencyDecel [m/s²], maxSpeed [m/s], sigma 0, speed factor 1.
    virtual void define_vehicle_type(const std::string& id, double length, double width, double min_gap, double accel,
                                     double decel, double emergency_decel, double max_speed) = 0;

    /// vehicle.getIDCount: vehicles in the network (not those still waiting to be inserted).
    virtual int vehicle_count() = 0;
    /// vehicle.getIDList.
    virtual std::vector<std::string> vehicle_ids() = 0;
    /// vehicle.add with depart "now".
    virtual void add_vehicle(const std::string& id, const std::string& route, const std::string& type,
                             const std::string& depart_lane, const std::string& depart_pos,
                             const std::string& depart_speed) = 0;
    /// vehicle.remove.
    virtual void remove_vehicle(const std::string& id) = 0;
    /// vehicle.moveToXY(id, "", -1, x, y, angle [deg, 0 = north, clockwise], keep_route, match_threshold).
    virtual void move_to_xy(const std::string& id, double x, double y, double angle_deg, int keep_route,
                            double match_threshold) = 0;
    /// vehicle.getLeader within `range`; empty when there is none.
    virtual std::optional<leader_info> leader(const std::string& id, double range) = 0;
    /// vehicle.getNextTLS, nearest first.
    virtual std::vector<next_tls_info> next_tls(const std::string& id) = 0;
    /// lane.getLinks: the links from the end of `lane` into the junction.
    virtual std::vector<next_link_info> lane_links(const std::string& lane) = 0;
    /// vehicle.getRoute: the edges of its route now (SUMO replaces it when a remote-controlled vehicle leaves it).
    virtual std::vector<std::string> vehicle_route(const std::string& id) = 0;
    /// vehicle.setRoute: the first edge must be the one it is on (on a junction: the one it came from).
    virtual void set_route(const std::string& id, const std::vector<std::string>& edges) = 0;
    /// vehicle.getDrivingDistance to `pos` on `edge` along its route [m]; negative when not on the route ahead.
    virtual double driving_distance(const std::string& id, const std::string& edge, double pos) = 0;
    /// vehicle.getLaneID ("" while not on a lane).
    virtual std::string lane_id(const std::string& id) = 0;
    /// vehicle.getPosition.
    virtual position_2d position(const std::string& id) = 0;
    /// vehicle.getSpeed [m/s].
    virtual double speed(const std::string& id) = 0;
    /// vehicle.getAngle [deg, 0 = north, clockwise].
    virtual double angle(const std::string& id) = 0;
    /// vehicle.getTypeID.
    virtual std::string vehicle_type(const std::string& id) = 0;
    /// vehicletype.getLength [m].
    virtual double vehicle_type_length(const std::string& type) = 0;
    /// trafficlight.getIDList.
    virtual std::vector<std::string> traffic_light_ids() = 0;
    /// trafficlight.getRedYellowGreenState: one character per link of the light (r, y, g, G, s, u, o, O).
    virtual std::string traffic_light_state(const std::string& id) = 0;
};

/// A not yet started sumo_api of the given kind.
std::unique_ptr<sumo_api> make_sumo_api(backend_kind kind);

} // namespace adas::traffic
