#include "adas/vehicle/vehicle_simulation.h"

#include <cmath>

#include "adas/core/error.h"

namespace adas::vehicle {

namespace {

vehicle_spec load_spec(const simulation_config& c)
{
    return load_vehicle_spec(resolve_vehicle_file(c.vehicle, c.search_dirs));
}

} // namespace

std::filesystem::path resolve_net_file(const std::string& name, const std::vector<std::filesystem::path>& search_dirs)
{
    namespace fs = std::filesystem;
    const fs::path p(name);
    if (fs::is_regular_file(p)) return p;
    std::string tried = p.string();
    if (p.is_relative())
        for (const auto& d : search_dirs) {
            if (fs::is_regular_file(d / p)) return d / p;
            tried += ", " + (d / p).string();
        }
    if (name.find('/') == std::string::npos && name.find('.') == std::string::npos) {
#ifdef ADAS_SUMO_NET_DIR
        const fs::path built = fs::path(ADAS_SUMO_NET_DIR) / name / (name + ".net.xml");
        if (fs::is_regular_file(built)) return built;
        tried += ", " + built.string();
#endif
    }
    throw adas::error("net '" + name + "' not found (tried " + tried +
                      "; give the path of a SUMO .net.xml, or a net name such as country after building sumo_nets)");
}

vehicle_simulation::vehicle_simulation(const simulation_config& config, std::function<void(const std::string&)> log)
    : config_(config), log_(std::move(log)), spec_(load_spec(config)), camera_(spec_.camera)
{
    if (config_.sub_step < std::chrono::microseconds(100) || config_.sub_step > std::chrono::milliseconds(20))
        throw adas::error("sub_step " + std::to_string(to_seconds(config_.sub_step)) +
                          " s is out of range (use 0.0001 .. 0.02 s; 0.001 is the default)");
    if (!(config_.surface_friction > 0) || config_.surface_friction > 2)
        throw adas::error("surface_friction " + std::to_string(config_.surface_friction) +
                          " is out of range (use a factor > 0 and <= 2; 1 is dry asphalt)");
    if (!(config_.split_friction_left > 0) || config_.split_friction_left > 2 || !(config_.split_friction_right > 0) ||
        config_.split_friction_right > 2)
        throw adas::error("split_friction_left/right " + std::to_string(config_.split_friction_left) + "/" +
                          std::to_string(config_.split_friction_right) + " are out of range (factors > 0 and <= 2; 1: none)");
    if (std::abs(config_.road_camber_rad) > 0.2)
        throw adas::error("road_camber " + std::to_string(config_.road_camber_rad) + " rad is out of range (|θ| <= 0.2 rad)");
    if (config_.wind_gust_duration_s < 0 || config_.split_friction_duration_s < 0)
        throw adas::error("wind_gust_duration and split_friction_duration must not be negative");
    disturbances_.camber_force_n = -spec_.mass_kg * 9.81 * std::sin(config_.road_camber_rad);
    disturbances_.any = config_.wind_gust_n != 0 || config_.road_camber_rad != 0 || config_.split_friction_left != 1 ||
                        config_.split_friction_right != 1;
    if (!config_.net.empty()) {
        net_file_ = resolve_net_file(config_.net, config_.search_dirs);
        network_ = std::make_unique<road_network>(road_network::load(net_file_, spec_.sumo_vclass));
        road_ = std::make_unique<road_geometry>(*network_);
    } else {
        road_ = std::make_unique<road_geometry>();
    }
    model_ = std::make_unique<vehicle_model>(spec_, road_->ground(), road_->road_surface());

    pose2 start{config_.start_x_m, config_.start_y_m, config_.start_yaw_rad};
    if (!config_.trajectory.empty()) {
        trajectory_ = std::make_unique<trajectory>(trajectory::load(
            config_.trajectory, config_.trajectory_vehicle, spec_.front_overhang_m + spec_.cg_to_front_axle_m));
        const auto p0 = trajectory_->at(trajectory_->points().front().t_s);
        config_.start_edge.clear();
        start = {p0.x_m, p0.y_m, p0.yaw_rad};
        if (road_->has_elevation()) start.z_m = road_->ground_z(vec2(start.x_m, start.y_m));
        config_.start_speed_m_s = p0.speed_m_s;
        config_.start_gear = 0;
    }
    if (!config_.start_edge.empty()) {
        if (!network_)
            throw adas::error("start_edge '" + config_.start_edge + "' needs a net (set the parameter net, or give start_x/start_y/start_yaw)");
        const net_lane& lane = network_->lane(config_.start_edge, config_.start_lane);
        start = network_->lane_pose(lane, config_.start_pos_m);
    } else if (road_->has_elevation()) {
        start.z_m = road_->ground_z(vec2(start.x_m, start.y_m)); // the highest road there (or the plane)
    }
    model_->place(start, config_.start_speed_m_s, config_.start_gear);
    set_weather(config_.conditions);
    inputs_.gear_cmd = config_.start_gear;
    update_outputs();
}

vehicle_simulation::~vehicle_simulation() = default;

void vehicle_simulation::set_weather(const weather& w)
{
    if (!(w.precipitation_mm_h >= 0) || !(w.visibility_m >= 0))
        throw adas::error("weather: precipitation " + std::to_string(w.precipitation_mm_h) + " mm/h and visibility " +
                          std::to_string(w.visibility_m) + " m must not be negative");
    config_.conditions = w;
    model_->set_surface_friction(config_.surface_friction * wet_friction_factor(w.precipitation_mm_h));
}

void vehicle_simulation::follow_trajectory()
{
    const double t = to_seconds(elapsed_) + trajectory_->points().front().t_s;
    const auto p = trajectory_->at(t);
    pose2 pose{p.x_m, p.y_m, p.yaw_rad};
    if (road_->has_elevation()) pose.z_m = road_->ground_z(vec2(p.x_m, p.y_m));
    // The commanded gear, unless it would over-rev (then the highest one that does not); neutral at a standstill.
    int gear = inputs_.gear_cmd > 0 ? std::min(inputs_.gear_cmd, spec_.forward_gears()) : trajectory_gear_;
    auto over_revs = [&](int g) {
        return g > 0 && std::abs(p.speed_m_s) / spec_.tyre.radius_m * spec_.gearbox.forward_ratios[g - 1] *
                                spec_.gearbox.final_drive > 0.98 * spec_.engine.rev_limit_rpm * 3.14159265358979323846 / 30;
    };
    while (gear > 0 && gear < spec_.forward_gears() && over_revs(gear)) ++gear;
    if (over_revs(gear)) gear = 0;
    trajectory_gear_ = gear;
    model_->place(pose, std::max(p.speed_m_s, 0.0), gear);
}

void vehicle_simulation::step(sim_duration h)
{
    if (h < sim_duration::zero()) throw adas::error("step: negative step size " + std::to_string(to_seconds(h)) + " s");
    if (trajectory_) {
        const double v0 = outputs_.speed_m_s;
        elapsed_ += h;
        follow_trajectory();
        update_outputs();
        const double t = to_seconds(elapsed_) + trajectory_->points().front().t_s;
        outputs_.speed_m_s = trajectory_->at(t).speed_m_s;
        outputs_.yaw_rate_rad_s = trajectory_->yaw_rate_at(t);
        outputs_.accel_long_m_s2 = to_seconds(h) > 0 ? (outputs_.speed_m_s - v0) / to_seconds(h) : 0.0;
        outputs_.accel_lat_m_s2 = outputs_.speed_m_s * outputs_.yaw_rate_rad_s;
        outputs_.clutch_released = true;
        return;
    }
    const auto full = h / config_.sub_step;
    const sim_duration rest = h - full * config_.sub_step;
    for (std::int64_t i = 0; i < full; ++i) sub_step(to_seconds(config_.sub_step));
    if (rest > sim_duration::zero()) sub_step(to_seconds(rest));
    elapsed_ += h;
    update_outputs();
}

void vehicle_simulation::sub_step(double dt_s)
{
    const config_disturbances& d = disturbances_;
    if (d.any) {
        const double t = sub_time_s_;
        vehicle_model::disturbance now;
        now.lateral_force_n = d.camber_force_n;
        if (config_.wind_gust_n != 0 && config_.wind_gust_duration_s > 0 && t >= config_.wind_gust_start_s &&
            t < config_.wind_gust_start_s + config_.wind_gust_duration_s) {
            const double u = (t - config_.wind_gust_start_s) / config_.wind_gust_duration_s; // 0..1
            const double edge = 0.25;
            const double shape = u < edge ? 0.5 - 0.5 * std::cos(3.14159265358979323846 * u / edge)
                                 : u > 1 - edge ? 0.5 - 0.5 * std::cos(3.14159265358979323846 * (1 - u) / edge)
                                                : 1.0;
            now.lateral_force_n += config_.wind_gust_n * shape;
        }
        if (t >= config_.split_friction_start_s &&
            (config_.split_friction_duration_s <= 0 || t < config_.split_friction_start_s + config_.split_friction_duration_s)) {
            now.friction_left = config_.split_friction_left;
            now.friction_right = config_.split_friction_right;
        }
        model_->set_disturbance(now);
    }
    sub_time_s_ += dt_s;
    vehicle_controls c;
    c.throttle = inputs_.throttle;
    c.brake = inputs_.brake;
    c.steer_rad = inputs_.adas_steer_active ? inputs_.steer_adas_rad : inputs_.steer_driver_rad;
    c.gear_cmd = inputs_.gear_cmd;
    if (auto message = model_->step(c, dt_s); message && log_) log_(*message);
}

void vehicle_simulation::update_outputs()
{
    const vehicle_model& m = *model_;
    simulation_outputs& o = outputs_;
    const vec3 cg = m.position();
    o.x_m = cg.x();
    o.y_m = cg.y();
    o.z_m = cg.z();
    o.yaw_rad = m.yaw_rad();
    o.speed_m_s = m.forward_speed_m_s();
    o.yaw_rate_rad_s = m.yaw_rate_rad_s();
    o.engine_rpm = m.engine_rpm();
    o.gear = m.gearbox().gear();
    o.clutch_released = m.gearbox().clutch_released();
    const vec3 front = m.body_point(vec3(spec_.cg_to_front_axle_m + spec_.front_overhang_m, 0, 0));
    o.front_x_m = front.x();
    o.front_y_m = front.y();
    o.accel_long_m_s2 = m.accel_long_m_s2();
    o.accel_lat_m_s2 = m.accel_lat_m_s2();
    o.steer_rad = m.steer_rad();
    o.clutch = m.clutch_engagement();
    o.gear_status = static_cast<int>(m.gearbox().status());
    o.mu = m.surface_mu();
    o.pitch_rad = m.pitch_rad();
    o.roll_rad = m.roll_rad();
    // The camera's measuring point: on the ground below the body's x axis, x_from_cg ahead of the CG (on a net with
    // elevation: the road's height there, by a ray down from 1 m above that body point).
    const vec3 p = m.body_point(vec3(spec_.camera.x_from_cg_m, 0, 0));
    const vec2 p2(p.x(), p.y());
    const double ground_z = road_->has_elevation() ? road_->ground_z(p2, p.z() + 1.0) : 0.0;
    o.lane = camera_.read(*road_, p2, o.yaw_rad, config_.conditions.visibility_m, ground_z);
}

} // namespace adas::vehicle
