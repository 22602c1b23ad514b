#pragma once
/// A recorded ego trajectory for open-loop re-simulation (docs/resim.md "Trajectory replay"): the vehicle follows it
/// exactly (kinematically) while its lane camera measures along it. Read from
///   - a CSV with the header `time,x,y,yaw,speed` (the CG, SUMO net coordinates, yaw 0 = east, CCW, rad; m/s),
///   - a run's results.csv (the columns `vehicle.x`, `vehicle.y`, `vehicle.yaw`, `vehicle.speed`; the CG),
///   - SUMO FCD output (`<fcd-export><timestep time=..><vehicle id=.. x y angle speed/>`): SUMO's position is the
///     front bumper and its angle is in degrees clockwise from north; both are converted to the CG and yaw.
#include <filesystem>
#include <string>
#include <vector>

namespace adas::vehicle {

struct trajectory_point {
    double t_s = 0, x_m = 0, y_m = 0, yaw_rad = 0, speed_m_s = 0;
};

class trajectory {
public:
    /// Reads `file` (format by content, see above). `vehicle` names the FCD vehicle; `front_to_cg_m` is the distance
    /// from the front bumper to the CG along the heading (front overhang + CG to front axle). Throws adas::error
    /// naming the file (and line) of what is wrong; fewer than two points is an error.
    static trajectory load(const std::filesystem::path& file, const std::string& vehicle, double front_to_cg_m);
    explicit trajectory(std::vector<trajectory_point> points);

    /// The pose and speed at `t` (linear between points, the yaw along the shorter way; held before the first and
    /// after the last point).
    trajectory_point at(double t_s) const;
    /// d(yaw)/dt around `t` [rad/s].
    double yaw_rate_at(double t_s) const;
    const std::vector<trajectory_point>& points() const noexcept { return points_; }

private:
    std::vector<trajectory_point> points_;
};

} // namespace adas::vehicle
