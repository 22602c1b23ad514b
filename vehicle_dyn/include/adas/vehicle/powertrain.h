#pragma once
/// The powertrain pieces that are not rigid bodies: the engine's torque (full-load curve, idle governor, rev
/// limiter, closed-throttle drag), the automated clutch (shift actuator and launch slip) and the gearbox with its
/// shift sequence. The coupled engine/clutch/wheel spin is integrated by vehicle_model (implicitly, with the tyres).
#include <optional>
#include <string>

#include "adas/vehicle/vehicle_spec.h"

namespace adas::vehicle {

/// rpm ↔ rad/s.
inline constexpr double rpm_to_rad_s = 3.14159265358979323846 / 30.0;

/// The engine's torque at the crankshaft.
class engine_model {
public:
    /// Derives the idle governor from the curve and the drag at idle.
    explicit engine_model(const engine_spec& spec);
    /// Full-load torque at `omega` (curve interpolated linearly, held constant beyond its ends) [N·m].
    double full_load_torque(double omega_rad_s) const;
    /// Friction torque with the throttle closed (>= 0; falls to 0 towards standstill) [N·m].
    double drag_torque(double omega_rad_s) const;
    /// The throttle the engine really gets: the driver's (0..1), raised by the idle governor below idle, faded out
    /// over the last 100 rpm before the rev limit.
    double effective_throttle(double omega_rad_s, double driver_throttle) const;
    /// Net torque: θ·full_load − (1 − θ)·drag with θ = effective_throttle() [N·m].
    double torque(double omega_rad_s, double driver_throttle) const;
    /// Idle and rev-limit speeds [rad/s].
    double idle_rad_s() const noexcept { return spec_.idle_rpm * rpm_to_rad_s; }
    double rev_limit_rad_s() const noexcept { return spec_.rev_limit_rpm * rpm_to_rad_s; }
    const engine_spec& spec() const noexcept { return spec_; }

private:
    engine_spec spec_;
    double governor_feedforward_ = 0; ///< throttle that balances the drag at idle
    double governor_gain_ = 0;        ///< extra throttle per rad/s below idle
};

/// Why a gear command was not carried out (the `gear_status` output).
enum class gear_status : int {
    ok = 0,                        ///< the command is engaged or being engaged
    out_of_range = 1,              ///< not −1, 0 or 1..number of forward gears
    direction_change_at_speed = 2, ///< R while rolling forward (or a forward gear while rolling back) too fast
    would_over_rev = 3,            ///< the engine would exceed its rev limit in that gear at this speed
};

/// Where the shift sequence is.
enum class shift_phase {
    engaged,   ///< clutch actuator closed, no shift in progress (clutch_released = true)
    opening,   ///< clutch opening, throttle cut
    selecting, ///< clutch open, gearbox in neutral moving to the new gear, throttle cut
    closing,   ///< new gear in, clutch closing (slipping), the driver's throttle ramped in with it
};

/// Gearbox R, N, 1..n and the shift sequence driven by gear_cmd. The gear changes only when gear_cmd asks for a
/// different valid gear; a command that is invalid now is reported (status, one message) and not carried out while
/// it stays invalid. A shift in progress is completed before the next command is looked at.
class transmission {
public:
    /// In neutral, clutch actuator closed.
    explicit transmission(const vehicle_spec& spec);

    /// Engages `gear` at once (start condition), clutch actuator closed.
    void reset(int gear);
    /// Advances the sequence by dt [s]. `speed_m_s` is the forward speed; `axle_omega_rad_s` the mean speed of the
    /// driven wheels. Returns a message when a command is newly rejected (for the log).
    std::optional<std::string> update(double dt_s, int gear_cmd, double speed_m_s, double axle_omega_rad_s);

    /// The engaged gear (−1 R, 0 N, 1..n); during a shift the old gear until the new one is in.
    int gear() const noexcept { return gear_; }
    /// Overall signed ratio engine speed / driven-wheel speed of the meshed gear: 0 in N and while selecting.
    double ratio() const noexcept;
    /// The ratio of `gear` (signed, with final drive); 0 for N.
    double ratio_of(int gear) const;
    /// Clutch actuator engagement 0 (open) .. 1 (closed).
    double actuator() const noexcept { return actuator_; }
    /// True when no shift is in progress (the clutch pedal/actuator is released).
    bool clutch_released() const noexcept { return phase_ == shift_phase::engaged; }
    /// True while the throttle is cut for a shift (opening, selecting).
    bool throttle_cut() const noexcept { return phase_ == shift_phase::opening || phase_ == shift_phase::selecting; }
    /// Where the shift sequence is; why the last command was not carried out; the number of forward gears.
    shift_phase phase() const noexcept { return phase_; }
    gear_status status() const noexcept { return status_; }
    int forward_gears() const noexcept { return static_cast<int>(spec_.forward_ratios.size()); }

    /// Why `cmd` cannot be engaged now (ok when it can).
    gear_status check(int cmd, double speed_m_s, double axle_omega_rad_s) const;

private:
    gearbox_spec spec_;
    clutch_spec clutch_;
    double rev_limit_rad_s_;
    int gear_ = 0;
    int target_ = 0;
    shift_phase phase_ = shift_phase::engaged;
    double actuator_ = 1.0;
    double timer_s_ = 0;
    gear_status status_ = gear_status::ok;
    int reported_cmd_ = 0;                      ///< the command last reported as rejected
    gear_status reported_status_ = gear_status::ok;
};

/// The launch side of the automated clutch: below a speed at which the gear can carry the engine, the clutch
/// slips with an engagement that rises with engine speed (from idle to the throttle-dependent launch speed), so the
/// car starts smoothly and the engine never stalls; once locked it stays locked until the gearbox input falls
/// back towards idle.
class launch_clutch {
public:
    /// Launching (not locked).
    explicit launch_clutch(const vehicle_spec& spec);
    /// Engagement 0..1 for engine speed, gearbox input speed (engine side) and driver throttle; updates the
    /// locked/launching state.
    double update(double engine_rad_s, double input_rad_s, double throttle);
    /// Starts locked (moving in gear) or launching.
    void reset(bool locked) { locked_ = locked; }
    /// True once the clutch has locked after a launch, until the gear can no longer carry the engine.
    bool locked() const noexcept { return locked_; }

private:
    double idle_rad_s_, launch_rad_s_;
    bool locked_ = false;
};

} // namespace adas::vehicle
