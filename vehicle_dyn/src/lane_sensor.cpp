#include "adas/vehicle/lane_sensor.h"

#include <algorithm>
#include <cmath>

namespace adas::vehicle {

namespace {
constexpr double pi = 3.14159265358979323846;
/// Hits closer than this along a ray are one line (coincident pieces of two edges' lines).
constexpr double same_line_m = 0.10;
} // namespace

double wrap_angle(double a)
{
    a = std::remainder(a, 2 * pi); // [−π, π]
    return a <= -pi ? a + 2 * pi : a;
}

lane_reading lane_sensor::read(const road_geometry& road, const vec2& p, double yaw, double visibility_m, double zp) const
{
    lane_reading r;
    r.on_road = road.on_surface(p, zp);
    const double range = std::min(camera_.range_m, std::max(visibility_m, 0.0));
    const vec2 heading(std::cos(yaw), std::sin(yaw));
    const vec2 left(-heading.y(), heading.x());
    const vec2 right = -left;

    const auto hits_left = road.cast_lines(p, left, range, zp);
    const auto hits_right = road.cast_lines(p, right, range, zp);
    const auto& segs = road.segments();

    if (!hits_left.empty()) r.lane_d_left_m = hits_left.front().perpendicular_m;
    if (!hits_right.empty()) r.lane_d_right_m = hits_right.front().perpendicular_m;
    if (!hits_left.empty() && !hits_right.empty()) r.lane_width_m = r.lane_d_left_m + r.lane_d_right_m;

    // Road edges and the number of lanes to the right edge.
    const line_hit* edge_left = nullptr;
    for (const auto& h : hits_left)
        if (segs[h.segment].road_edge) {
            edge_left = &h;
            break;
        }
    const line_hit* edge_right = nullptr;
    int lines_to_edge = 0;
    double last = -1e9;
    for (const auto& h : hits_right) {
        if (h.along_ray_m - last > same_line_m) ++lines_to_edge;
        last = h.along_ray_m;
        if (segs[h.segment].road_edge) {
            edge_right = &h;
            break;
        }
    }
    if (edge_left && edge_right) r.road_width_m = edge_left->perpendicular_m + edge_right->perpendicular_m;
    if (edge_right) r.lane_index = lines_to_edge - 1;

    // Segment-relative yaw from the line piece beside P (right line preferred: it is the one the lane keeps to).
    const line_hit* beside = !hits_right.empty() ? &hits_right.front() : (!hits_left.empty() ? &hits_left.front() : nullptr);
    if (beside) {
        const vec2& d = segs[beside->segment].direction;
        // Lines have no direction of their own: take the one closer to the vehicle's heading.
        const double rel = wrap_angle(std::atan2(d.y(), d.x()) - yaw);
        r.seg_rel_yaw_rad = std::abs(rel) > pi / 2 ? wrap_angle(rel + pi) : rel;
    }

    // Vehicle-road angle from where each line is seen at P and at the preview point, in the vehicle frame.
    const double preview = camera_.preview_m;
    const double preview_range = range > preview ? std::sqrt(range * range - preview * preview) : 0.0;
    const vec2 q = p + preview * heading;
    // The road's height at Q: up to 2 m above P's (grades up to 20 % over the 10 m preview).
    const double zq = road.has_elevation() ? road.ground_z(q, zp + 2.0) : zp;
    double sum = 0;
    int n = 0;
    if (!hits_left.empty()) {
        const auto at_q = road.cast_lines(q, left, preview_range, zq);
        if (!at_q.empty()) {
            sum += std::atan2(at_q.front().along_ray_m - hits_left.front().along_ray_m, preview);
            ++n;
        }
    }
    if (!hits_right.empty()) {
        const auto at_q = road.cast_lines(q, right, preview_range, zq);
        if (!at_q.empty()) { // y = −along on the right
            sum += std::atan2(hits_right.front().along_ray_m - at_q.front().along_ray_m, preview);
            ++n;
        }
    }
    if (n > 0 && beside) {
        r.veh_road_angle_rad = sum / n;
        r.road_angle_valid = true;
    } else {
        r.seg_rel_yaw_rad = 0;
    }
    return r;
}

} // namespace adas::vehicle
