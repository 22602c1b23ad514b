#pragma once
/// The road as ODE geometry: the ground plane the wheels stand on, one thin vertical box per straight piece of
/// every painted line (lane boundaries and road edges of the normal edges), and one flat box per piece of every
/// lane surface (normal and internal junction lanes), lines and surfaces each in a quadtree space over the net. The
/// lane camera finds lines by ray casts against the boxes.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "adas/vehicle/road_network.h"

namespace adas::vehicle {

static_assert(sizeof(dReal) == sizeof(double), "ODE must be built in double precision (dDOUBLE)");

/// ODE category bits of the road's geoms (a ray's collide bits select what it sees).
enum road_category : unsigned long {
    category_ground = 1u << 0,    ///< the plane z = 0
    category_line = 1u << 1,      ///< a painted line (lane boundary or road edge)
    category_road_edge = 1u << 2, ///< a line that is the edge of the carriageway (set together with category_line)
    category_surface = 1u << 3,   ///< a lane surface (normal or internal)
};

/// One painted line: a polyline with what it separates.
struct road_line {
    std::vector<vec2> points;
    bool road_edge = false;   ///< edge of the carriageway (not between two lanes)
    std::string description;  ///< e.g. "right edge of lane main_e0_0" (for messages and debugging)
};

/// One straight piece of a line, as a box in the space.
struct line_segment {
    std::size_t line = 0;  ///< index into road_geometry::lines()
    vec2 a, b;             ///< end points
    vec2 direction;        ///< unit vector a → b
    bool road_edge = false;
};

/// A ray hit on a line.
struct line_hit {
    double along_ray_m = 0;   ///< distance from the ray origin to the line's centre, along the ray [m]
    double perpendicular_m = 0; ///< distance from the ray origin to the line, perpendicular to it [m]
    std::size_t segment = 0;  ///< index into road_geometry::segments()
};

/// Owns the ODE space with the road's geoms (needs ode_library alive: construct after it).
class road_geometry {
public:
    /// Ground plane only (no net: nothing to see).
    road_geometry();
    /// Ground plane plus the lines and surfaces of `net`.
    explicit road_geometry(const road_network& net);
    ~road_geometry();
    road_geometry(const road_geometry&) = delete;
    road_geometry& operator=(const road_geometry&) = delete;

    /// The space holding the line boxes (a quadtree over the net).
    dSpaceID line_space() const noexcept { return line_space_; }
    /// The space holding the lane surface boxes.
    dSpaceID surface_space() const noexcept { return surface_space_; }
    /// The ground plane z = 0 (not in the space).
    dGeomID ground() const noexcept { return ground_; }
    /// The painted lines and their straight pieces (one box each, in this order).
    const std::vector<road_line>& lines() const noexcept { return lines_; }
    const std::vector<line_segment>& segments() const noexcept { return segments_; }

    /// Casts a horizontal ray at marker height from `origin` along the unit vector `direction` over `length_m`
    /// against the lines (category_line). Only lines at most 45° from perpendicular to the ray count (a camera looking
    /// sideways sees lines running along the vehicle, not the ones it crosses). Hits sorted by distance, ties by
    /// segment index, so the result never depends on the space's internal order.
    std::vector<line_hit> cast_lines(const vec2& origin, const vec2& direction, double length_m) const;
    /// True when a vertical ray at `point` meets a lane surface (on a lane or inside a junction).
    bool on_surface(const vec2& point) const;

    /// Half the thickness of the line boxes [m] (hits are corrected by it to the line's centre).
    static constexpr double line_half_thickness_m = 0.01;
    /// Height of the rays that look for lines [m].
    static constexpr double marker_height_m = 0.5;

private:
    explicit road_geometry(const road_network* net);
    void add_line(road_line line);
    void add_surface(const net_lane& lane);

    dSpaceID line_space_ = nullptr;
    dSpaceID surface_space_ = nullptr;
    dGeomID ground_ = nullptr;
    dGeomID ray_ = nullptr;
    std::vector<road_line> lines_;
    std::vector<line_segment> segments_;
};

/// Initialises ODE once per process (dInitODE2) and closes it when the last user goes away.
class ode_library {
public:
    ode_library();
    ~ode_library();
    ode_library(const ode_library&) = delete;
    ode_library& operator=(const ode_library&) = delete;
};

} // namespace adas::vehicle
