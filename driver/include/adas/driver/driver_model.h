#pragma once
/// The driver model (docs/driver.md "Model"): IDM car following under a target speed taken from the speed limit,
/// stops at red lights, pure-pursuit lane keeping with human imperfection (reaction delay, slow drift, seeded
/// noise), rpm-based gear shifts, and scripted manoeuvres. With a net and a route it drives that route instead of
/// following the lane lines (docs/driver.md "Route mode"). Deterministic: the same parameters, seed and inputs give
/// bit-identical outputs.
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "adas/core/time.h"
#include "adas/driver/drive_log.h"
#include "adas/driver/manoeuvre.h"
#include "adas/driver/prng.h"
#include "adas/driver/route_path.h"

namespace adas::driver {

/// Parameters of the model, SI units; defaults are those of the FMU (docs/driver.md has the table).
struct driver_params {
    // longitudinal: the intelligent driver model (Treiber et al.)
    double speed_factor = 1.0;      ///< target speed = speed_factor × speed limit
    double default_speed = 13.9;    ///< [m/s] target when no speed limit is known (speed_limit ≤ 0)
    double time_headway = 1.5;      ///< [s] T
    double min_gap = 2.0;           ///< [m] s0, also kept to a stop line
    double max_accel = 1.5;         ///< [m/s²] a
    double comfort_decel = 2.0;     ///< [m/s²] b
    double accel_exponent = 4.0;    ///< δ
    double stop_margin = 1.0;       ///< [m] stop this far before a red light's stop line (added to min_gap)
    double route_end_margin = 5.0;  ///< [m] stop this far before the end of the route
    double throttle_accel = 3.0;    ///< [m/s²] acceleration that full throttle is taken to give (feed-forward)
    double brake_decel = 8.0;       ///< [m/s²] deceleration of full brake (feed-forward)
    double speed_kp = 0.3;          ///< pedal per m/s of error to the internally integrated reference speed
    // lateral: pure pursuit to the lane centre at the camera's preview point
    double wheelbase = 2.65;        ///< [m]
    double preview = 10.0;          ///< [m] the lane camera's preview distance
    double steer_gain = 0.5;        ///< gain on the lateral offset of the lane centre
    double heading_gain = 1.0;      ///< gain on the heading error (preview · tan(veh_road_angle))
    double max_steer = 0.5;         ///< [rad] road-wheel angle limit
    double lane_width = 3.2;        ///< [m] assumed when only one line is seen and the vehicle gives none
    // imperfection
    double reaction_delay = 0.3;    ///< [s] the driver acts on what was seen this long ago
    double drift_amplitude = 0.15;  ///< [m] slow sinusoidal wander of the lateral aim
    double drift_period = 20.0;     ///< [s]
    double noise_std = 0.05;        ///< [m] standard deviation of the random part of the lateral aim
    double noise_time = 1.0;        ///< [s] its correlation time (first-order filtered white noise)
    std::uint64_t seed = 42;        ///< of the noise
    // lane direction estimate
    bool heading_hold = true;       ///< estimate the lane direction from yaw + veh_road_angle (outliers rejected) and
                                    ///< hold it through junctions; needs the yaw input
    double angle_gate = 0.1;        ///< [rad] measurements further than this from the estimate are rejected
    // gears
    bool auto_shift = true;         ///< command gears by engine speed
    double shift_up_rpm = 3500;
    double shift_down_rpm = 1500;
    double min_gear_time = 1.0;     ///< [s] between gear commands
    int max_gear = 6;
    int lka_mode = 1;               ///< initial LKA mode: 0 off, 1 keep centre, 2 avoid departure
    // route mode (docs/driver.md "Route mode"): on when net and route are both non-empty
    std::string net;                ///< path of a SUMO .net.xml, as given (absolute or relative to the working directory)
    std::string route;              ///< the route's edge ids separated by spaces, as SUMO writes them
    std::string vclass = "passenger"; ///< SUMO vehicle class: which lanes the vehicle may use
    double front_axle_offset = 1.2; ///< [m] the measuring point (front axle) ahead of the centre of gravity (x, y)
    double max_lateral_accel = 2.0; ///< [m/s²] curve speed sqrt(max_lateral_accel / curvature)
    double look_ahead_base = 2.0;   ///< [m] pure pursuit look-ahead from the rear axle:
    double look_ahead_time = 0.9;   ///< [s]   L = clamp(look_ahead_base + look_ahead_time · v, min, max)
    double look_ahead_min = 5.0;    ///< [m]
    double look_ahead_max = 60.0;   ///< [m]
    double lane_change_time = 3.0;  ///< [s] a lane change takes this long at the lane's speed ...
    double lane_change_min_length = 25.0; ///< [m] ... but at least this distance
    double lane_change_margin = 15.0;     ///< [m] and is finished this far before the stop line
    double lka_off_before_turn = 20.0;    ///< [m] LKA off this far before a turning connection (and in junctions, lane changes)
    double lka_on_after = 10.0;           ///< [m] LKA back on after this much of a normal lane
    double max_speed = 0.0;               ///< [m/s] the highest speed wanted on the route; 0 none (the limits)
    double lka_override_offset = 0.4;     ///< [m] the driver switches the LKA off when it is this far off the path ...
    double lka_override_length = 50.0;    ///< [m] ... for this distance (lines that do not follow the route)
    bool route_mode() const { return !net.empty() && !route.empty(); }
};

/// What the driver perceives at a step (the FMU inputs; -1 marks "none" as in the signal contract).
struct driver_inputs {
    double speed = 0.0;
    double speed_limit = 0.0;       ///< ≤ 0 unknown
    double leader_gap = -1.0;       ///< < 0 none
    double leader_speed = 0.0;
    int tls_state = 0;              ///< 0 none, 1 green, 2 yellow, 3 red
    double tls_dist = -1.0;         ///< < 0 none
    double route_left = -1.0;       ///< [m] to the end of the route; < 0 unknown
    double lane_d_left = -1.0;      ///< < 0 line not seen
    double lane_d_right = -1.0;
    double lane_width = -1.0;       ///< < 0 unknown
    double veh_road_angle = 0.0;
    bool road_angle_valid = false;
    int lane_index = -1;            ///< lanes to the right road edge; < 0 unknown
    double yaw = 0.0;               ///< [rad] vehicle heading (for heading_hold)
    double engine_rpm = 0.0;
    int gear = 0;
    bool clutch_released = true;
    double x = 0.0;                 ///< [m] centre of gravity in net coordinates (route mode)
    double y = 0.0;
    double yield_dist = -1.0;       ///< [m] to the stop line where the ego must give way now; < 0 none
};

/// The model's internals at the last step, for plots and tests.
struct driver_diagnostics {
    double target_speed = 0.0;      ///< [m/s] v0 in use
    double accel_cmd = 0.0;         ///< [m/s²] IDM acceleration (minimum over leader and light)
    double lateral_error = 0.0;     ///< [m] vehicle left of the lane centre (true, not perceived); 0 unseen
    double distance = 0.0;          ///< [m] travelled
    bool stopping_for_light = false;
    bool stopping_for_route_end = false; ///< the end of the route brakes the car, or it has stopped there for good
    // route mode (0 otherwise)
    double path_offset = 0.0;       ///< [m] measuring point left of the path's centre line (true, not perceived)
    double route_length = 0.0;      ///< [m] of the path
    double route_progress = 0.0;    ///< [m] station of the measuring point along the path
    bool route_done = false;        ///< stopped at the end of the route
    bool lane_changing = false;     ///< on a lane change of the path
    int turns_done = 0;             ///< junction turns completed
    double curve_speed = 0.0;       ///< [m/s] the speed allowed by the limits and curves ahead, with braking distance
};

/// The intelligent driver model's acceleration for speed v, desired speed v0 (> 0), and a leader at gap s (< 0:
/// none) with speed v_leader. Free road: a (1 − (v/v0)^δ); with a leader the interaction term −a (s*/s)².
double idm_acceleration(const driver_params& p, double v, double v0, double gap, double v_leader);

/// The driver model. step() advances by h and returns the outputs at the end of the step.
class driver_model {
public:
    /// A driver with these parameters and scripted manoeuvres (in file order).
    explicit driver_model(driver_params params, std::vector<manoeuvre> manoeuvres = {});
    /// The outputs before the first step (pedals released, wheel straight, no gear command, lka_mode default).
    drive_sample initial_outputs(sim_time start) const;
    /// Advances from t over h with the inputs seen at t; returns the outputs at t + h.
    drive_sample step(sim_time t, sim_duration h, const driver_inputs& in);
    /// The internals of the last step.
    const driver_diagnostics& diagnostics() const { return diag_; }
    /// The parameters it was built with.
    const driver_params& params() const { return p_; }
    /// Route mode: the path driven (planned again at the first step from where the vehicle is); nullptr otherwise.
    const route_path* path() const { return route_ ? &route_->path : nullptr; }
    /// What the model has to say since the last call (a lane change squeezed into a short edge …); emptied.
    std::vector<std::string> take_notes() { return std::exchange(notes_, {}); }

private:
    struct percept {
        bool seen = false;
        double centre = 0.0;   ///< lane centre relative to the measuring point, left positive
        double angle = 0.0;    ///< lane direction relative to the heading
        bool has_angle = false;
        int lane_index = -1;
    };
    double road_angle(sim_duration h, const driver_inputs& in);
    percept perceive(sim_duration h, const driver_inputs& in); ///< the lane camera's percept; sets lateral_error
    void apply_manoeuvres(sim_time t_end);
    double longitudinal(const driver_inputs& in);
    double lateral(sim_time t, sim_duration h, const driver_inputs& in);
    int gears(sim_time t, const driver_inputs& in, double throttle);
    // route mode
    struct pursuit_percept {
        double goal_y = 0.0;  ///< the look-ahead point left of the vehicle (rear axle frame)
        double goal_d = 1.0;  ///< its distance from the rear axle
    };
    struct route_state {
        std::shared_ptr<const vehicle::road_network> net;
        std::vector<vehicle::route_leg> legs;
        route_path path;
        std::vector<std::pair<double, double>> lka_off; ///< station intervals with the LKA off, sorted, disjoint
        bool located = false;
        double s_front = 0.0, s_rear = 0.0; ///< stations of the measuring point and the rear axle
        double override_until = -1.0;        ///< station up to which the driver keeps the LKA off (taken over)
        std::deque<pursuit_percept> delay_line;
    };
    void plan_route(int start_lane, double start_pos);
    void locate(const driver_inputs& in);
    double route_target(double v, double& approach);
    double route_lateral(sim_time t, sim_duration h, const driver_inputs& in);
    int route_lka_mode();

    driver_params p_;
    std::vector<manoeuvre> manoeuvres_;
    std::vector<bool> fired_;
    prng rng_;
    driver_diagnostics diag_;
    std::deque<percept> delay_line_;
    double noise_ = 0.0;
    double steer_ = 0.0;
    double last_lane_width_ = -1.0;
    bool have_dir_ = false;
    double dir_ = 0.0;       ///< estimated absolute lane direction
    double rejected_ = 0.0;  ///< [s] how long measurements have been rejected in a row
    double v_ref_ = 0.0;
    bool started_ = false;
    int lka_mode_, lane_select_ = 0, gear_cmd_ = 0;
    bool have_gear_cmd_ = false;
    sim_time next_shift_{};
    bool speed_override_ = false, stop_ = false;
    bool route_completed_ = false; ///< held at the end of the route once: the drive is over
    double override_speed_ = 0.0;
    double pulse_value_ = 0.0;
    sim_time pulse_end_{};
    std::optional<route_state> route_;
    std::vector<std::string> notes_;
};

} // namespace adas::driver
