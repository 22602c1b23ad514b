#pragma once
/// The ego vehicle: one ODE rigid body (the chassis, with the total mass and inertia) carried by four wheels.
/// Each wheel is a suspension strut along the body's −z axis (spring, damper, bump stop, anti-roll bar per axle)
/// whose contact is found by an ODE ray cast against the ground, a steered (Ackermann) or fixed heading, a spin
/// state and a combined-slip tyre. The wheel spins, the engine and the clutch are integrated implicitly together
/// (a small linear system per step), because tyre slip stiffness at low speed would need microsecond steps
/// explicitly; the chassis is integrated by ODE (dWorldStep) with the resulting forces. See docs/vehicle.md.
#include <array>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <ode/ode.h>

#include "adas/vehicle/powertrain.h"
#include "adas/vehicle/road_geometry.h"
#include "adas/vehicle/tyre.h"
#include "adas/vehicle/vehicle_spec.h"

namespace adas::vehicle {

using vec3 = Eigen::Vector3d;

/// What the driver (or the ADAS) commands in one step.
struct vehicle_controls {
    double throttle = 0;  ///< 0..1
    double brake = 0;     ///< 0..1 (brake pedal; 1 = max_brake_torque_nm)
    double steer_rad = 0; ///< road-wheel angle command of the virtual middle front wheel, CCW (left) positive [rad]
    int gear_cmd = 0;     ///< −1 R, 0 N, 1..n
};

/// Wheel positions in the arrays below.
enum wheel_position : int { front_left = 0, front_right = 1, rear_left = 2, rear_right = 3 };

/// The state of one wheel after the last step.
struct wheel_state {
    vec3 attachment_body;     ///< top of the strut in body coordinates (origin = CG, x forward, y left, z up) [m]
    double omega_rad_s = 0;   ///< spin [rad/s]
    double steer_rad = 0;     ///< road-wheel angle [rad]
    double compression_m = 0; ///< spring compression from full droop [m]
    double load_n = 0;        ///< normal force Fz [N]
    double fx_n = 0, fy_n = 0; ///< tyre forces in the wheel's ground frame [N]
    double kappa = 0;         ///< longitudinal slip [-]
    double slip_angle_rad = 0; ///< atan(tan α) [rad]
    bool contact = false;     ///< touches the ground
};

/// The ODE vehicle.
class vehicle_model {
public:
    /// `ground` is the plane the wheels' rays are cast against (road_geometry::ground()), `road_surface` the road
    /// mesh above it on a net with elevation (road_geometry::road_surface(), else nullptr): a wheel stands on the
    /// nearer of the two, its forces in the plane of that contact. Throws adas::error when the vehicle file's
    /// suspension cannot carry the static load.
    vehicle_model(const vehicle_spec& spec, dGeomID ground, dGeomID road_surface = nullptr);
    ~vehicle_model();
    vehicle_model(const vehicle_model&) = delete;
    vehicle_model& operator=(const vehicle_model&) = delete;

    /// Puts the vehicle at rest height on the ground at `pose` (the CG above x, y), moving forward at `speed_m_s`
    /// with wheels rolling freely and `gear` engaged (engine at the matching speed, at least idle). With a road mesh
    /// the body is pitched and rolled to the ground under its four wheels (found by rays down from 2 m above
    /// pose.z_m) and its CG put at rest height above that plane; else it stands level on the plane z = 0.
    void place(const pose2& pose, double speed_m_s, int gear);
    /// Friction coefficient of the surface relative to the tyre's dry value (surface × weather) [-].
    void set_surface_friction(double factor) { surface_friction_ = factor; }
    /// Disturbances from outside the vehicle (docs/vehicle.md "Disturbances"), held until changed.
    struct disturbance {
        double lateral_force_n = 0;  ///< at the CG along the body's y axis (left positive): crosswind, road camber
        double friction_left = 1;    ///< factor on the left wheels' surface friction (split friction)
        double friction_right = 1;   ///< factor on the right wheels'
    };
    void set_disturbance(const disturbance& d) { disturbance_ = d; }

    /// Advances by dt [s]. Returns a message to log when a gear command is newly rejected.
    std::optional<std::string> step(const vehicle_controls& controls, double dt_s);

    // --- state after the last step -------------------------------------------------------------------------------
    vec3 position() const;           ///< CG in world coordinates [m]
    vec3 velocity() const;           ///< CG velocity [m/s]
    vec3 angular_velocity() const;   ///< world frame [rad/s]
    Eigen::Matrix3d rotation() const; ///< body → world
    double yaw_rad() const;          ///< heading of the body x axis, 0 = +x, CCW (−π, π]
    double pitch_rad() const;        ///< nose down positive [rad] (uphill on a grade g: about −atan g)
    double roll_rad() const;         ///< right side down positive [rad]
    double forward_speed_m_s() const; ///< velocity along the body x axis (negative when reversing)
    double lateral_speed_m_s() const; ///< velocity along the body y axis
    double yaw_rate_rad_s() const;   ///< about world z
    /// Horizontal acceleration of the CG over the last step in body axes: x forward, y left [m/s²].
    double accel_long_m_s2() const noexcept { return accel_long_; }
    double accel_lat_m_s2() const noexcept { return accel_lat_; }
    /// A point given in body coordinates, in world coordinates.
    vec3 body_point(const vec3& p_body) const;

    /// Engine speed [rad/s, 1/min] and its net torque in the last step [N·m].
    double engine_rad_s() const noexcept { return engine_rad_s_; }
    double engine_rpm() const noexcept { return engine_rad_s_ / rpm_to_rad_s; }
    double engine_torque_nm() const noexcept { return engine_torque_nm_; }
    /// Clutch engagement 0..1 actually applied (shift actuator and launch slip).
    double clutch_engagement() const noexcept { return clutch_engagement_; }
    /// Actual road-wheel angle of the virtual middle front wheel after the rate limit [rad].
    double steer_rad() const noexcept { return steer_rad_; }
    /// The gearbox, the four wheels (front_left … rear_right), the vehicle file and the tyre model.
    const transmission& gearbox() const noexcept { return transmission_; }
    const std::array<wheel_state, 4>& wheels() const noexcept { return wheels_; }
    const vehicle_spec& spec() const noexcept { return spec_; }
    const tyre_model& tyre() const noexcept { return tyre_; }
    /// μ·(surface factor) the tyres get before load sensitivity.
    double surface_mu() const noexcept { return spec_.tyre.mu_dry * surface_friction_; }
    /// Static normal load of a front / rear wheel [N].
    double static_load_n(bool front) const;

private:
    struct ode_world; ///< world + body, destroyed in order
    void place_on_road(const pose2& pose, double speed_m_s);
    void solve_driven_axle(double dt, double engine_torque, double clutch_capacity, double ratio,
                           const std::array<double, 4>& f0, const std::array<double, 4>& k_omega,
                           const std::array<double, 4>& friction_capacity, std::array<double, 4>& omega_new,
                           double& engine_new) const;
    double solve_free_wheel(double dt, int i, double f0, double k_omega, double friction_capacity) const;

    vehicle_spec spec_;
    ode_library ode_;
    std::unique_ptr<ode_world> ode_world_;
    dGeomID ground_;
    dGeomID road_surface_;
    tyre_model tyre_;
    engine_model engine_;
    transmission transmission_;
    launch_clutch launch_;
    std::array<wheel_state, 4> wheels_{};
    double surface_friction_ = 1.0;
    disturbance disturbance_;
    double steer_rad_ = 0;
    double engine_rad_s_ = 0;
    double engine_torque_nm_ = 0;
    double clutch_engagement_ = 1.0;
    double accel_long_ = 0, accel_lat_ = 0;
};

} // namespace adas::vehicle
