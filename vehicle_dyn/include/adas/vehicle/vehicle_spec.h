#pragma once
/// A vehicle file (JSON): dimensions, mass, inertia, suspension, steering, brakes, tyres, engine, clutch, gearbox
/// and lane camera of one vehicle type. The presets `car` and `truck` ship in vehicle_dyn/vehicles/; the format is
/// docs/vehicle.md "Vehicle files". Every value carries its SI unit in its name.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace adas::vehicle {

/// Which axle the engine drives (through an open differential).
enum class driven_axle { front, rear };

/// One point of the full-load torque curve.
struct torque_point {
    double rpm = 0;       ///< engine speed [1/min]
    double torque_nm = 0; ///< full-throttle torque at that speed [N·m]
};

/// The tyre: a combined-slip magic formula (docs/vehicle.md "Tyres"), the same for all four wheels.
struct tyre_spec {
    double radius_m = 0.31;              ///< rolling radius [m]
    double wheel_inertia_kg_m2 = 1.0;    ///< spin inertia of wheel + brake disc + half shaft [kg·m²]
    double mu_dry = 1.0;                 ///< peak friction coefficient on dry asphalt at the nominal load [-]
    double load_sensitivity = 0.1;       ///< μ falls by this fraction per 100 % load above nominal (m·g/4) [-]
    double peak_slip_ratio = 0.10;       ///< longitudinal slip κ at the force peak [-]
    double peak_slip_angle_rad = 0.12;   ///< slip angle at the lateral force peak [rad]
    double shape_c = 1.5;                ///< magic-formula shape factor C (1 < C < 2) [-]
    double curvature_e = 0.3;            ///< magic-formula curvature factor E (< 1) [-]
    double rolling_resistance = 0.012;   ///< rolling resistance coefficient (force / normal load) [-]
    double low_speed_m_s = 0.5;          ///< slip denominators never fall below this speed (keeps standstill stable) [m/s]
};

/// Engine: full-load torque curve, idle governor, rev limiter, friction (drag) when the throttle is closed.
struct engine_spec {
    std::vector<torque_point> torque_curve; ///< increasing rpm; covers idle .. rev limit
    double idle_rpm = 800;                  ///< the idle governor holds this speed [1/min]
    double rev_limit_rpm = 6500;            ///< fuel cut-off above this speed [1/min]
    double inertia_kg_m2 = 0.15;            ///< crankshaft + flywheel [kg·m²]
    double drag_idle_nm = 15;               ///< friction torque with the throttle closed, at idle [N·m]
    double drag_rev_limit_nm = 45;          ///< friction torque with the throttle closed, at the rev limit [N·m]
};

/// Automated dry clutch: opened and closed by the shift sequence, slipping at launch below launch_rpm.
struct clutch_spec {
    double max_torque_nm = 350;  ///< torque capacity when fully engaged [N·m]
    double open_s = 0.10;        ///< time to open fully at the start of a shift [s]
    double close_s = 0.30;       ///< time to close fully at the end of a shift [s]
    double launch_rpm = 2200;    ///< at full throttle the launch clutch is fully engaged from this speed [1/min]
};

/// Gearbox R, N, 1..n (n <= 6) and final drive.
struct gearbox_spec {
    std::vector<double> forward_ratios;   ///< gear 1 .. n, positive [-]
    double reverse_ratio = 3.5;           ///< positive; the sign is applied by the model [-]
    double final_drive = 3.9;             ///< differential ratio [-]
    double efficiency = 0.93;             ///< torque efficiency gearbox + differential [-]
    double shift_s = 0.15;                ///< time in neutral between clutch open and clutch close [s]
    double max_direction_change_m_s = 1.0; ///< R (or a forward gear while rolling back) only below this speed [m/s]
};

/// The lane camera that feeds the LKA sensors (docs/vehicle.md "Sensors").
struct camera_spec {
    double x_from_cg_m = 1.0;  ///< measuring point ahead of the centre of gravity (default: the front axle) [m]
    double preview_m = 10.0;   ///< the second measuring point for veh_road_angle, ahead of the first [m]
    double range_m = 60.0;     ///< longest distance at which a line is seen in clear weather [m]
};

/// Everything a vehicle file says.
struct vehicle_spec {
    std::string name;                ///< e.g. "car"
    std::string description;
    std::string sumo_vclass = "passenger"; ///< which lanes count as road: SUMO allow/disallow class
    std::filesystem::path file;      ///< where it was read from (for messages)

    // body
    double mass_kg = 1350;               ///< total mass including wheels [kg]
    double inertia_roll_kg_m2 = 450;     ///< about the longitudinal axis through the CG [kg·m²]
    double inertia_pitch_kg_m2 = 1900;   ///< about the lateral axis [kg·m²]
    double inertia_yaw_kg_m2 = 2100;     ///< about the vertical axis [kg·m²]
    double length_m = 4.3;
    double width_m = 1.8;
    double height_m = 1.45;
    double cg_height_m = 0.55;           ///< CG above the ground at rest [m]
    double front_overhang_m = 0.85;      ///< front bumper ahead of the front axle [m]
    double drag_coefficient = 0.32;      ///< c_d [-]
    double frontal_area_m2 = 2.2;        ///< A [m²]

    // axles
    double wheelbase_m = 2.65;
    double cg_to_front_axle_m = 1.05;    ///< a; b = wheelbase − a
    double track_front_m = 1.55;
    double track_rear_m = 1.53;
    driven_axle driven = driven_axle::front;

    // suspension (per wheel; both axles)
    double spring_n_per_m = 28000;       ///< spring rate at the wheel [N/m]
    double damper_n_s_per_m = 3000;      ///< damping at the wheel [N·s/m]
    double travel_m = 0.20;              ///< full droop to bump stop [m]
    double anti_roll_n_per_m = 8000;     ///< anti-roll bar rate per axle (force per metre of left/right difference) [N/m]

    // steering
    double max_steer_rad = 0.60;         ///< largest road-wheel angle (of the virtual middle wheel) [rad]
    double max_steer_rate_rad_s = 0.80;  ///< road-wheel angle rate limit [rad/s]
    double ackermann = 1.0;              ///< 1 = full Ackermann geometry, 0 = parallel steering [-]

    // brakes
    double max_brake_torque_nm = 5000;   ///< all four wheels together at brake = 1 [N·m]
    double brake_front_share = 0.65;     ///< share of the brake torque on the front axle [-]

    std::optional<double> max_speed_m_s; ///< road-speed limiter (trucks), none for cars [m/s]

    tyre_spec tyre;
    engine_spec engine;
    clutch_spec clutch;
    gearbox_spec gearbox;
    camera_spec camera;

    double cg_to_rear_axle_m() const { return wheelbase_m - cg_to_front_axle_m; }
    int forward_gears() const { return static_cast<int>(gearbox.forward_ratios.size()); }
};

/// Reads and checks a vehicle file. Throws adas::error naming the file, the field and what to do
/// ("car.json: engine.torque_curve[2].rpm: 2000 is not above the previous point's 2500 (list the points by rising rpm)").
vehicle_spec load_vehicle_spec(const std::filesystem::path& file);

/// Parses vehicle-file text (`origin` names it in messages). Same checks as load_vehicle_spec.
vehicle_spec parse_vehicle_spec(const std::string& text, const std::filesystem::path& origin);

/// The directories searched for a preset name, in order: $ADAS_VEHICLE_PATH (colon-separated), `extra` (e.g. an
/// FMU's resources/), the build tree's share/adas/vehicles, the source tree's vehicle_dyn/vehicles.
std::vector<std::filesystem::path> vehicle_search_path(const std::vector<std::filesystem::path>& extra = {});

/// A preset name ("car", "truck": <name>.json on the search path) or a path to a .json file (when it contains a
/// '/' or ends with .json). Throws adas::error listing what was tried when nothing is found.
std::filesystem::path resolve_vehicle_file(const std::string& name_or_path,
                                           const std::vector<std::filesystem::path>& extra_dirs = {});

} // namespace adas::vehicle
