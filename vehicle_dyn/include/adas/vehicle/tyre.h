#pragma once
/// The tyre force model: a combined-slip magic formula. Longitudinal slip κ and lateral slip tan α are normalised by
/// their peak values and combined into one slip magnitude s; the force magnitude is μ·Fz·MF(s) with
/// MF(s) = sin(C·atan(B·s − E·(B·s − atan(B·s)))), B chosen so that the peak lies at s = 1, and the force points
/// along the normalised slip vector. So |F| <= μ·Fz always (the friction circle), pure slip gives the usual curves,
/// and combined slip shares the grip between the directions.
#include "adas/vehicle/vehicle_spec.h"

namespace adas::vehicle {

/// Slip of one wheel at its contact patch.
struct tyre_slip {
    double kappa = 0;     ///< longitudinal slip ratio (ω·r − vx) / max(|vx|, v_low) [-]
    double tan_alpha = 0; ///< lateral slip vy / max(|vx|, v_low) (tangent of the slip angle) [-]
};

/// Forces in the wheel's ground frame (x along the wheel heading, y to its left) and the slope used by the
/// implicit wheel-spin update.
struct tyre_force {
    double fx_n = 0;          ///< longitudinal force [N]
    double fy_n = 0;          ///< lateral force [N]
    double dfx_dkappa_n = 0;  ///< ∂fx/∂κ at this slip, >= 0 [N]
};

/// Evaluates the tyre of a vehicle file.
class tyre_model {
public:
    /// Solves B so that the curve peaks at the normalised slip 1.
    explicit tyre_model(const tyre_spec& spec);

    /// Slip from the wheel speed ω [rad/s] and the contact-point velocity (vx, vy) in the wheel frame [m/s].
    tyre_slip slip(double omega_rad_s, double vx_m_s, double vy_m_s) const;
    /// Forces for normal load fz [N] on a surface with friction coefficient mu (already including load
    /// sensitivity, weather and surface).
    tyre_force force(const tyre_slip& s, double fz_n, double mu) const;
    /// μ of this tyre at load fz [N]: mu_surface·(1 − load_sensitivity·(fz/nominal − 1)), never below 10 % of it.
    double mu_at_load(double mu_surface, double fz_n) const;

    /// The normalised curve MF(s) (peak 1 at s = 1).
    double curve(double s) const;
    /// B of the curve (derived from C and E).
    double b_factor() const noexcept { return b_; }
    const tyre_spec& spec() const noexcept { return spec_; }
    /// The nominal load of load sensitivity [N]; set by the vehicle (m·g/4).
    void set_nominal_load(double fz_n) { nominal_load_n_ = fz_n; }

private:
    double curve_slope(double s) const;
    tyre_spec spec_;
    double b_ = 2.0;
    double tan_peak_alpha_ = 0.12;
    double nominal_load_n_ = 3000;
};

} // namespace adas::vehicle
