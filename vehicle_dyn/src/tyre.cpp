#include "adas/vehicle/tyre.h"

#include <algorithm>
#include <cmath>

namespace adas::vehicle {

namespace {
constexpr double pi = 3.14159265358979323846;
}

tyre_model::tyre_model(const tyre_spec& spec) : spec_(spec), tan_peak_alpha_(std::tan(spec.peak_slip_angle_rad))
{
    // The peak of sin(C·atan(ψ)) is where ψ = tan(π/(2C)); ψ(1) = B(1−E) + E·atan(B) rises with B: bisect.
    const double target = std::tan(pi / (2.0 * spec_.shape_c));
    const double e = spec_.curvature_e;
    double lo = 1e-6, hi = 1e3;
    for (int i = 0; i < 200; ++i) { // fixed count: deterministic and far beyond double resolution
        const double mid = 0.5 * (lo + hi);
        const double psi = mid * (1.0 - e) + e * std::atan(mid);
        (psi < target ? lo : hi) = mid;
    }
    b_ = 0.5 * (lo + hi);
}

tyre_slip tyre_model::slip(double omega_rad_s, double vx_m_s, double vy_m_s) const
{
    const double denom = std::max(std::abs(vx_m_s), spec_.low_speed_m_s);
    return {(omega_rad_s * spec_.radius_m - vx_m_s) / denom, vy_m_s / denom};
}

double tyre_model::curve(double s) const
{
    const double bs = b_ * s;
    const double psi = bs - spec_.curvature_e * (bs - std::atan(bs));
    return std::sin(spec_.shape_c * std::atan(psi));
}

double tyre_model::curve_slope(double s) const
{
    const double bs = b_ * s;
    const double e = spec_.curvature_e;
    const double psi = bs - e * (bs - std::atan(bs));
    const double dpsi = b_ - e * (b_ - b_ / (1.0 + bs * bs));
    return std::cos(spec_.shape_c * std::atan(psi)) * spec_.shape_c / (1.0 + psi * psi) * dpsi;
}

double tyre_model::mu_at_load(double mu_surface, double fz_n) const
{
    const double factor = 1.0 - spec_.load_sensitivity * (fz_n / nominal_load_n_ - 1.0);
    return mu_surface * std::clamp(factor, 0.1, 2.0);
}

tyre_force tyre_model::force(const tyre_slip& sl, double fz_n, double mu) const
{
    tyre_force f;
    if (!(fz_n > 0)) return f;
    const double sx = sl.kappa / spec_.peak_slip_ratio;
    // A positive lateral velocity gives a force to the right (negative y).
    const double sy = -sl.tan_alpha / tan_peak_alpha_;
    const double s = std::hypot(sx, sy);
    const double fmax = mu * fz_n;
    const double linear = b_ * spec_.shape_c; // MF'(0)
    if (s < 1e-9) {
        f.fx_n = fmax * linear * sx;
        f.fy_n = fmax * linear * sy;
        f.dfx_dkappa_n = fmax * linear / spec_.peak_slip_ratio;
        return f;
    }
    const double mf = curve(s);
    const double ux = sx / s, uy = sy / s;
    f.fx_n = fmax * mf * ux;
    f.fy_n = fmax * mf * uy;
    // d(fx)/d(sx) = fmax·[MF'(s)·ux² + MF(s)/s·uy²]; the falling side beyond the peak is clipped to 0 so the
    // implicit wheel update never sees a negative stiffness.
    const double slope = std::max(0.0, curve_slope(s)) * ux * ux + (mf / s) * uy * uy;
    f.dfx_dkappa_n = fmax * std::max(0.0, slope) / spec_.peak_slip_ratio;
    return f;
}

} // namespace adas::vehicle
