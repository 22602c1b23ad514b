#pragma once
/// A scripted ego vehicle: drives along a lane-centre path (sumo_nets' <net>.ego_path.csv) at the path's speed
/// limits, slows for curves and turns ahead, follows a leader, stops at red and yellow traffic lights and, if asked,
/// stops once at a given time; it stops at the path's end. Kinematic (no vehicle dynamics): the stand-in for the ODE vehicle and the driver in
/// the traffic scenarios (scenarios/traffic_*.ssd, docs/traffic.md "Scripted ego").
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace adas::traffic {

/// A path as points with the arc length s, position x, y and the speed limit v at each (all SI).
class ego_path {
public:
    /// Reads the CSV `s,x,y,v` (lines starting with '#' are comments). Throws adas::error naming the file and line.
    static ego_path load(const std::filesystem::path& file);
    /// From points (x, y, v); s is computed.
    static ego_path from_points(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& v);

    double length() const noexcept { return s_.empty() ? 0.0 : s_.back(); }
    std::size_t size() const noexcept { return s_.size(); }
    /// Position at arc length s (clamped to the path).
    void position(double s, double& x, double& y) const;
    /// Heading [rad, 0 = east, counter-clockwise] of the chord from s - 1.5 m to s + 1.5 m (smooths corners).
    double heading(double s) const;
    /// The fastest speed at s from which every limit within `range` ahead can still be met braking at `decel`.
    double allowed_speed(double s, double decel, double range) const;

private:
    std::size_t index(double s) const; ///< the last point with s_i <= s
    std::vector<double> s_, x_, y_, v_;
};

/// What the scripted ego reads from the traffic simulation (DESIGN §4 names).
struct ego_script_inputs {
    double leader_gap = -1;   ///< m, -1 none
    double leader_speed = 0;  ///< m/s
    int tls_state = 0;        ///< 0 none, 1 green, 2 yellow, 3 red
    double tls_dist = -1;     ///< m, -1 none
};

/// How the scripted ego drives.
struct ego_script_params {
    double speed_factor = 1.0;  ///< fraction of the path's speed limit
    double accel = 1.5;         ///< comfortable acceleration [m/s²]
    double decel = 3.0;         ///< comfortable deceleration [m/s²], also used to plan stops
    double max_decel = 7.0;     ///< hardest braking [m/s²]
    double time_gap = 1.2;      ///< to a leader [s]
    double standstill_gap = 2.0;///< to a leader or the stop line when stopped [m]
    double start_s = 0;         ///< where on the path it starts [m]
    double start_speed = 0;     ///< [m/s]
    double stop_time = -1;      ///< brake to a stop at this time [s]; negative: never
    double stop_duration = 0;   ///< how long to stay stopped [s]
    bool obey_tls = true;       ///< stop at red, and at yellow when there is room
    bool follow_leader = true;  ///< keep a safe speed behind the leader
};

/// The ego's state along its path.
class ego_script {
public:
    ego_script(ego_path path, ego_script_params params);

    /// Advances from time t over h with the inputs valid at t.
    void step(double t, double h, const ego_script_inputs& in);

    double s() const noexcept { return s_; }
    double speed() const noexcept { return v_; }
    double x() const noexcept { return x_; }
    double y() const noexcept { return y_; }
    double yaw() const noexcept { return yaw_; }
    /// True once the ego has stopped at the end of the path (it then stands there).
    bool done() const noexcept { return done_; }
    const ego_path& path() const noexcept { return path_; }

private:
    void update_pose();

    ego_path path_;
    ego_script_params p_;
    double s_ = 0, v_ = 0, x_ = 0, y_ = 0, yaw_ = 0;
    bool done_ = false;
    // The inputs change only when the traffic FMU steps (every 20 ms); distances are corrected by what the ego
    // drove since they last changed.
    ego_script_inputs last_in_;
    double driven_since_input_ = 0, time_since_input_ = 0;
};

} // namespace adas::traffic
