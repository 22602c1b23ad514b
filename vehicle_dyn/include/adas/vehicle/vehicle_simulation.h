#pragma once
/// The whole vehicle as the tool runs it: vehicle file → ODE vehicle, SUMO net → road geometry, the lane camera,
/// the weather, the start pose, and fixed internal sub-steps inside each communication step. Inputs and outputs are
/// the vehicle row of DESIGN.md §4 (plus a few extras); docs/vehicle.md lists them.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adas/core/time.h"
#include "adas/vehicle/lane_sensor.h"
#include "adas/vehicle/road_geometry.h"
#include "adas/vehicle/road_network.h"
#include "adas/vehicle/trajectory.h"
#include "adas/vehicle/vehicle_model.h"
#include "adas/vehicle/weather.h"

namespace adas::vehicle {

/// The parameters (the FMU's parameters have the same names).
struct simulation_config {
    std::string vehicle = "car";   ///< preset name (car, truck) or path of a vehicle .json
    std::string net;               ///< SUMO .net.xml path, or a name (country, city) of build/sumo_nets; empty: flat ground, no lines
    std::string start_edge;        ///< start on this edge's lane (when set) ...
    int start_lane = 0;            ///< ... lane index (0 = rightmost) ...
    double start_pos_m = 10;       ///< ... this far along the lane: the CG is put there, heading along the lane, on the road's z
    double start_x_m = 0, start_y_m = 0, start_yaw_rad = 0; ///< the CG pose when start_edge is empty
    double start_speed_m_s = 0;    ///< initial forward speed
    int start_gear = 0;            ///< gear engaged at the start (−1, 0, 1..n); must suit start_speed
    weather conditions;            ///< precipitation → friction, visibility → camera range
    double surface_friction = 1.0; ///< road surface relative to dry asphalt (e.g. 0.6 gravel, 0.3 snow)
    sim_duration sub_step = std::chrono::milliseconds(1); ///< internal step inside each communication step
    // Disturbances (docs/vehicle.md "Disturbances"); all off by default.
    double wind_gust_n = 0;            ///< crosswind gust: peak lateral force at the CG, left positive [N] ...
    double wind_gust_start_s = 0;      ///< ... from this time ...
    double wind_gust_duration_s = 0;   ///< ... for this long, rising and falling as 1 − cos over a quarter each [s]
    double road_camber_rad = 0;        ///< cross slope, positive: the road falls to the right (m·g·sin θ pushes right)
    double split_friction_left = 1;    ///< factor on the left wheels' friction ...
    double split_friction_right = 1;   ///< ... and on the right wheels' ...
    double split_friction_start_s = 0; ///< ... from this time ...
    double split_friction_duration_s = 0; ///< ... for this long (0: to the end) [s]
    /// Trajectory replay (docs/resim.md): follow this recorded trajectory exactly instead of the dynamics (the start
    /// pose is its first point; throttle, brake and steering are ignored; the commanded gear sets the engine speed).
    std::filesystem::path trajectory;
    std::string trajectory_vehicle = "ego"; ///< the vehicle of an FCD trajectory
    std::vector<std::filesystem::path> search_dirs; ///< also searched for presets and relative net paths (the FMU's resources/)
};

/// The inputs (DESIGN.md §4, vehicle row).
struct simulation_inputs {
    double throttle = 0, brake = 0;     ///< 0..1
    double steer_driver_rad = 0;        ///< road-wheel angle from the driver
    double steer_adas_rad = 0;          ///< road-wheel angle from the ADAS
    bool adas_steer_active = false;     ///< true: steer_adas replaces steer_driver
    int gear_cmd = 0;                   ///< −1 R, 0 N, 1..n
};

/// The outputs (DESIGN.md §4, vehicle row, then extras).
struct simulation_outputs {
    double x_m = 0, y_m = 0;           ///< CG on the ground, SUMO net coordinates
    double yaw_rad = 0;                ///< heading, 0 = +x/east, CCW, (−π, π]
    double speed_m_s = 0;              ///< along the heading (negative when reversing)
    double yaw_rate_rad_s = 0;
    double engine_rpm = 0;
    int gear = 0;                      ///< engaged gear −1, 0, 1..n
    bool clutch_released = true;       ///< no shift in progress
    lane_reading lane;                 ///< lane_d_left … lane_index
    // extras
    double front_x_m = 0, front_y_m = 0; ///< front bumper centre (SUMO's vehicle position)
    double accel_long_m_s2 = 0, accel_lat_m_s2 = 0;
    double steer_rad = 0;              ///< actual road-wheel angle after the rate limit
    double clutch = 1;                 ///< clutch engagement 0..1
    int gear_status = 0;               ///< 0 ok, 1 not a gear, 2 direction change at speed, 3 would over-rev
    double mu = 1;                     ///< tyre–road friction coefficient in use (dry μ × surface × weather)
    double pitch_rad = 0, roll_rad = 0; ///< nose down / right side down positive (uphill: pitch ≈ −atan(grade))
    double z_m = 0;                    ///< CG height, net coordinates (on a flat net: the rest height above z = 0)
};

/// Vehicle + road + sensors.
class vehicle_simulation {
public:
    /// Loads the vehicle file and the net, places the vehicle. `log` receives warnings (rejected gear commands).
    /// Throws adas::error on a bad vehicle file, a missing net, an unknown start edge or a bad sub-step.
    explicit vehicle_simulation(const simulation_config& config, std::function<void(const std::string&)> log = {});
    ~vehicle_simulation();

    /// Sets the inputs held over the next step().
    void set_inputs(const simulation_inputs& in) { inputs_ = in; }
    /// Advances by h: whole sub-steps, then one shorter step for any remainder. Outputs are updated at the end.
    void step(sim_duration h);
    /// Changes the weather from now on.
    void set_weather(const weather& w);
    const simulation_outputs& outputs() const noexcept { return outputs_; }
    /// The simulated time since the start.
    sim_duration elapsed() const noexcept { return elapsed_; }

    const vehicle_model& model() const noexcept { return *model_; }
    const road_geometry& road() const noexcept { return *road_; }
    const road_network* network() const noexcept { return network_.get(); }
    const vehicle_spec& spec() const noexcept { return spec_; }
    /// Where the vehicle file and the net were found.
    const std::filesystem::path& vehicle_file() const noexcept { return spec_.file; }
    const std::filesystem::path& net_file() const noexcept { return net_file_; }

private:
    void sub_step(double dt_s);
    void update_outputs();

    simulation_config config_;
    std::function<void(const std::string&)> log_;
    vehicle_spec spec_;
    ode_library ode_;
    std::filesystem::path net_file_;
    std::unique_ptr<road_network> network_;
    std::unique_ptr<road_geometry> road_;
    std::unique_ptr<vehicle_model> model_;
    lane_sensor camera_;
    simulation_inputs inputs_;
    simulation_outputs outputs_;
    sim_duration elapsed_{0};
    double sub_time_s_ = 0; ///< time at the start of the next sub-step (disturbances)
    std::unique_ptr<trajectory> trajectory_; ///< trajectory replay
    int trajectory_gear_ = 0;
    void follow_trajectory();
    struct config_disturbances {
        bool any = false;          ///< some disturbance is set (else the model is left alone: bit-identical runs)
        double camber_force_n = 0; ///< −m·g·sin(road_camber)
    } disturbances_;
};

/// Finds a net: an existing path; else relative to `search_dirs`; else a name `<n>` → build/sumo_nets/<n>/<n>.net.xml.
/// Throws adas::error listing what was tried.
std::filesystem::path resolve_net_file(const std::string& name_or_path, const std::vector<std::filesystem::path>& search_dirs);

} // namespace adas::vehicle
