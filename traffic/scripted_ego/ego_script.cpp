#include "ego_script.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "adas/core/error.h"

namespace adas::traffic {

ego_path ego_path::load(const std::filesystem::path& file)
{
    std::ifstream in(file);
    if (!in)
        throw adas::error("ego path '" + file.string() + "' cannot be read (set the parameter path to 'city', "
                          "'country' or a CSV file s,x,y,v as sumo_nets/tools/gen_ego_path.py writes)");
    ego_path p;
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#') continue;
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream fields(line);
        double s, x, y, v;
        if (!(fields >> s >> x >> y >> v) || !(v >= 0) || (!p.s_.empty() && s < p.s_.back()))
            throw adas::error(at_location(file.string(), n, "expected s,x,y,v with s not decreasing and v >= 0"));
        p.s_.push_back(s);
        p.x_.push_back(x);
        p.y_.push_back(y);
        p.v_.push_back(v);
    }
    if (p.s_.size() < 2) throw adas::error(file.string() + ": an ego path needs at least two points");
    return p;
}

ego_path ego_path::from_points(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& v)
{
    if (x.size() < 2 || y.size() != x.size() || v.size() != x.size())
        throw adas::error("an ego path needs at least two points with x, y and v each");
    ego_path p;
    double s = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (i > 0) s += std::hypot(x[i] - x[i - 1], y[i] - y[i - 1]);
        p.s_.push_back(s);
        p.x_.push_back(x[i]);
        p.y_.push_back(y[i]);
        p.v_.push_back(v[i]);
    }
    return p;
}

std::size_t ego_path::index(double s) const
{
    const auto it = std::upper_bound(s_.begin(), s_.end(), s);
    if (it == s_.begin()) return 0;
    return std::min<std::size_t>(static_cast<std::size_t>(it - s_.begin()) - 1, s_.size() - 2);
}

void ego_path::position(double s, double& x, double& y) const
{
    s = std::clamp(s, 0.0, length());
    const std::size_t i = index(s);
    const double ds = s_[i + 1] - s_[i];
    const double f = ds > 0 ? (s - s_[i]) / ds : 0.0;
    x = x_[i] + f * (x_[i + 1] - x_[i]);
    y = y_[i] + f * (y_[i + 1] - y_[i]);
}

double ego_path::heading(double s) const
{
    double xa, ya, xb, yb;
    const double a = std::clamp(s - 1.5, 0.0, std::max(0.0, length() - 3.0));
    position(a, xa, ya);
    position(a + 3.0, xb, yb);
    return std::atan2(yb - ya, xb - xa);
}

double ego_path::allowed_speed(double s, double decel, double range) const
{
    std::size_t i = index(std::clamp(s, 0.0, length()));
    double best = v_[i];
    for (; i < s_.size() && s_[i] <= s + range; ++i) {
        const double d = std::max(0.0, s_[i] - s);
        best = std::min(best, std::sqrt(v_[i] * v_[i] + 2 * decel * d));
    }
    return best;
}

ego_script::ego_script(ego_path path, ego_script_params params) : path_(std::move(path)), p_(params)
{
    s_ = std::clamp(p_.start_s, 0.0, path_.length());
    v_ = std::max(0.0, p_.start_speed);
    update_pose();
}

void ego_script::update_pose()
{
    path_.position(s_, x_, y_);
    yaw_ = path_.heading(s_);
}

void ego_script::step(double t, double h, const ego_script_inputs& in)
{
    if (done_) return;
    if (in.leader_gap != last_in_.leader_gap || in.tls_dist != last_in_.tls_dist ||
        in.tls_state != last_in_.tls_state || in.leader_speed != last_in_.leader_speed) {
        last_in_ = in;
        driven_since_input_ = time_since_input_ = 0;
    }
    const double b = p_.decel;

    // The path: speed limits and turns ahead, planned from where the speed tracking (0.4 s lag) will be.
    const double lag = 0.4;
    double target = p_.speed_factor * path_.allowed_speed(s_ + v_ * lag, b, v_ * v_ / (2 * b) + 20.0);
    // and a stop at its end
    target = std::min(target, std::sqrt(2 * b * std::max(0.0, path_.length() - s_ - v_ * lag)));

    // A traffic light ahead: stop for red, and for yellow when stopping comfortably is still possible; never
    // brake harder than max_decel (a light that turns just before the line is passed).
    if (p_.obey_tls && in.tls_dist >= 0 && (in.tls_state == 3 || in.tls_state == 2)) {
        const double d = in.tls_dist - driven_since_input_ - 1.0;
        const bool can_stop = d > v_ * v_ / (2 * (in.tls_state == 2 ? b : p_.max_decel)) - 0.5;
        if (can_stop) target = std::min(target, std::sqrt(2 * b * std::max(0.0, d - v_ * lag)));
    }
    // A leader: Krauss' safe speed for a gap g at time gap tau.
    if (p_.follow_leader && in.leader_gap >= 0) {
        const double vl = in.leader_speed;
        const double g = in.leader_gap - driven_since_input_ + vl * time_since_input_ - p_.standstill_gap;
        const double tau = p_.time_gap;
        const double safe = vl + (g - vl * tau) / ((v_ + vl) / (2 * b) + tau);
        target = std::min(target, std::max(0.0, safe));
    }
    // A scripted stop.
    if (p_.stop_time >= 0 && t >= p_.stop_time && t < p_.stop_time + p_.stop_duration) target = 0;

    // First-order speed tracking, within the acceleration limits.
    const double a = std::clamp((target - v_) / lag, -p_.max_decel, p_.accel);
    v_ = v_ + a * h;
    if (v_ < 1e-6) v_ = 0; // no creeping (and no denormals) while it waits
    const double ds = v_ * h;
    s_ += ds;
    driven_since_input_ += ds;
    time_since_input_ += h;
    if (s_ >= path_.length() || (path_.length() - s_ < 0.5 && v_ < 0.05)) {
        s_ = std::min(s_, path_.length());
        v_ = 0;
        done_ = true;
    }
    update_pose();
}

} // namespace adas::traffic
