// One implementation of adas::traffic::sumo_api for either SUMO client library. Included by libsumo_api.cpp and
// libtraci_api.cpp after they have included <libsumo/libsumo.h> or <libsumo/libtraci.h> and defined
//   SUMO_NS             the library's namespace (libsumo or libtraci)
//   SUMO_IMPL           the implementation class name
//   SUMO_KIND           the backend_kind enumerator
//   SUMO_SELECT(label)  makes this instance's connection the current one (libtraci; empty for libsumo)
//   SUMO_START_RETRIES  how many seconds to wait for the SUMO process to listen (libtraci)
//   SUMO_BEFORE_START() what to do before starting (libtraci: ignore SIGPIPE)
// The two headers cannot meet in one translation unit (they share include guards), hence the two files.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "adas/core/error.h"
#include "adas/traffic/sumo_api.h"

namespace adas::traffic {
namespace {

/// Runs a SUMO call, turning its exceptions into adas::error naming the call.
template <class F>
auto checked(const char* call, F&& f) -> decltype(f())
{
    try {
        return f();
    } catch (const adas::error&) {
        throw;
    } catch (const std::exception& e) {
        throw adas::error(std::string("SUMO ") + call + ": " + e.what());
    }
}

#if !SUMO_IN_PROCESS
/// The number in a subscription result (libtraci delivers a double as TraCIDouble, an int as TraCIInt).
double value_of(const libsumo::TraCIResult& r)
{
    if (const auto* d = dynamic_cast<const libsumo::TraCIDouble*>(&r)) return d->value;
    if (const auto* i = dynamic_cast<const libsumo::TraCIInt*>(&r)) return i->value;
    throw adas::error("SUMO subscription: a vehicle's speed is not a number (" + r.getString() + ")");
}
#endif

class SUMO_IMPL final : public sumo_api {
public:
    SUMO_IMPL() : label_("adas-traffic-" + std::to_string(++instances_)) {}
    ~SUMO_IMPL() override { close(); }

    backend_kind kind() const noexcept override { return backend_kind::SUMO_KIND; }

    void start(const std::vector<std::string>& command) override
    {
        if (open_) throw adas::error("SUMO is already started by this traffic simulation (close it first)");
        SUMO_BEFORE_START();
        // SUMO and libtraci print progress ("Retrying in 1 second") on stdout; a tool's stdout may be the
        // machine-readable output of its caller (bench_traffic's JSON), so it goes to stderr meanwhile (the sumo
        // child inherits that too).
        std::fflush(stdout);
        const int saved_stdout = ::dup(1);
        ::dup2(2, 1);
        try {
            checked("simulation.start", [&] {
                ::SUMO_NS::Simulation::start(command, -1, SUMO_START_RETRIES, label_);
                return 0;
            });
        } catch (...) {
            std::fflush(stdout);
            ::dup2(saved_stdout, 1);
            ::close(saved_stdout);
            throw;
        }
        std::fflush(stdout);
        ::dup2(saved_stdout, 1);
        ::close(saved_stdout);
        open_ = true;
    }

    void close() noexcept override
    {
        if (!open_) return;
        open_ = false;
        try {
            SUMO_SELECT(label_);
            ::SUMO_NS::Simulation::close();
        } catch (...) {
            // closing a simulation whose process already died: nothing left to release
        }
    }

    bool is_open() const noexcept override { return open_; }

    void step_to(double t) override
    {
        select();
        checked("simulation.step", [&] { ::SUMO_NS::Simulation::step(t); return 0; });
    }
    double time() override { select(); return checked("simulation.getTime", [] { return ::SUMO_NS::Simulation::getTime(); }); }
    double delta_t() override
    {
        select();
        return checked("simulation.getDeltaT", [] { return ::SUMO_NS::Simulation::getDeltaT(); });
    }
    std::vector<std::string> colliding_vehicles() override
    {
        select();
        return checked("simulation.getCollidingVehiclesIDList",
                       [] { return ::SUMO_NS::Simulation::getCollidingVehiclesIDList(); });
    }
    int starting_teleports() override
    {
        select();
        return checked("simulation.getStartingTeleportNumber",
                       [] { return ::SUMO_NS::Simulation::getStartingTeleportNumber(); });
    }
    road_position convert_road(double x, double y, const std::string& vclass) override
    {
        select();
        return checked("simulation.convertRoad", [&] {
            const auto r = ::SUMO_NS::Simulation::convertRoad(x, y, false, vclass);
            return road_position{r.edgeID, r.pos, r.laneIndex};
        });
    }

    position_2d convert_2d(const std::string& edge, double pos, int lane) override
    {
        select();
        return checked("simulation.convert2D", [&] {
            const auto p = ::SUMO_NS::Simulation::convert2D(edge, pos, lane);
            return position_2d{p.x, p.y};
        });
    }

    std::vector<std::string> edge_ids() override
    {
        select();
        return checked("edge.getIDList", [] { return ::SUMO_NS::Edge::getIDList(); });
    }
    // The vehicles on a lane and their speeds, summed in vehicle.getIDList's order by both backends (so that they
    // give bit-identical totals). libsumo reads each vehicle directly, in this process: cheaper than two
    // subscriptions per lane, which SUMO serves for every lane of the net at every step (1.4 ms of 2.6 per step in
    // the city with 200 vehicles). libtraci subscribes each vehicle once, when it first appears, so that a step
    // costs two round trips, not two per vehicle.
    void subscribe_road_traffic() override { known_.clear(); }
    road_traffic road_traffic_totals() override
    {
        select();
        return checked("vehicle speeds", [&] {
            road_traffic out;
            const auto ids = ::SUMO_NS::Vehicle::getIDList();
#if SUMO_IN_PROCESS
            for (const auto& id : ids) {
                if (::SUMO_NS::Vehicle::getLaneID(id).empty()) continue; // teleporting
                out.vehicles += 1;
                out.speed_sum += ::SUMO_NS::Vehicle::getSpeed(id);
            }
#else
            for (const auto& id : ids)
                if (known_.insert(id).second)
                    ::SUMO_NS::Vehicle::subscribe(id, {libsumo::VAR_LANE_ID, libsumo::VAR_SPEED});
            if (known_.size() > 2 * ids.size() + 64) { // forget the vehicles that have left
                std::set<std::string> now(ids.begin(), ids.end());
                known_.swap(now);
            }
            const auto results = ::SUMO_NS::Vehicle::getAllSubscriptionResults();
            for (const auto& id : ids) {
                const auto r = results.find(id);
                if (r == results.end()) continue;
                const auto lane = r->second.find(libsumo::VAR_LANE_ID);
                const auto speed = r->second.find(libsumo::VAR_SPEED);
                if (lane == r->second.end() || speed == r->second.end() || lane->second->getString().empty()) continue;
                out.vehicles += 1;
                out.speed_sum += value_of(*speed->second);
            }
#endif
            return out;
        });
    }
    double lane_max_speed(const std::string& lane) override
    {
        select();
        return checked("lane.getMaxSpeed", [&] { return ::SUMO_NS::Lane::getMaxSpeed(lane); });
    }
    double lane_length(const std::string& lane) override
    {
        select();
        return checked("lane.getLength", [&] { return ::SUMO_NS::Lane::getLength(lane); });
    }
    std::vector<std::string> route_ids() override
    {
        select();
        return checked("route.getIDList", [] { return ::SUMO_NS::Route::getIDList(); });
    }
    std::vector<std::string> route_edges(const std::string& route) override
    {
        select();
        return checked("route.getEdges", [&] { return ::SUMO_NS::Route::getEdges(route); });
    }
    void add_route(const std::string& id, const std::vector<std::string>& edges) override
    {
        select();
        checked("route.add", [&] { ::SUMO_NS::Route::add(id, edges); return 0; });
    }
    std::vector<std::string> vehicle_type_ids() override
    {
        select();
        return checked("vehicletype.getIDList", [] { return ::SUMO_NS::VehicleType::getIDList(); });
    }
    double vehicle_type_min_gap(const std::string& type) override
    {
        select();
        return checked("vehicletype.getMinGap", [&] { return ::SUMO_NS::VehicleType::getMinGap(type); });
    }

    std::string vehicle_type_class(const std::string& type) override
    {
        select();
        return checked("vehicletype.getVehicleClass", [&] { return ::SUMO_NS::VehicleType::getVehicleClass(type); });
    }
    void define_vehicle_type(const std::string& id, double length, double width, double min_gap, double accel,
                             double decel, double emergency_decel, double max_speed) override
    {
        select();
        checked("vehicletype.copy", [&] {
            ::SUMO_NS::VehicleType::copy("DEFAULT_VEHTYPE", id);
            ::SUMO_NS::VehicleType::setVehicleClass(id, "passenger");
            ::SUMO_NS::VehicleType::setLength(id, length);
            ::SUMO_NS::VehicleType::setWidth(id, width);
            ::SUMO_NS::VehicleType::setMinGap(id, min_gap);
            ::SUMO_NS::VehicleType::setAccel(id, accel);
            ::SUMO_NS::VehicleType::setDecel(id, decel);
            ::SUMO_NS::VehicleType::setEmergencyDecel(id, emergency_decel);
            ::SUMO_NS::VehicleType::setMaxSpeed(id, max_speed);
            ::SUMO_NS::VehicleType::setImperfection(id, 0.0);
            ::SUMO_NS::VehicleType::setSpeedFactor(id, 1.0);
            ::SUMO_NS::VehicleType::setColor(id, ::libsumo::TraCIColor(255, 0, 0, 255));
            return 0;
        });
    }

    int vehicle_count() override
    {
        select();
        return checked("vehicle.getIDCount", [] { return ::SUMO_NS::Vehicle::getIDCount(); });
    }
    std::vector<std::string> vehicle_ids() override
    {
        select();
        return checked("vehicle.getIDList", [] { return ::SUMO_NS::Vehicle::getIDList(); });
    }
    void add_vehicle(const std::string& id, const std::string& route, const std::string& type,
                     const std::string& depart_lane, const std::string& depart_pos,
                     const std::string& depart_speed) override
    {
        select();
        checked("vehicle.add", [&] {
            ::SUMO_NS::Vehicle::add(id, route, type, "now", depart_lane, depart_pos, depart_speed);
            return 0;
        });
    }
    void remove_vehicle(const std::string& id) override
    {
        select();
        checked("vehicle.remove", [&] { ::SUMO_NS::Vehicle::remove(id); return 0; });
    }
    void move_to_xy(const std::string& id, double x, double y, double angle_deg, int keep_route,
                    double match_threshold) override
    {
        select();
        checked("vehicle.moveToXY", [&] {
            ::SUMO_NS::Vehicle::moveToXY(id, "", -1, x, y, angle_deg, keep_route, match_threshold);
            return 0;
        });
    }
    std::optional<leader_info> leader(const std::string& id, double range) override
    {
        select();
        return checked("vehicle.getLeader", [&]() -> std::optional<leader_info> {
            auto [leader_id, gap] = ::SUMO_NS::Vehicle::getLeader(id, range);
            if (leader_id.empty()) return std::nullopt;
            return leader_info{std::move(leader_id), gap};
        });
    }
    std::vector<next_tls_info> next_tls(const std::string& id) override
    {
        select();
        return checked("vehicle.getNextTLS", [&] {
            std::vector<next_tls_info> out;
            for (const auto& d : ::SUMO_NS::Vehicle::getNextTLS(id)) out.push_back({d.id, d.tlIndex, d.dist, d.state});
            return out;
        });
    }
    std::vector<next_link_info> lane_links(const std::string& lane) override
    {
        select();
        return checked("lane.getLinks", [&] {
            std::vector<next_link_info> out;
            for (const auto& c : ::SUMO_NS::Lane::getLinks(lane)) {
                next_link_info l;
                l.approached_lane = c.approachedLane;
                l.has_priority = c.hasPrio;
                l.is_open = c.isOpen;
                l.has_foe = c.hasFoe;
                l.internal_length = c.length;
                l.state = c.state.empty() ? 'M' : c.state.front();
                l.dir = c.direction.empty() ? 's' : c.direction.front();
                out.push_back(std::move(l));
            }
            return out;
        });
    }
    std::vector<std::string> vehicle_route(const std::string& id) override
    {
        select();
        return checked("vehicle.getRoute", [&] { return ::SUMO_NS::Vehicle::getRoute(id); });
    }
    void set_route(const std::string& id, const std::vector<std::string>& edges) override
    {
        select();
        checked("vehicle.setRoute", [&] { ::SUMO_NS::Vehicle::setRoute(id, edges); return 0; });
    }
    double driving_distance(const std::string& id, const std::string& edge, double pos) override
    {
        select();
        return checked("vehicle.getDrivingDistance", [&] {
            const double d = ::SUMO_NS::Vehicle::getDrivingDistance(id, edge, pos);
            return d < 0 ? -1.0 : d; // INVALID_DOUBLE_VALUE: not ahead on the route
        });
    }
    std::string lane_id(const std::string& id) override
    {
        select();
        return checked("vehicle.getLaneID", [&] { return ::SUMO_NS::Vehicle::getLaneID(id); });
    }
    position_2d position(const std::string& id) override
    {
        select();
        return checked("vehicle.getPosition", [&] {
            const auto p = ::SUMO_NS::Vehicle::getPosition(id);
            return position_2d{p.x, p.y};
        });
    }
    double speed(const std::string& id) override
    {
        select();
        return checked("vehicle.getSpeed", [&] { return ::SUMO_NS::Vehicle::getSpeed(id); });
    }
    double angle(const std::string& id) override
    {
        select();
        return checked("vehicle.getAngle", [&] { return ::SUMO_NS::Vehicle::getAngle(id); });
    }
    std::string vehicle_type(const std::string& id) override
    {
        select();
        return checked("vehicle.getTypeID", [&] { return ::SUMO_NS::Vehicle::getTypeID(id); });
    }
    double vehicle_type_length(const std::string& type) override
    {
        select();
        return checked("vehicletype.getLength", [&] { return ::SUMO_NS::VehicleType::getLength(type); });
    }
    std::vector<std::string> traffic_light_ids() override
    {
        select();
        return checked("trafficlight.getIDList", [&] { return ::SUMO_NS::TrafficLight::getIDList(); });
    }
    std::string traffic_light_state(const std::string& id) override
    {
        select();
        return checked("trafficlight.getRedYellowGreenState",
                       [&] { return ::SUMO_NS::TrafficLight::getRedYellowGreenState(id); });
    }

private:
    void select() const
    {
        if (!open_) throw adas::error("SUMO is not running (start the traffic simulation first)");
        SUMO_SELECT(label_);
    }

    static inline int instances_ = 0;
    std::string label_;
    bool open_ = false;
    std::set<std::string> known_; ///< libtraci: the vehicles subscribed to (road_traffic_totals)
};

} // namespace
} // namespace adas::traffic
