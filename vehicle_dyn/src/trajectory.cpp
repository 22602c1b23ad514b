#include "adas/vehicle/trajectory.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <pugixml.hpp>

#include "adas/core/csv_line.h"
#include "adas/core/error.h"

namespace adas::vehicle {

namespace {

constexpr double pi = 3.14159265358979323846;

double wrap(double a)
{
    while (a > pi) a -= 2 * pi;
    while (a <= -pi) a += 2 * pi;
    return a;
}

std::vector<std::string> split(const std::string& line) { return split_csv_line(line); }

double number(const std::string& text, const std::filesystem::path& file, std::size_t line, const std::string& what)
{
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str() || *end || !std::isfinite(v))
        throw error(file.string() + ":" + std::to_string(line) + ": " + what + " '" + text + "' is not a number");
    return v;
}

std::vector<trajectory_point> read_csv(const std::filesystem::path& file)
{
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    const auto head = split(line);
    auto col = [&](std::initializer_list<const char*> names) -> long {
        for (const char* n : names)
            for (std::size_t i = 0; i < head.size(); ++i)
                if (head[i] == n) return static_cast<long>(i);
        return -1;
    };
    const long t = col({"time"}), x = col({"x", "vehicle.x"}), y = col({"y", "vehicle.y"}), yaw = col({"yaw", "vehicle.yaw"}),
               v = col({"speed", "vehicle.speed"});
    if (t < 0 || x < 0 || y < 0 || yaw < 0 || v < 0)
        throw error(file.string() + ":1: expected the columns time,x,y,yaw,speed (or a results.csv with vehicle.x, "
                    "vehicle.y, vehicle.yaw, vehicle.speed)");
    std::vector<trajectory_point> out;
    std::size_t n = 1;
    while (std::getline(in, line)) {
        ++n;
        if (line.empty()) continue;
        const auto c = split(line);
        if (c.size() < head.size()) throw error(file.string() + ":" + std::to_string(n) + ": fewer cells than the header");
        out.push_back({number(c[t], file, n, "time"), number(c[x], file, n, "x"), number(c[y], file, n, "y"),
                       number(c[yaw], file, n, "yaw"), number(c[v], file, n, "speed")});
    }
    return out;
}

std::vector<trajectory_point> read_fcd(const std::filesystem::path& file, const std::string& vehicle, double front_to_cg)
{
    pugi::xml_document doc;
    if (const auto r = doc.load_file(file.c_str()); !r)
        throw error(file.string() + ": not readable XML (" + r.description() + ")");
    const auto root = doc.child("fcd-export");
    if (!root) throw error(file.string() + ": no <fcd-export> (SUMO FCD output: sumo --fcd-output FILE)");
    std::vector<trajectory_point> out;
    for (auto ts : root.children("timestep"))
        for (auto v : ts.children("vehicle")) {
            if (vehicle != v.attribute("id").value()) continue;
            // SUMO: the front bumper, the angle in degrees clockwise from north.
            const double yaw = wrap((90.0 - v.attribute("angle").as_double()) * pi / 180.0);
            const double fx = v.attribute("x").as_double(), fy = v.attribute("y").as_double();
            out.push_back({ts.attribute("time").as_double(), fx - front_to_cg * std::cos(yaw), fy - front_to_cg * std::sin(yaw),
                           yaw, v.attribute("speed").as_double()});
        }
    if (out.empty()) throw error(file.string() + ": no vehicle '" + vehicle + "' in the FCD output (set trajectory_vehicle)");
    return out;
}

} // namespace

trajectory trajectory::load(const std::filesystem::path& file, const std::string& vehicle, double front_to_cg_m)
{
    std::ifstream in(file);
    if (!in) throw error(file.string() + ": cannot read the trajectory");
    char first = 0;
    in >> first;
    auto points = first == '<' ? read_fcd(file, vehicle, front_to_cg_m) : read_csv(file);
    if (points.size() < 2) throw error(file.string() + ": a trajectory needs at least two points");
    for (std::size_t i = 1; i < points.size(); ++i)
        if (!(points[i].t_s > points[i - 1].t_s))
            throw error(file.string() + ": the times must increase (point " + std::to_string(i + 1) + " at " +
                        std::to_string(points[i].t_s) + " s)");
    return trajectory(std::move(points));
}

trajectory::trajectory(std::vector<trajectory_point> points) : points_(std::move(points)) {}

trajectory_point trajectory::at(double t) const
{
    if (t <= points_.front().t_s) return points_.front();
    if (t >= points_.back().t_s) return points_.back();
    const auto it = std::upper_bound(points_.begin(), points_.end(), t,
                                     [](double v, const trajectory_point& p) { return v < p.t_s; });
    const auto& b = *it;
    const auto& a = *(it - 1);
    const double u = (t - a.t_s) / (b.t_s - a.t_s);
    trajectory_point p;
    p.t_s = t;
    p.x_m = a.x_m + u * (b.x_m - a.x_m);
    p.y_m = a.y_m + u * (b.y_m - a.y_m);
    p.yaw_rad = wrap(a.yaw_rad + u * wrap(b.yaw_rad - a.yaw_rad));
    p.speed_m_s = a.speed_m_s + u * (b.speed_m_s - a.speed_m_s);
    return p;
}

double trajectory::yaw_rate_at(double t) const
{
    const double h = 0.01;
    return wrap(at(t + h).yaw_rad - at(t - h).yaw_rad) / (2 * h);
}

} // namespace adas::vehicle
