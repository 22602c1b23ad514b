#include "adas/vehicle/powertrain.h"

#include <algorithm>
#include <cmath>

namespace adas::vehicle {

// --- engine ------------------------------------------------------------------------------------------------------

engine_model::engine_model(const engine_spec& spec) : spec_(spec)
{
    const double idle = idle_rad_s();
    const double full = full_load_torque(idle), drag = drag_torque(idle);
    governor_feedforward_ = drag / (full + drag);
    // Time constant of the governed idle speed ≈ 50 ms: gain·(full + drag) is the torque per rad/s.
    governor_gain_ = spec_.inertia_kg_m2 / (0.05 * (full + drag));
}

double engine_model::full_load_torque(double omega_rad_s) const
{
    const double rpm = omega_rad_s / rpm_to_rad_s;
    const auto& c = spec_.torque_curve;
    if (rpm <= c.front().rpm) return c.front().torque_nm;
    if (rpm >= c.back().rpm) return c.back().torque_nm;
    const auto hi = std::upper_bound(c.begin(), c.end(), rpm, [](double r, const torque_point& p) { return r < p.rpm; });
    const auto lo = hi - 1;
    const double f = (rpm - lo->rpm) / (hi->rpm - lo->rpm);
    return lo->torque_nm + f * (hi->torque_nm - lo->torque_nm);
}

double engine_model::drag_torque(double omega_rad_s) const
{
    const double idle = idle_rad_s(), limit = rev_limit_rad_s();
    if (omega_rad_s <= 0) return 0;
    if (omega_rad_s < idle) return spec_.drag_idle_nm * omega_rad_s / idle;
    return spec_.drag_idle_nm + (spec_.drag_rev_limit_nm - spec_.drag_idle_nm) * (omega_rad_s - idle) / (limit - idle);
}

double engine_model::effective_throttle(double omega_rad_s, double driver_throttle) const
{
    const double governor = std::clamp(governor_feedforward_ + governor_gain_ * (idle_rad_s() - omega_rad_s), 0.0, 1.0);
    double th = std::max(std::clamp(driver_throttle, 0.0, 1.0), governor);
    const double fade = 100.0 * rpm_to_rad_s; // fuel cut-off fades in over the last 100 rpm: no chatter
    th *= std::clamp((rev_limit_rad_s() - omega_rad_s) / fade, 0.0, 1.0);
    return th;
}

double engine_model::torque(double omega_rad_s, double driver_throttle) const
{
    const double th = effective_throttle(omega_rad_s, driver_throttle);
    return th * full_load_torque(omega_rad_s) - (1.0 - th) * drag_torque(omega_rad_s);
}

// --- transmission ------------------------------------------------------------------------------------------------

transmission::transmission(const vehicle_spec& spec)
    : spec_(spec.gearbox), clutch_(spec.clutch), rev_limit_rad_s_(spec.engine.rev_limit_rpm * rpm_to_rad_s)
{
}

void transmission::reset(int gear)
{
    gear_ = target_ = gear;
    phase_ = shift_phase::engaged;
    actuator_ = 1.0;
    timer_s_ = 0;
    status_ = gear_status::ok;
    reported_cmd_ = gear;
    reported_status_ = gear_status::ok;
}

double transmission::ratio_of(int gear) const
{
    if (gear == 0) return 0;
    if (gear < 0) return -spec_.reverse_ratio * spec_.final_drive;
    return spec_.forward_ratios.at(static_cast<std::size_t>(gear - 1)) * spec_.final_drive;
}

double transmission::ratio() const noexcept
{
    if (phase_ == shift_phase::selecting) return 0;
    return ratio_of(gear_);
}

gear_status transmission::check(int cmd, double speed_m_s, double axle_omega_rad_s) const
{
    if (cmd < -1 || cmd > forward_gears()) return gear_status::out_of_range;
    if (cmd == -1 && speed_m_s > spec_.max_direction_change_m_s) return gear_status::direction_change_at_speed;
    if (cmd >= 1 && speed_m_s < -spec_.max_direction_change_m_s) return gear_status::direction_change_at_speed;
    if (cmd != 0 && std::abs(ratio_of(cmd) * axle_omega_rad_s) > rev_limit_rad_s_) return gear_status::would_over_rev;
    return gear_status::ok;
}

std::optional<std::string> transmission::update(double dt_s, int gear_cmd, double speed_m_s, double axle_omega_rad_s)
{
    std::optional<std::string> message;
    switch (phase_) {
    case shift_phase::engaged:
        if (gear_cmd == gear_) {
            status_ = gear_status::ok;
            break;
        }
        status_ = check(gear_cmd, speed_m_s, axle_omega_rad_s);
        if (status_ == gear_status::ok) {
            target_ = gear_cmd;
            phase_ = shift_phase::opening;
        } else if (gear_cmd != reported_cmd_ || status_ != reported_status_) {
            reported_cmd_ = gear_cmd;
            reported_status_ = status_;
            std::string why;
            switch (status_) {
            case gear_status::out_of_range:
                why = "is not a gear (use -1 for R, 0 for N or 1.." + std::to_string(forward_gears()) + ")";
                break;
            case gear_status::direction_change_at_speed:
                why = "changes the direction of travel at " + std::to_string(speed_m_s) +
                      " m/s (stop below " + std::to_string(spec_.max_direction_change_m_s) + " m/s first)";
                break;
            case gear_status::would_over_rev:
                why = "would put the engine at " +
                      std::to_string(static_cast<int>(std::abs(ratio_of(gear_cmd) * axle_omega_rad_s) / rpm_to_rad_s)) +
                      " rpm, above the rev limit (slow down first or choose a higher gear)";
                break;
            case gear_status::ok: break;
            }
            message = "gear_cmd " + std::to_string(gear_cmd) + " rejected: it " + why + "; staying in gear " +
                      std::to_string(gear_);
        }
        break;
    case shift_phase::opening:
        actuator_ = std::max(0.0, actuator_ - dt_s / clutch_.open_s);
        if (actuator_ <= 0.0) {
            phase_ = shift_phase::selecting;
            timer_s_ = spec_.shift_s;
        }
        break;
    case shift_phase::selecting:
        timer_s_ -= dt_s;
        if (timer_s_ <= 1e-12) {
            gear_ = target_;
            phase_ = shift_phase::closing;
        }
        break;
    case shift_phase::closing:
        actuator_ = std::min(1.0, actuator_ + dt_s / clutch_.close_s);
        if (actuator_ >= 1.0) {
            phase_ = shift_phase::engaged;
            reported_cmd_ = gear_;
            reported_status_ = gear_status::ok;
        }
        break;
    }
    return message;
}

// --- launch clutch -------------------------------------------------------------------------------------------------

launch_clutch::launch_clutch(const vehicle_spec& spec)
    : idle_rad_s_(spec.engine.idle_rpm * rpm_to_rad_s), launch_rad_s_(spec.clutch.launch_rpm * rpm_to_rad_s)
{
}

double launch_clutch::update(double engine_rad_s, double input_rad_s, double throttle)
{
    const double input = std::abs(input_rad_s);
    if (locked_ && input < 1.05 * idle_rad_s_) locked_ = false; // the gear can no longer carry the engine
    if (!locked_ && input > 1.10 * idle_rad_s_ && std::abs(engine_rad_s - input) < 0.02 * input) locked_ = true;
    if (locked_) return 1.0;
    // Launching: the engine may rise to a speed between idle and launch_rpm that grows with the throttle.
    const double target = idle_rad_s_ + (launch_rad_s_ - idle_rad_s_) * std::clamp(throttle, 0.15, 1.0);
    return std::clamp((engine_rad_s - idle_rad_s_) / (target - idle_rad_s_), 0.0, 1.0);
}

} // namespace adas::vehicle
