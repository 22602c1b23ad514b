// The driver model (docs/driver.md "Model").
#include "adas/driver/driver_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "adas/core/error.h"

namespace adas::driver {
namespace {

double clamp(double x, double lo, double hi) { return std::min(std::max(x, lo), hi); }

/// The angle in (−π, π].
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

} // namespace

double idm_acceleration(const driver_params& p, double v, double v0, double gap, double v_leader)
{
    const double vp = std::max(v, 0.0);
    double a = p.max_accel * (1.0 - std::pow(vp / v0, p.accel_exponent));
    if (gap >= 0) {
        const double dv = vp - v_leader;
        const double s_star =
            p.min_gap + std::max(0.0, vp * p.time_headway + vp * dv / (2.0 * std::sqrt(p.max_accel * p.comfort_decel)));
        const double s = std::max(gap, 0.1); // at or past the obstacle: the strongest braking, never a division by 0
        a -= p.max_accel * (s_star / s) * (s_star / s);
    }
    return a;
}

driver_model::driver_model(driver_params params, std::vector<manoeuvre> manoeuvres)
    : p_(std::move(params)), manoeuvres_(std::move(manoeuvres)), fired_(manoeuvres_.size(), false), rng_(p_.seed),
      lka_mode_(p_.lka_mode)
{
    if (!p_.route_mode()) return;
    for (double v : {p_.look_ahead_min, p_.max_lateral_accel, p_.lane_change_min_length})
        if (!(v > 0)) throw adas::error("look_ahead_min, max_lateral_accel and lane_change_min_length must be positive");
    if (!(p_.look_ahead_max >= p_.look_ahead_min))
        throw adas::error("look_ahead_max (" + std::to_string(p_.look_ahead_max) + " m) must not be below look_ahead_min (" +
                          std::to_string(p_.look_ahead_min) + " m)");
    for (double v : {p_.look_ahead_base, p_.look_ahead_time, p_.lane_change_time, p_.lane_change_margin,
                     p_.lka_off_before_turn, p_.lka_on_after})
        if (!(v >= 0)) throw adas::error("look_ahead_base, look_ahead_time, lane_change_time, lane_change_margin, "
                                         "lka_off_before_turn and lka_on_after must not be negative");
    route_state r;
    try {
        r.net = std::make_shared<const vehicle::road_network>(vehicle::road_network::load(p_.net, p_.vclass));
    } catch (const adas::error& e) {
        throw adas::error(std::string("driver parameter net: ") + e.what());
    }
    try {
        r.legs = vehicle::check_route(*r.net, split_route(p_.route));
    } catch (const adas::error& e) {
        throw adas::error(std::string("driver parameter route: ") + e.what());
    }
    route_ = std::move(r);
    // Planned from the rightmost lane until the first step shows where the vehicle is.
    plan_route(0, 0.0);
    notes_.clear();
}

void driver_model::plan_route(int start_lane, double start_pos)
{
    route_state& r = *route_;
    lane_change_rules rules;
    rules.time_s = p_.lane_change_time;
    rules.min_length_m = p_.lane_change_min_length;
    rules.margin_m = p_.lane_change_margin;
    rules.speed_factor = p_.speed_factor;
    r.path = route_path::plan(*r.net, r.legs, start_lane, start_pos, rules);
    for (const auto& n : r.path.notes()) notes_.push_back("route: " + n);
    // The LKA of the ADAS keeps a lane by its lines: off where the path leaves them (lane changes, junctions, just
    // before a turn), back on after lka_on_after metres of a normal lane.
    r.lka_off.clear();
    for (const path_piece& pc : r.path.pieces()) {
        if (pc.what == path_piece::kind::lane) continue;
        const double before = pc.what == path_piece::kind::internal && pc.turn ? p_.lka_off_before_turn : 0.0;
        r.lka_off.emplace_back(pc.begin_m - before, pc.end_m + p_.lka_on_after);
    }
    std::sort(r.lka_off.begin(), r.lka_off.end());
    std::vector<std::pair<double, double>> merged;
    for (const auto& iv : r.lka_off) {
        if (!merged.empty() && iv.first <= merged.back().second) merged.back().second = std::max(merged.back().second, iv.second);
        else merged.push_back(iv);
    }
    r.lka_off = std::move(merged);
    diag_.route_length = r.path.length();
}

void driver_model::locate(const driver_inputs& in)
{
    route_state& r = *route_;
    const vec2 dir(std::cos(in.yaw), std::sin(in.yaw));
    const vec2 cg(in.x, in.y);
    const vec2 front = cg + p_.front_axle_offset * dir, rear = cg - (p_.wheelbase - p_.front_axle_offset) * dir;
    path_projection pf, pr;
    if (!r.located) {
        // The first step: which lane of the first edge the vehicle is on decides the lane plan.
        const vehicle::net_edge& first = r.net->edges()[r.legs.front().edge];
        const lane_position lp = locate_on_edge(*r.net, first, front);
        if (!(lp.distance_m <= 10.0)) {
            char where[96];
            std::snprintf(where, sizeof where, "(%.1f, %.1f) is %.0f m", front.x(), front.y(), lp.distance_m);
            throw adas::error(std::string("driver: the vehicle's measuring point ") + where + " from the route's first "
                              "edge '" + first.id + "': start the vehicle on it (vehicle parameter start_edge=" + first.id +
                              ") and connect the vehicle's x, y and yaw to the driver's");
        }
        plan_route(lp.lane, lp.pos_m);
        // search the first edge and its junction only: a route may come back past its start
        double first_end = r.path.pieces().front().end_m;
        for (const path_piece& pc : r.path.pieces())
            if (pc.leg == 0) first_end = pc.end_m;
        pf = r.path.project(front, 0.0, first_end);
        pr = r.path.project(rear, 0.0, first_end);
        r.located = true;
    } else {
        // Monotone: from the last station forward, within what the vehicle can cover in a step and more; a junction
        // or a later part of the route that passes close by is never reached.
        const double window = 10.0 + std::max(in.speed, 0.0) * 1.0;
        pf = r.path.project(front, r.s_front, r.s_front + window);
        pr = r.path.project(rear, r.s_rear, r.s_rear + window);
    }
    r.s_front = pf.station_m;
    r.s_rear = pr.station_m;
    diag_.path_offset = pf.offset_m;
    diag_.route_progress = r.s_front;
    diag_.lane_changing = r.path.piece_at(r.s_front).what == path_piece::kind::lane_change;
    diag_.turns_done = r.path.turns_before(r.s_front);
}

double driver_model::route_target(double v, double& approach)
{
    // The speed allowed at station s: the lane's limit (speed_factor of it) and the curve speed.
    const route_state& r = *route_;
    const route_path& path = r.path;
    auto limit_at = [&](double s) {
        double lim = p_.speed_factor * path.piece_at(s).speed_mps;
        if (p_.max_speed > 0) lim = std::min(lim, p_.max_speed);
        const double k = std::abs(path.curvature_at(s));
        if (k > 1e-9) lim = std::min(lim, std::sqrt(p_.max_lateral_accel / k));
        return lim;
    };
    // Where the car is (rear axle to a little ahead of the front): the target of the free-road term.
    constexpr double near = 5.0;
    const double here_end = std::min(r.s_front + near, path.length());
    double v0 = limit_at(here_end);
    for (double s = std::min(r.s_rear, here_end); s < here_end; s += 1.0) v0 = std::min(v0, limit_at(s));
    // Ahead: a lower limit or a curve at distance d is reached at its speed v_k by braking with b; the term
    // −b·r², r = (v² − v_k²)/(2·b·d) the deceleration needed in units of b, settles at r = 1 (dr/dt ∝ r(1 − r)),
    // so the car arrives at v_k braking with b (IDM's intelligent braking, per point).
    const double b = p_.comfort_decel;
    const double horizon = std::min(here_end + v * v / (2.0 * b) + 50.0, path.length());
    double envelope = v0, r_max = 0.0;
    for (double d = 1.0; here_end + d <= horizon; d += 1.0) {
        const double vk = limit_at(here_end + d);
        envelope = std::min(envelope, std::sqrt(vk * vk + 2.0 * b * d));
        if (v > vk) r_max = std::max(r_max, (v * v - vk * vk) / (2.0 * b * d));
    }
    approach = r_max > 0 ? -b * r_max * r_max : std::numeric_limits<double>::infinity();
    diag_.curve_speed = envelope;
    return v0;
}

double driver_model::route_lateral(sim_time t, sim_duration h, const driver_inputs& in)
{
    // Pure pursuit from the rear axle to the path point look-ahead L further along (arc length), L growing with
    // speed: the loop's natural frequency ≈ √2·v/L stays below what a 0.3 s reaction delay destabilises (with a
    // fixed 10 m preview it grows with v: test_driver_route "FixedPreviewOscillates…").
    route_state& r = *route_;
    const double hs = to_seconds(h);
    const double v = std::max(in.speed, 0.0);
    const double look = clamp(p_.look_ahead_base + p_.look_ahead_time * v, p_.look_ahead_min, p_.look_ahead_max);
    const vec2 dir(std::cos(in.yaw), std::sin(in.yaw));
    const vec2 rear = vec2(in.x, in.y) - (p_.wheelbase - p_.front_axle_offset) * dir;
    const vec2 d = r.path.point_at(r.s_rear + look) - rear;
    pursuit_percept now;
    // In a curve of radius R the rear axle runs R − √(R² − wheelbase²) inside the front axle's circle: aiming the
    // rear axle that much inside keeps the front axle (the measuring point, the wheels a person steers) on the path.
    const double k = r.path.curvature_at(r.s_front);
    const double wk = std::min(std::abs(k) * p_.wheelbase, 0.95);
    const double inside = wk > 1e-9 ? std::copysign((1.0 - std::sqrt(1.0 - wk * wk)) / (wk / p_.wheelbase), k) : 0.0;
    now.goal_y = -dir.y() * d.x() + dir.x() * d.y() + inside;
    now.goal_d = std::max(d.norm(), 0.5);

    // Reaction delay, drift and noise as in lane mode: the goal is seen reaction_delay late and aimed at with a
    // slow drift and a random wander to the side.
    const auto delay_steps = static_cast<std::size_t>(std::llround(std::max(p_.reaction_delay, 0.0) / hs));
    r.delay_line.push_back(now);
    while (r.delay_line.size() > delay_steps + 1) r.delay_line.pop_front();
    const pursuit_percept& seen = r.delay_line.front();
    const double z = rng_.normal();
    if (p_.noise_time > 0) noise_ += -noise_ * hs / p_.noise_time + p_.noise_std * std::sqrt(2.0 * hs / p_.noise_time) * z;
    const double ts = to_seconds(t + h);
    const double drift = p_.drift_period > 0 ? p_.drift_amplitude * std::sin(2.0 * std::numbers::pi * ts / p_.drift_period) : 0.0;
    const double curvature = 2.0 * (seen.goal_y + drift + noise_) / (seen.goal_d * seen.goal_d);
    steer_ = clamp(std::atan(p_.wheelbase * curvature), -p_.max_steer, p_.max_steer);
    return steer_;
}

int driver_model::route_lka_mode()
{
    const auto& off = route_->lka_off;
    const double s = route_->s_front;
    const auto it = std::upper_bound(off.begin(), off.end(), s, [](double v, const auto& iv) { return v < iv.first; });
    if (it != off.begin() && s <= std::prev(it)->second) return 0;
    // The driver takes over when the LKA keeps lines that leave the route (an acceleration lane merging, a ramp's
    // lines): further than lka_override_offset from the path, the LKA is off for the next lka_override_length metres.
    if (lka_mode_ != 0 && std::abs(diag_.path_offset) > p_.lka_override_offset)
        route_->override_until = s + p_.lka_override_length;
    if (s <= route_->override_until) return 0;
    return lka_mode_;
}

drive_sample driver_model::initial_outputs(sim_time start) const
{
    drive_sample s;
    s.time = start;
    s.lka_mode = p_.lka_mode;
    return s;
}

void driver_model::apply_manoeuvres(sim_time t_end)
{
    for (std::size_t k = 0; k < manoeuvres_.size(); ++k) {
        const manoeuvre& m = manoeuvres_[k];
        if (fired_[k]) continue;
        if (m.at_distance ? diag_.distance < m.distance : t_end < m.time) continue;
        fired_[k] = true;
        switch (m.action) {
        case manoeuvre_action::lka_mode: lka_mode_ = m.mode; break;
        case manoeuvre_action::lane_select: lane_select_ = m.mode; break;
        case manoeuvre_action::throttle_pulse:
            pulse_value_ = m.value;
            pulse_end_ = t_end + m.duration;
            break;
        case manoeuvre_action::speed:
            speed_override_ = true;
            override_speed_ = m.value;
            stop_ = false;
            break;
        case manoeuvre_action::speed_off:
            speed_override_ = false;
            stop_ = false;
            break;
        case manoeuvre_action::stop: stop_ = true; break;
        }
    }
}

double driver_model::longitudinal(const driver_inputs& in)
{
    const double v = std::max(in.speed, 0.0);
    double v0 = in.speed_limit > 0 ? p_.speed_factor * in.speed_limit : p_.default_speed;
    double approach = std::numeric_limits<double>::infinity(); // route mode: lower limits and curves ahead
    if (route_) {
        // the net's lane speeds and curves; the traffic's speed limit too when it is lower (a variable sign)
        v0 = route_target(v, approach);
        if (in.speed_limit > 0) v0 = std::min(v0, p_.speed_factor * in.speed_limit);
    }
    if (speed_override_) v0 = override_speed_;
    if (stop_) v0 = 0.0;
    diag_.target_speed = v0;
    // Free road; a target of (almost) zero brakes gently in proportion to the speed instead (IDM needs v0 > 0).
    double a = v0 >= 0.1 ? idm_acceleration(p_, v, v0, -1.0, 0.0) : -std::min(p_.comfort_decel, v);
    if (route_ && !stop_) a = std::min(a, approach);
    const double v_interact = std::max(v0, 1.0);
    if (in.leader_gap >= 0) a = std::min(a, idm_acceleration(p_, v, v_interact, in.leader_gap, in.leader_speed));
    diag_.stopping_for_light = false;
    if (in.tls_dist >= 0 && (in.tls_state == 3 || in.tls_state == 2)) {
        // The stop line is a standing obstacle min_gap + ... : at standstill IDM keeps min_gap, so it is placed
        // min_gap − stop_margin beyond the line. Stop only when it can be done: comfortably on yellow, with up to
        // 2.5 b on red (a light that turns red as the car reaches the line is passed, as people do).
        const double d = in.tls_dist - p_.stop_margin;
        const double needed = v * v / (2.0 * std::max(d, 0.01));
        const double limit = in.tls_state == 2 ? p_.comfort_decel : 2.5 * p_.comfort_decel;
        if (needed <= limit) {
            a = std::min(a, idm_acceleration(p_, v, v_interact, d + p_.min_gap, 0.0));
            diag_.stopping_for_light = true;
        }
    }
    if (in.yield_dist >= 0) {
        // Giving way at the next junction is a red light: stopped for when it can be done with up to 2.5 b.
        const double d = in.yield_dist - p_.stop_margin;
        if (v * v / (2.0 * std::max(d, 0.01)) <= 2.5 * p_.comfort_decel)
            a = std::min(a, idm_acceleration(p_, v, v_interact, d + p_.min_gap, 0.0));
    }
    // Route mode knows the end of the route from its path. The traffic's route_left is SUMO's idea of the ego's
    // route, which can differ (measured in the city with the same ego_route: 404 m left when the car stood 5 m
    // before the path's end), and the end is latched once reached: so it is not used then.
    const double route_left = route_ ? std::max(route_->path.length() - route_->s_front, 0.0) : in.route_left;
    diag_.stopping_for_route_end = route_completed_;
    if (route_completed_) {
        // the drive is over: it stays even if route_left drops out for a while (SUMO teleports an ego standing for
        // its time-to-teleport, and the traffic tool adds it again a step later)
        a = std::min(a, -std::min(p_.comfort_decel, v));
    } else if (route_left >= 0) {
        // The end of the route (e.g. the map's edge: beyond it the road leads into a junction the driver cannot
        // turn in, or nowhere) is a standing obstacle route_end_margin before it, like a red light, but the car
        // always stops there, harder than comfortably if it must, and stays.
        const double d = route_left - p_.route_end_margin;
        const double a_end = idm_acceleration(p_, v, v_interact, d + p_.min_gap, 0.0);
        if (a_end < a) {
            diag_.stopping_for_route_end = a_end < 0 || (v < 0.3 && a_end < 0.2); // braking, or held there
            route_completed_ = v < 0.3 && a_end < 0.2;
            a = a_end;
        }
    }
    diag_.route_done = route_ && route_completed_;
    a = std::max(a, -p_.brake_decel);
    diag_.accel_cmd = a;
    return a;
}

double driver_model::road_angle(sim_duration h, const driver_inputs& in)
{
    // The lane camera's angle jumps by about a lane width over its preview when P and Q see different lines (near
    // or across a line): a person sees the road's direction, not that. The absolute lane direction yaw + angle
    // changes slowly, so it is filtered (0.2 s), measurements beyond angle_gate from it are rejected (after 0.5 s of
    // rejections the road has really turned: start again), and it is held where no line is seen.
    const double hs = to_seconds(h);
    if (in.road_angle_valid) {
        const double meas = wrap(in.yaw + in.veh_road_angle);
        const double innovation = wrap(meas - dir_);
        if (!have_dir_) {
            dir_ = meas;
            have_dir_ = true;
        } else if (std::abs(innovation) <= p_.angle_gate) {
            dir_ = wrap(dir_ + innovation * std::min(1.0, hs / 0.2));
            rejected_ = 0.0;
        } else if ((rejected_ += hs) > 0.5) {
            dir_ = meas;
            rejected_ = 0.0;
        }
    }
    return wrap(dir_ - in.yaw);
}

driver_model::percept driver_model::perceive(sim_duration h, const driver_inputs& in)
{
    // a plausible width only: at a junction's edge both "lines" may be centimetres apart
    if (in.lane_width >= 2.0 && in.lane_width <= 5.0) last_lane_width_ = in.lane_width;
    const double w = last_lane_width_ > 0 ? last_lane_width_ : p_.lane_width;
    percept now;
    now.lane_index = in.lane_index;
    if (in.lane_d_left >= 0 && in.lane_d_right >= 0) {
        now.seen = true;
        now.centre = 0.5 * (in.lane_d_left - in.lane_d_right);
    } else if (in.lane_d_right >= 0) {
        now.seen = true;
        now.centre = 0.5 * w - in.lane_d_right; // right line only: the centre is w/2 left of it
    } else if (in.lane_d_left >= 0) {
        now.seen = true;
        now.centre = in.lane_d_left - 0.5 * w;
    }
    if (p_.heading_hold) {
        now.angle = road_angle(h, in);
        now.has_angle = have_dir_;
    } else {
        now.angle = in.road_angle_valid ? in.veh_road_angle : 0.0;
        now.has_angle = in.road_angle_valid;
    }
    diag_.lateral_error = now.seen ? -now.centre : 0.0;
    return now;
}

double driver_model::lateral(sim_time t, sim_duration h, const driver_inputs& in)
{
    const percept now = perceive(h, in);
    const double w = last_lane_width_ > 0 ? last_lane_width_ : p_.lane_width; // as perceive() took it

    // Reaction delay: act on what was seen delay steps ago (the first percept until the line has filled).
    const double hs = to_seconds(h);
    const auto delay_steps = static_cast<std::size_t>(std::llround(std::max(p_.reaction_delay, 0.0) / hs));
    delay_line_.push_back(now);
    while (delay_line_.size() > delay_steps + 1) delay_line_.pop_front();
    const percept& seen = delay_line_.front();

    // Imperfect aim: a slow sinusoidal drift plus an Ornstein–Uhlenbeck wander of standard deviation noise_std.
    // One normal deviate every step, seen or not, so the sequence depends on the step count only.
    const double z = rng_.normal();
    if (p_.noise_time > 0) noise_ += -noise_ * hs / p_.noise_time + p_.noise_std * std::sqrt(2.0 * hs / p_.noise_time) * z;
    const double ts = to_seconds(t + h);
    const double drift = p_.drift_period > 0 ? p_.drift_amplitude * std::sin(2.0 * std::numbers::pi * ts / p_.drift_period) : 0.0;

    const double x = p_.wheelbase + p_.preview;
    auto pursue = [&](double y) {
        steer_ = clamp(std::atan(2.0 * p_.wheelbase * y / (x * x + y * y)), -p_.max_steer, p_.max_steer);
        return steer_;
    };
    if (!seen.seen) {
        // no line (a junction): keep the lane's direction if it is known, else let the wheel return to straight
        // ahead within about half a second
        if (p_.heading_hold && seen.has_angle) return pursue(p_.heading_gain * p_.preview * std::tan(seen.angle));
        steer_ *= std::exp(-hs / 0.5);
        return steer_;
    }
    const double lane_offset = seen.lane_index >= 0 ? (lane_select_ - seen.lane_index) * w : 0.0;
    const double y = p_.steer_gain * (seen.centre + lane_offset + drift + noise_) + p_.heading_gain * p_.preview * std::tan(seen.angle);
    return pursue(y);
}

int driver_model::gears(sim_time t, const driver_inputs& in, double throttle)
{
    if (!p_.auto_shift) return gear_cmd_;
    if (!have_gear_cmd_) {
        gear_cmd_ = in.gear;
        have_gear_cmd_ = true;
    }
    if (!in.clutch_released) return gear_cmd_; // a shift is under way
    if (gear_cmd_ != in.gear) {
        // commanded but not engaged (the vehicle rejected it): take the engaged gear back after min_gear_time
        if (t >= next_shift_) gear_cmd_ = in.gear;
        return gear_cmd_;
    }
    if (t < next_shift_) return gear_cmd_;
    int cmd = in.gear;
    if (in.gear == 0) {
        if (throttle > 0) cmd = 1;
    } else if (in.gear > 0 && in.engine_rpm > p_.shift_up_rpm && in.gear < p_.max_gear) {
        cmd = in.gear + 1;
    } else if (in.gear > 1 && in.engine_rpm < p_.shift_down_rpm) {
        cmd = in.gear - 1;
    }
    if (cmd != in.gear) {
        gear_cmd_ = cmd;
        next_shift_ = t + from_seconds(p_.min_gear_time);
    }
    return gear_cmd_;
}

drive_sample driver_model::step(sim_time t, sim_duration h, const driver_inputs& in)
{
    const sim_time t_end = t + h;
    const double hs = to_seconds(h);
    const double v = in.speed;
    diag_.distance += std::max(v, 0.0) * hs;
    apply_manoeuvres(t_end);
    if (route_) locate(in);

    const double a = longitudinal(in);
    // Pedals: feed-forward of the wanted acceleration plus a P term on a reference speed integrated from it (so
    // drag and slopes are made up for); coasting in a small band around zero.
    if (!started_) v_ref_ = std::max(v, 0.0); // the reference starts at the speed the driver finds
    started_ = true;
    // The reference may run ahead of the car by `band`: what the P term can add is speed_kp·band. In lane mode 2 m/s
    // (0.6 m/s², as it always was); on a route 8 m/s, so that the drag of a motorway speed in a high gear is made up
    // for (with 2 m/s the car settled 3–8 m/s below 120 km/h).
    const double band = route_ ? 8.0 : 2.0;
    v_ref_ = clamp(v_ref_ + a * hs, std::max(v, 0.0) - band, std::max(v, 0.0) + band);
    v_ref_ = std::max(v_ref_, 0.0);
    const double a_total = a + p_.speed_kp * (v_ref_ - v);
    drive_sample s;
    s.time = t_end;
    if (a_total >= 0)
        s.throttle = clamp(a_total / p_.throttle_accel, 0.0, 1.0);
    else if (a_total < -0.3)
        s.brake = clamp(-a_total / p_.brake_decel, 0.0, 1.0);
    if (v < 0.3 && a < 0.2) { // hold the car at rest: no creeping up to a leader or stop line already close
        s.throttle = 0.0;
        s.brake = 0.4;
        v_ref_ = 0.0;
    }
    if (t_end < pulse_end_) { // scripted throttle pulse
        s.throttle = pulse_value_;
        s.brake = 0.0;
    }
    if (route_) {
        perceive(h, in); // lateral_error from the lines, for plots
        s.steer_driver = route_lateral(t, h, in);
    } else {
        s.steer_driver = lateral(t, h, in);
    }
    s.gear_cmd = gears(t, in, s.throttle);
    s.lka_mode = route_ ? route_lka_mode() : lka_mode_;
    s.lane_select = lane_select_;
    return s;
}

} // namespace adas::driver
