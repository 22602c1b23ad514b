// The driver model (docs/driver.md "Model").
#include "adas/driver/driver_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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
    : p_(params), manoeuvres_(std::move(manoeuvres)), fired_(manoeuvres_.size(), false), rng_(params.seed),
      lka_mode_(params.lka_mode)
{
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
    if (speed_override_) v0 = override_speed_;
    if (stop_) v0 = 0.0;
    diag_.target_speed = v0;
    // Free road; a target of (almost) zero brakes gently in proportion to the speed instead (IDM needs v0 > 0).
    double a = v0 >= 0.1 ? idm_acceleration(p_, v, v0, -1.0, 0.0) : -std::min(p_.comfort_decel, v);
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
    diag_.stopping_for_route_end = route_completed_;
    if (route_completed_) {
        // the drive is over: it stays even if route_left drops out for a while (SUMO teleports an ego standing for
        // its time-to-teleport, and the traffic tool adds it again a step later)
        a = std::min(a, -std::min(p_.comfort_decel, v));
    } else if (in.route_left >= 0) {
        // The end of the route (e.g. the map's edge: beyond it the road leads into a junction the driver cannot
        // turn in, or nowhere) is a standing obstacle route_end_margin before it, like a red light, but the car
        // always stops there, harder than comfortably if it must, and stays.
        const double d = in.route_left - p_.route_end_margin;
        const double a_end = idm_acceleration(p_, v, v_interact, d + p_.min_gap, 0.0);
        if (a_end < a) {
            diag_.stopping_for_route_end = a_end < 0 || (v < 0.3 && a_end < 0.2); // braking, or held there
            route_completed_ = v < 0.3 && a_end < 0.2;
            a = a_end;
        }
    }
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

double driver_model::lateral(sim_time t, sim_duration h, const driver_inputs& in)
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

    const double a = longitudinal(in);
    // Pedals: feed-forward of the wanted acceleration plus a P term on a reference speed integrated from it (so
    // drag and slopes are made up for); coasting in a small band around zero.
    if (!started_) v_ref_ = std::max(v, 0.0); // the reference starts at the speed the driver finds
    started_ = true;
    v_ref_ = clamp(v_ref_ + a * hs, std::max(v, 0.0) - 2.0, std::max(v, 0.0) + 2.0);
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
    s.steer_driver = lateral(t, h, in);
    s.gear_cmd = gears(t, in, s.throttle);
    s.lka_mode = lka_mode_;
    s.lane_select = lane_select_;
    return s;
}

} // namespace adas::driver
