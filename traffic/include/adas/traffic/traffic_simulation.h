#pragma once
/// The traffic simulation as the traffic FMU sees it: SUMO with background traffic and an ego vehicle whose motion
/// comes from outside (the ODE vehicle or a scripted ego). Each step places the ego where the inputs say, lets SUMO
/// advance, and reads what the ego's driver and ADAS need: leader, speed limit, next traffic light, counts.
/// docs/traffic.md describes the semantics; DESIGN §4 the signal contract.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <unordered_map>
#include <string>
#include <utility>
#include <vector>

#include "adas/core/time.h"
#include "adas/traffic/sumo_api.h"
#include "adas/traffic/sumo_config.h"

namespace adas::traffic {

/// SUMO's heading (degrees, 0 = north, clockwise, in [0, 360)) of a yaw (rad, 0 = east, counter-clockwise).
double sumo_angle_from_yaw(double yaw_rad) noexcept;
/// The yaw (rad, 0 = east, counter-clockwise, in (-pi, pi]) of a SUMO heading (degrees, 0 = north, clockwise).
double yaw_from_sumo_angle(double angle_deg) noexcept;

/// DESIGN §4 tls_state of a SUMO link signal: 1 green (G g), 2 yellow (y Y), 3 red (r R u s), 0 none (o O, other).
int tls_state_from_signal(char signal) noexcept;

/// How the traffic simulation is set up (the traffic FMU's parameters, docs/traffic.md).
struct traffic_options {
    std::filesystem::path sumocfg;            ///< the .sumocfg (see resolve_sumocfg for names like "city")
    std::int32_t seed = 42;                   ///< SUMO --seed
    sim_duration step_length = std::chrono::milliseconds(20); ///< SUMO --step-length
    double scale = 0.1;                       ///< SUMO --scale of the demand (0.01 light, 0.1 normal, 1 stress)
    backend_kind backend = backend_kind::libsumo;
    bool gui = false;                         ///< run sumo-gui (implies libtraci)
    bool ego = true;                          ///< insert and move the ego vehicle
    std::string ego_id = "ego";
    std::string ego_type = "ego";             ///< a vType of the configuration's files
    /// The ego's route: edge ids. Empty: the route with id "ego" of the configuration's route files, else the edge
    /// the ego starts on.
    std::vector<std::string> ego_route;
    /// moveToXY keepRoute: 2 = closest lane of the network at the exact lateral position, the route kept while the
    /// ego follows it; 1 = mapped onto the route only (docs/traffic.md, "Ego").
    int keep_route = 2;
    double match_threshold = 100.0;           ///< moveToXY: farthest the ego may be from any road [m]
    /// Distance from the input point (ego_x, ego_y) forward to the ego's front bumper, SUMO's reference point [m]:
    /// 0 when the vehicle model reports its front, about half the length when it reports its centre.
    double ego_front_offset = 0.0;
    double leader_range = 250.0;              ///< how far ahead to look for a leader [m]
    std::vector<std::string> extra_args;      ///< appended to SUMO's command line
    std::filesystem::path sumo_home;          ///< SUMO_HOME if the environment has none (schemas, sumo binaries)
};

/// The ego's state from the vehicle model at a communication point (DESIGN §4 units: m, rad, m/s).
struct ego_input {
    double x = 0, y = 0;    ///< SUMO net coordinates [m] of the vehicle's reference point (traffic_options::ego_front_offset)
    double yaw = 0;         ///< heading [rad], 0 = east (+x), counter-clockwise
    double speed = 0;       ///< [m/s] along the heading
};

/// What the traffic simulation tells the ego's driver and ADAS (DESIGN §4).
struct traffic_outputs {
    double leader_gap = -1;   ///< bumper-to-bumper distance to the vehicle ahead on the ego's route [m]; -1 none
                              ///< (or farther than traffic_options::leader_range)
    double leader_speed = 0;  ///< its speed [m/s]; 0 without a leader
    double speed_limit = 0;   ///< of the road the ego is on [m/s] (on a junction: of the road it came from)
    std::int32_t tls_state = 0; ///< next traffic light on the ego's route: 0 none, 1 green, 2 yellow, 3 red
    double tls_dist = -1;     ///< distance to its stop line [m]; -1 none
    std::int32_t vehicles = 0;  ///< background vehicles in the network (the ego not counted)
    std::int32_t collisions = 0; ///< collisions since the start (vehicles newly in one, two to a collision)
    std::int32_t teleports = 0;  ///< SUMO teleports since the start (jams resolved by moving a vehicle on)
    double mean_speed = 0;       ///< mean speed of the background vehicles on the roads [m/s]; 0 when there are none
    std::int32_t ego_collisions = 0; ///< collisions the ego was in since the start (part of `collisions`)
    double yield_dist = -1;   ///< to the stop line of the next junction where the ego must give way now (its link is
                              ///< not major and SUMO would not let it pass now: a foe approaches) [m]; -1 none
                              ///< (traffic lights are tls_state / tls_dist)
    double route_left = -1;   ///< along the ego's route from its front to the end of the route's last edge [m]; -1
                              ///< unknown (no ego, off the network)
};

/// The edge each edge of a network continues straight into: its connection with dir "s" (all its lanes agree in
/// the networks here), else the one edge its bend leads to when it has no other exit (dir l/r/L/R, no U-turn).
/// Edges without such a continuation (a dead end, a T junction, the map's edge) are left out.
std::unordered_map<std::string, std::string> straight_continuations(const std::filesystem::path& net_file);

/// SUMO plus the ego. Not copyable; one per process with the libsumo backend.
class traffic_simulation {
public:
    /// Checks the configuration (read_sumo_config) and the options; SUMO is started by start().
    explicit traffic_simulation(traffic_options options);
    ~traffic_simulation();
    traffic_simulation(const traffic_simulation&) = delete;
    traffic_simulation& operator=(const traffic_simulation&) = delete;

    /// The SUMO command line start() runs for start time `t0` (binary first).
    std::vector<std::string> command(sim_time t0 = sim_time{}) const;
    /// Starts SUMO at `t0`, defines the ego's route and adds the ego, which enters the network at the first step at
    /// the pose `ego0` (dead-reckoned to the step's end). The outputs are those of the pose before any step.
    void start(sim_time t0, const ego_input& ego0);
    /// Advances by `h` (a multiple of the step length): for each SUMO step the ego is placed at its input pose
    /// dead-reckoned with `speed` and `yaw` to the end of that step, then SUMO steps. Throws adas::error when h is
    /// not a multiple, or the ego cannot be placed (off the network, SUMO error).
    void step(sim_duration h, const ego_input& ego);
    /// Closes SUMO (also done by the destructor).
    void close() noexcept;

    const traffic_outputs& outputs() const noexcept { return out_; }
    /// Every background vehicle now, for the live view (docs/live.md): records "type,x,y,yaw,length" joined by
    /// ';', x/y the front bumper's centre in net coordinates [m, 2 decimals], yaw [rad, 0 = east, CCW, 3 decimals],
    /// length of the vType [m]. The ego is left out. Costs three SUMO calls per vehicle: call it at a frame rate.
    std::string vehicle_states();
    /// Every traffic light now, for the live view (docs/live.md): records "id,state" joined by ';', the id of the
    /// light (SUMO's tlLogic, usually its junction's id) and SUMO's red-yellow-green state, one character per link
    /// index (r red, y yellow, g/G green, s, u, o, O as in SUMO). Sorted by id; the ids are read once and cached.
    std::string tls_states();
    /// Simulated time of SUMO (start time plus the steps taken).
    sim_time time() const noexcept { return now_; }
    /// The configuration as checked.
    const sumo_config& config() const noexcept { return config_; }
    const traffic_options& options() const noexcept { return options_; }
    /// True once the ego is in SUMO's network (after the first step).
    bool ego_in_network() const noexcept { return ego_in_net_; }
    /// The ego's route as given to SUMO.
    const std::vector<std::string>& ego_route() const noexcept { return ego_route_; }
    /// The ego's route in SUMO now: ego_route() while the ego follows it; after it left it, the roads straight ahead
    /// from where it left (docs/traffic.md, "The end of the route").
    const std::vector<std::string>& ego_route_now() const noexcept { return route_now_; }
    /// The SUMO client (for tests and benchmarks: direct queries).
    sumo_api& api() noexcept { return *api_; }
    /// What start() did that the user should know (e.g. the ego's vehicle type added), one sentence each.
    const std::vector<std::string>& notes() const noexcept { return notes_; }
    /// The most background vehicles in the network at once since the start.
    int peak_vehicles() const noexcept { return peak_vehicles_; }
    /// How often the ego had to be added again because SUMO had removed it (end of route, teleport).
    int ego_reinsertions() const noexcept { return ego_reinsertions_; }

private:
    void define_ego_route(const ego_input& ego0);
    void add_ego();
    void readd_ego(const ego_input& now);
    bool ego_known();
    void place_ego(const ego_input& ego, double dt);
    void after_sumo_step();
    void check_off_network();
    void follow_ego_route();
    std::vector<std::string> straight_on(std::vector<std::string> route);
    void set_route_now(std::vector<std::string> route);
    double route_left();
    void read_outputs(const ego_input& ego);
    void define_ego_type();
    double yield_distance();
    double lane_speed(const std::string& lane);
    double speed_limit_at(const ego_input& ego);

    traffic_options options_;
    sumo_config config_;
    std::unique_ptr<sumo_api> api_;
    std::unordered_map<std::string, double> type_length_; ///< vehicle_states' cache of vType lengths
    std::optional<std::vector<std::string>> tls_ids_;     ///< tls_states' cache of the traffic lights' ids
    sim_time now_{};
    traffic_outputs out_;
    std::vector<std::string> ego_route_;
    std::string ego_route_id_;
    std::vector<std::string> route_now_;      ///< the ego's route in SUMO (ego_route_now)
    double route_end_pos_ = 0;                ///< the length of its last edge (lane 0) [m]
    std::optional<std::unordered_map<std::string, std::string>> straight_; ///< straight_continuations, read lazily
    double ego_min_gap_ = 0;
    bool ego_added_ = false;
    bool ego_in_net_ = false;
    int ego_reinsertions_ = 0;
    double last_speed_limit_ = 0;
    position_2d placed_;                      ///< where the ego was last put (net coordinates of its front)
    std::string ego_lane_;                    ///< the ego's lane after the last SUMO step ("" off the network)
    std::unordered_map<std::string, double> lane_speed_cache_;
    std::set<std::string> colliding_;         ///< vehicles in a collision in the last step
    std::vector<std::string> notes_;
    int peak_vehicles_ = 0;
};

} // namespace adas::traffic
