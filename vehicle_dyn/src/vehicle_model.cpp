#include "adas/vehicle/vehicle_model.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "adas/core/error.h"

namespace adas::vehicle {

namespace {

constexpr double gravity_m_s2 = 9.81;
constexpr double air_density_kg_m3 = 1.2;
/// A clutch or brake "sticks" with a slip speed of at most this much at full capacity (regularised Coulomb
/// friction, solved implicitly: no chatter, and the stuck state holds the engine to within 2 rpm of the gearbox).
constexpr double clutch_stick_rad_s = 0.2;
constexpr double brake_stick_rad_s = 0.1;
/// The bump stop is this much stiffer than the spring.
constexpr double bump_stop_factor = 20.0;

vec3 to_vec3(const dReal* v) { return {v[0], v[1], v[2]}; }

bool is_front(int i) { return i == front_left || i == front_right; }

} // namespace

struct vehicle_model::ode_world {
    dWorldID world = nullptr;
    dBodyID body = nullptr;
    dGeomID wheel_ray = nullptr;
    ode_world()
    {
        world = dWorldCreate();
        dWorldSetGravity(world, 0, 0, -gravity_m_s2);
        dWorldSetAutoDisableFlag(world, 0);
        body = dBodyCreate(world);
        wheel_ray = dCreateRay(nullptr, 1.0);
        dGeomSetCategoryBits(wheel_ray, 0);
        dGeomSetCollideBits(wheel_ray, category_ground);
        dGeomRaySetClosestHit(wheel_ray, 1); // on the road mesh: the nearest triangle, not any
    }
    ~ode_world()
    {
        dGeomDestroy(wheel_ray);
        dBodyDestroy(body);
        dWorldDestroy(world);
    }
};

vehicle_model::vehicle_model(const vehicle_spec& spec, dGeomID ground, dGeomID road_surface)
    : spec_(spec), ode_world_(std::make_unique<ode_world>()), ground_(ground), road_surface_(road_surface), tyre_(spec.tyre), engine_(spec.engine),
      transmission_(spec), launch_(spec)
{
    tyre_.set_nominal_load(spec_.mass_kg * gravity_m_s2 / 4);

    dMass m;
    dMassSetZero(&m);
    dMassSetParameters(&m, spec_.mass_kg, 0, 0, 0, spec_.inertia_roll_kg_m2, spec_.inertia_pitch_kg_m2,
                       spec_.inertia_yaw_kg_m2, 0, 0, 0);
    dBodySetMass(ode_world_->body, &m);

    // Strut tops: at rest every spring carries its static load, so the body sits level at cg_height.
    const double a = spec_.cg_to_front_axle_m, b = spec_.cg_to_rear_axle_m();
    for (int i = 0; i < 4; ++i) {
        const bool front = is_front(i);
        const bool left = i == front_left || i == rear_left;
        const double track = front ? spec_.track_front_m : spec_.track_rear_m;
        const double static_compression = static_load_n(front) / spec_.spring_n_per_m;
        if (static_compression > 0.9 * spec_.travel_m)
            throw adas::error(spec_.file.string() + ": suspension.spring_n_per_m: " + std::to_string(spec_.spring_n_per_m) +
                              " N/m compresses " + std::to_string(static_compression) + " m under the static load of a " +
                              (front ? "front" : "rear") + " wheel, more than 90 % of travel_m " +
                              std::to_string(spec_.travel_m) + " (stiffen the spring or give more travel)");
        wheel_state& w = wheels_[i];
        w.attachment_body = vec3(front ? a : -b, left ? track / 2 : -track / 2,
                                 spec_.tyre.radius_m + (spec_.travel_m - static_compression) - spec_.cg_height_m);
    }
    place({}, 0, 0);
}

vehicle_model::~vehicle_model() = default;

double vehicle_model::static_load_n(bool front) const
{
    const double a = spec_.cg_to_front_axle_m, b = spec_.cg_to_rear_axle_m();
    const double axle = spec_.mass_kg * gravity_m_s2 * (front ? b : a) / spec_.wheelbase_m;
    return axle / 2;
}

void vehicle_model::place(const pose2& pose, double speed_m_s, int gear)
{
    dBodyID body = ode_world_->body;
    if (!road_surface_) {
        dBodySetPosition(body, pose.x_m, pose.y_m, spec_.cg_height_m);
        dMatrix3 r;
        dRFromAxisAndAngle(r, 0, 0, 1, pose.yaw_rad);
        dBodySetRotation(body, r);
        dBodySetLinearVel(body, speed_m_s * std::cos(pose.yaw_rad), speed_m_s * std::sin(pose.yaw_rad), 0);
    } else {
        place_on_road(pose, speed_m_s);
    }
    dBodySetAngularVel(body, 0, 0, 0);
    dBodySetForce(body, 0, 0, 0);
    dBodySetTorque(body, 0, 0, 0);
    for (int i = 0; i < 4; ++i) {
        wheel_state& w = wheels_[i];
        w.omega_rad_s = speed_m_s / spec_.tyre.radius_m;
        w.steer_rad = 0;
        w.compression_m = static_load_n(is_front(i)) / spec_.spring_n_per_m;
        w.load_n = static_load_n(is_front(i));
        w.fx_n = w.fy_n = w.kappa = w.slip_angle_rad = 0;
        w.contact = true;
    }
    steer_rad_ = 0;
    if (gear < -1 || gear > spec_.forward_gears())
        throw adas::error("start_gear " + std::to_string(gear) + " is not a gear of " + spec_.name +
                          " (use -1, 0 or 1.." + std::to_string(spec_.forward_gears()) + ")");
    transmission_.reset(gear);
    const double input = std::abs(transmission_.ratio_of(gear) * speed_m_s / spec_.tyre.radius_m);
    engine_rad_s_ = std::max(engine_.idle_rad_s(), input);
    if (input > engine_.rev_limit_rad_s())
        throw adas::error("start_speed " + std::to_string(speed_m_s) + " m/s in start_gear " + std::to_string(gear) +
                          " puts the engine above its rev limit (choose a higher gear or a lower speed)");
    launch_.reset(gear != 0 && input > 1.10 * engine_.idle_rad_s());
    clutch_engagement_ = gear != 0 && launch_.locked() ? 1.0 : 0.0;
    engine_torque_nm_ = 0;
    accel_long_ = accel_lat_ = 0;
}

void vehicle_model::place_on_road(const pose2& pose, double speed_m_s)
{
    // The ground under the four wheels of the level car at the pose, by rays straight down.
    const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
    dVector4 plane;
    dGeomPlaneGetParams(ground_, plane);
    const double top = pose.z_m + 2.0;
    dGeomID ray = ode_world_->wheel_ray;
    dGeomRaySetLength(ray, std::max(top - plane[3], 0.0) + 1.0);
    std::array<double, 4> z{};
    for (int i = 0; i < 4; ++i) {
        const vec3& a = wheels_[i].attachment_body;
        dGeomRaySet(ray, pose.x_m + c * a.x() - s * a.y(), pose.y_m + s * a.x() + c * a.y(), top, 0, 0, -1);
        dContactGeom hit;
        z[i] = nearest_ground_hit(ray, ground_, road_surface_, hit) ? top - hit.depth : pose.z_m;
    }
    // The plane through them (front/rear and left/right means): pitch along the heading, roll across it.
    const double zf = 0.5 * (z[front_left] + z[front_right]), zr = 0.5 * (z[rear_left] + z[rear_right]);
    const double zl = 0.5 * (z[front_left] + z[rear_left]), zrt = 0.5 * (z[front_right] + z[rear_right]);
    const double track = 0.5 * (spec_.track_front_m + spec_.track_rear_m);
    const double climb = std::atan2(zf - zr, spec_.wheelbase_m), bank = std::atan2(zl - zrt, track);
    const Eigen::Matrix3d rot = (Eigen::AngleAxisd(pose.yaw_rad, vec3::UnitZ()) *
                                 Eigen::AngleAxisd(-climb, vec3::UnitY()) * Eigen::AngleAxisd(bank, vec3::UnitX()))
                                    .toRotationMatrix();
    // The CG above the ground point below it, at cg_height perpendicular to that plane.
    const double z_ground = zr + (zf - zr) * spec_.cg_to_rear_axle_m() / spec_.wheelbase_m;
    dBodySetPosition(ode_world_->body, pose.x_m, pose.y_m, z_ground + spec_.cg_height_m / rot(2, 2));
    dMatrix3 r;
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r[i * 4 + j] = rot(i, j);
        r[i * 4 + 3] = 0;
    }
    dBodySetRotation(ode_world_->body, r);
    const vec3 v = speed_m_s * rot.col(0);
    dBodySetLinearVel(ode_world_->body, v.x(), v.y(), v.z());
}

vec3 vehicle_model::position() const { return to_vec3(dBodyGetPosition(ode_world_->body)); }
vec3 vehicle_model::velocity() const { return to_vec3(dBodyGetLinearVel(ode_world_->body)); }
vec3 vehicle_model::angular_velocity() const { return to_vec3(dBodyGetAngularVel(ode_world_->body)); }

Eigen::Matrix3d vehicle_model::rotation() const
{
    const dReal* r = dBodyGetRotation(ode_world_->body); // 3×4, row major
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m(i, j) = r[i * 4 + j];
    return m;
}

double vehicle_model::yaw_rad() const
{
    const Eigen::Matrix3d r = rotation();
    return std::atan2(r(1, 0), r(0, 0));
}
double vehicle_model::pitch_rad() const { return std::asin(std::clamp(-rotation()(2, 0), -1.0, 1.0)); }
double vehicle_model::roll_rad() const { return std::asin(std::clamp(rotation()(2, 1), -1.0, 1.0)); }
double vehicle_model::forward_speed_m_s() const { return velocity().dot(rotation().col(0)); }
double vehicle_model::lateral_speed_m_s() const { return velocity().dot(rotation().col(1)); }
double vehicle_model::yaw_rate_rad_s() const { return angular_velocity().z(); }
vec3 vehicle_model::body_point(const vec3& p_body) const { return position() + rotation() * p_body; }

std::optional<std::string> vehicle_model::step(const vehicle_controls& in, double dt)
{
    dBodyID body = ode_world_->body;
    const vec3 p = position(), v = velocity(), w = angular_velocity();
    const Eigen::Matrix3d rot = rotation();
    const vec3 ex = rot.col(0), ez = rot.col(2);
    const double speed = v.dot(ex);
    const double r = spec_.tyre.radius_m;
    const bool front_driven = spec_.driven == driven_axle::front;
    const int dl = front_driven ? front_left : rear_left, dr = front_driven ? front_right : rear_right;

    // Gear shift sequence (acts on gear_cmd only; see transmission).
    const double axle_omega = 0.5 * (wheels_[dl].omega_rad_s + wheels_[dr].omega_rad_s);
    auto message = transmission_.update(dt, in.gear_cmd, speed, axle_omega);

    // Steering: clamp, rate limit, then Ackermann angles of the two front wheels.
    const double cmd = std::clamp(in.steer_rad, -spec_.max_steer_rad, spec_.max_steer_rad);
    const double max_change = spec_.max_steer_rate_rad_s * dt;
    steer_rad_ += std::clamp(cmd - steer_rad_, -max_change, max_change);
    {
        const double t = std::tan(steer_rad_), L = spec_.wheelbase_m, half = 0.5 * spec_.track_front_m;
        // Inner wheel on a tighter circle: tan δ_left = L·tanδ/(L − t/2·tanδ); parallel steering when ackermann = 0.
        const double left = std::atan(L * t / (L - spec_.ackermann * half * t));
        const double right = std::atan(L * t / (L + spec_.ackermann * half * t));
        wheels_[front_left].steer_rad = left;
        wheels_[front_right].steer_rad = right;
        wheels_[rear_left].steer_rad = wheels_[rear_right].steer_rad = 0;
    }

    // Suspension: a ray from each strut top along −z_body finds the ground.
    std::array<double, 4> rate{};
    std::array<vec3, 4> contact_point{};
    const vec3 up(0, 0, 1);
    std::array<vec3, 4> normal{up, up, up, up}; ///< ground normal at the contact, upwards
    const double strut = spec_.travel_m + r;
    dGeomRaySetLength(ode_world_->wheel_ray, strut);
    for (int i = 0; i < 4; ++i) {
        wheel_state& ws = wheels_[i];
        const vec3 top = p + rot * ws.attachment_body;
        const vec3 down = -ez;
        dGeomRaySet(ode_world_->wheel_ray, top.x(), top.y(), top.z(), down.x(), down.y(), down.z());
        dContactGeom c;
        ws.contact = nearest_ground_hit(ode_world_->wheel_ray, ground_, road_surface_, c);
        if (ws.contact) {
            ws.compression_m = strut - c.depth;
            rate[i] = down.dot(v + w.cross(top - p));
            contact_point[i] = to_vec3(c.pos);
            if (road_surface_) { // the mesh's triangle normal (ODE's sign depends on the winding: make it point up)
                const vec3 n = to_vec3(c.normal);
                normal[i] = n.z() < 0 ? -n : n;
            }
        } else {
            ws.compression_m = 0;
            rate[i] = 0;
        }
    }
    std::array<double, 4> fz{};
    for (int i = 0; i < 4; ++i) {
        const wheel_state& ws = wheels_[i];
        if (!ws.contact) continue;
        const int partner = i ^ 1; // left ↔ right on the same axle
        double f = spec_.spring_n_per_m * ws.compression_m + spec_.damper_n_s_per_m * rate[i] +
                   spec_.anti_roll_n_per_m * (ws.compression_m - wheels_[partner].compression_m);
        if (ws.compression_m > spec_.travel_m)
            f += bump_stop_factor * spec_.spring_n_per_m * (ws.compression_m - spec_.travel_m);
        fz[i] = std::max(0.0, f);
    }

    // Tyres at the current wheel speeds, and their slope in ω for the implicit spin update. The tyre's frame lies in
    // the ground's plane at the contact (x along the wheel heading projected into it, y left in it), the normal
    // force along the ground normal: on a grade the ground's reaction then leaves the weight's component along the
    // slope to the tyres, and a car without brakes rolls down.
    std::array<vec3, 4> fwd{}, lat{};
    std::array<double, 4> vx{}, vy{}, mu{}, f0{}, k_omega{}, friction{};
    const double brake = std::clamp(in.brake, 0.0, 1.0);
    for (int i = 0; i < 4; ++i) {
        wheel_state& ws = wheels_[i];
        const vec3 heading_body(std::cos(ws.steer_rad), std::sin(ws.steer_rad), 0);
        vec3 f = rot * heading_body;
        if (road_surface_) f -= f.dot(normal[i]) * normal[i];
        else f.z() = 0; // the plane z = 0 (kept as it was: bit-identical results on flat nets)
        fwd[i] = f.normalized();
        lat[i] = normal[i].cross(fwd[i]);
        ws.load_n = fz[i];
        if (!ws.contact || fz[i] <= 0) continue;
        const vec3 vc = v + w.cross(contact_point[i] - p);
        vx[i] = vc.dot(fwd[i]);
        vy[i] = vc.dot(lat[i]);
        const double side = (i == front_left || i == rear_left) ? disturbance_.friction_left : disturbance_.friction_right;
        mu[i] = tyre_.mu_at_load(surface_mu() * side, fz[i]);
        const tyre_force tf = tyre_.force(tyre_.slip(ws.omega_rad_s, vx[i], vy[i]), fz[i], mu[i]);
        f0[i] = tf.fx_n;
        k_omega[i] = tf.dfx_dkappa_n * r / std::max(std::abs(vx[i]), spec_.tyre.low_speed_m_s);
    }
    for (int i = 0; i < 4; ++i) {
        const double share = is_front(i) ? spec_.brake_front_share : 1.0 - spec_.brake_front_share;
        // Rolling resistance acts like a small brake: a Coulomb torque against the spin.
        friction[i] = brake * spec_.max_brake_torque_nm * share / 2 + spec_.tyre.rolling_resistance * fz[i] * r;
    }

    // Engine and clutch.
    double throttle = transmission_.throttle_cut() ? 0.0 : std::clamp(in.throttle, 0.0, 1.0);
    // While the clutch closes after a shift the throttle comes back with it (an AMT's torque ramp), so the engine
    // does not flare up before the clutch takes hold.
    if (transmission_.phase() == shift_phase::closing) throttle *= transmission_.actuator();
    if (spec_.max_speed_m_s) throttle *= std::clamp((*spec_.max_speed_m_s - speed) / 0.5, 0.0, 1.0);
    const double ratio = transmission_.ratio();
    const double launch = launch_.update(engine_rad_s_, ratio * axle_omega, throttle);
    clutch_engagement_ = ratio == 0 ? 0.0 : std::min(transmission_.actuator(), launch);
    engine_torque_nm_ = engine_.torque(engine_rad_s_, throttle);

    std::array<double, 4> omega_new{};
    double engine_new = engine_rad_s_;
    solve_driven_axle(dt, engine_torque_nm_, clutch_engagement_ * spec_.clutch.max_torque_nm, ratio, f0, k_omega,
                      friction, omega_new, engine_new);
    for (int i = 0; i < 4; ++i)
        if (i != dl && i != dr) omega_new[i] = solve_free_wheel(dt, i, f0[i], k_omega[i], friction[i]);
    engine_rad_s_ = std::max(0.0, engine_new); // the engine cannot turn backwards (no stall model: the governor holds idle)

    // Tyre forces at the new wheel speeds onto the chassis, at the contact points.
    for (int i = 0; i < 4; ++i) {
        wheel_state& ws = wheels_[i];
        ws.omega_rad_s = omega_new[i];
        if (!ws.contact || fz[i] <= 0) {
            ws.fx_n = ws.fy_n = ws.kappa = ws.slip_angle_rad = 0;
            continue;
        }
        const tyre_slip sl = tyre_.slip(ws.omega_rad_s, vx[i], vy[i]);
        const tyre_force tf = tyre_.force(sl, fz[i], mu[i]);
        ws.fx_n = tf.fx_n;
        ws.fy_n = tf.fy_n;
        ws.kappa = sl.kappa;
        ws.slip_angle_rad = std::atan(sl.tan_alpha);
        const vec3 f = tf.fx_n * fwd[i] + tf.fy_n * lat[i] + fz[i] * normal[i];
        dBodyAddForceAtPos(body, f.x(), f.y(), f.z(), contact_point[i].x(), contact_point[i].y(), contact_point[i].z());
    }
    // Aerodynamic drag at the CG (no lift, no pitching moment).
    {
        const vec3 vh(v.x(), v.y(), 0);
        const vec3 drag = -0.5 * air_density_kg_m3 * spec_.drag_coefficient * spec_.frontal_area_m2 * vh.norm() * vh;
        dBodyAddForce(body, drag.x(), drag.y(), drag.z());
    }
    if (disturbance_.lateral_force_n != 0) dBodyAddRelForce(body, 0, disturbance_.lateral_force_n, 0);

    dWorldStep(ode_world_->world, dt);

    const vec3 dv = (velocity() - v) / dt;
    const Eigen::Matrix3d rot_new = rotation();
    accel_long_ = dv.dot(rot_new.col(0));
    accel_lat_ = dv.dot(rot_new.col(1));
    return message;
}

void vehicle_model::solve_driven_axle(double dt, double engine_torque, double clutch_capacity, double ratio,
                                      const std::array<double, 4>& f0, const std::array<double, 4>& k_omega,
                                      const std::array<double, 4>& friction, std::array<double, 4>& omega_new,
                                      double& engine_new) const
{
    // Unknowns x = (ω_engine, ω_left, ω_right) at the end of the step (implicit Euler, tyre force linearised):
    //   I_e/dt·(ω_e' − ω_e) = T_e − T_c
    //   I_w/dt·(ω_j' − ω_j) = η·G/2·T_c − r·(F0_j + K_j·(ω_j' − ω_j)) − T_bj
    // with the clutch torque T_c = c·(ω_e' − G·(ω_l' + ω_r')/2) while it sticks, ±capacity while it slips, and
    // the brake torques T_bj = c_j·ω_j' (sticking) or ±capacity (slipping). Each element starts in the state its
    // current relative speed suggests; a sticking one that would need more than its capacity slips in the
    // direction it pushed, a slipping one whose relative speed went through zero sticks; solve again until nothing
    // changes (at most a fixed number of rounds, so the cost and the result are deterministic).
    const bool front_driven = spec_.driven == driven_axle::front;
    const int idx[2] = {front_driven ? front_left : rear_left, front_driven ? front_right : rear_right};
    const double ie = spec_.engine.inertia_kg_m2, iw = spec_.tyre.wheel_inertia_kg_m2, r = spec_.tyre.radius_m;
    const double g = ratio, eta = spec_.gearbox.efficiency;
    const double omega[3] = {engine_rad_s_, wheels_[idx[0]].omega_rad_s, wheels_[idx[1]].omega_rad_s};
    const Eigen::RowVector3d clutch_row(1.0, -g / 2, -g / 2); // relative speed ω_e − G·(ω_l + ω_r)/2
    const Eigen::RowVector3d wheel_rows[2] = {{0, 1, 0}, {0, 0, 1}};

    struct element {
        Eigen::RowVector3d relative; ///< relative speed = relative·x
        double capacity = 0, stiffness = 0, slip_torque = 0;
        bool active = false, stick = false;
    };
    auto make = [&](const Eigen::RowVector3d& relative, double capacity, double stick_speed) {
        element e;
        e.relative = relative;
        if (capacity <= 1e-9) return e;
        e.active = true;
        e.capacity = capacity;
        e.stiffness = capacity / stick_speed;
        const double now = relative.dot(Eigen::Vector3d(omega[0], omega[1], omega[2]));
        e.stick = std::abs(now) <= 2 * stick_speed;
        e.slip_torque = std::copysign(capacity, now);
        return e;
    };
    // Element k's torque T enters the equations (left-hand side) as T·effect[k].
    element elements[3] = {make(clutch_row, g != 0 ? clutch_capacity : 0.0, clutch_stick_rad_s),
                           make(wheel_rows[0], friction[idx[0]], brake_stick_rad_s),
                           make(wheel_rows[1], friction[idx[1]], brake_stick_rad_s)};
    const Eigen::Vector3d effect[3] = {{1.0, -eta * g / 2, -eta * g / 2}, {0, 1, 0}, {0, 0, 1}};

    Eigen::Vector3d x(omega[0], omega[1], omega[2]);
    for (int round = 0; round < 6; ++round) {
        Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b;
        a(0, 0) = ie / dt;
        b(0) = ie / dt * omega[0] + engine_torque;
        for (int j = 0; j < 2; ++j) {
            const double diag = iw / dt + r * k_omega[idx[j]];
            a(1 + j, 1 + j) = diag;
            b(1 + j) = diag * omega[1 + j] - r * f0[idx[j]];
        }
        for (int k = 0; k < 3; ++k) {
            const element& e = elements[k];
            if (!e.active) continue;
            if (e.stick) a += e.stiffness * effect[k] * e.relative;
            else b -= e.slip_torque * effect[k];
        }
        x = a.partialPivLu().solve(b);
        bool changed = false;
        for (element& e : elements) {
            if (!e.active) continue;
            const double rel = e.relative.dot(x);
            if (e.stick && std::abs(e.stiffness * rel) > e.capacity) {
                e.stick = false;
                e.slip_torque = std::copysign(e.capacity, rel);
                changed = true;
            } else if (!e.stick && rel * e.slip_torque < 0) { // slipped through zero within the step
                e.stick = true;
                changed = true;
            }
        }
        if (!changed) break;
    }
    engine_new = x(0);
    omega_new[idx[0]] = x(1);
    omega_new[idx[1]] = x(2);
}

double vehicle_model::solve_free_wheel(double dt, int i, double f0, double k_omega, double friction) const
{
    // I_w/dt·(ω' − ω) = −r·(F0 + K·(ω' − ω)) − T_b, the brake sticking (T_b = c·ω') or slipping (±capacity).
    const double iw = spec_.tyre.wheel_inertia_kg_m2, r = spec_.tyre.radius_m;
    const double omega = wheels_[i].omega_rad_s;
    const double diag = iw / dt + r * k_omega;
    const double rhs = diag * omega - r * f0;
    if (friction <= 1e-9) return rhs / diag;
    const double c = friction / brake_stick_rad_s;
    const double stuck = rhs / (diag + c);
    if (std::abs(c * stuck) <= friction) return stuck;
    return (rhs - std::copysign(friction, stuck)) / diag;
}

} // namespace adas::vehicle
