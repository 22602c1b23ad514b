#pragma once
/// The road as ODE geometry: the ground the wheels stand on, one thin vertical box per straight piece of every
/// painted line (lane boundaries and road edges of the normal edges), and one flat box per piece of every lane
/// surface (normal and internal junction lanes), lines and surfaces each in a quadtree space over the net. The
/// lane camera finds lines by ray casts against the boxes.
///
/// A flat net (every z 0) stands on the plane z = 0. A net with elevation (road_network::has_elevation) gets a
/// triangle mesh of the lane surfaces as the road the wheels stand on, the boxes follow the lanes' z (tilted along
/// their pieces), and the plane lies below the lowest road point (off the road the car drops onto it: the terrain
/// beside the road is not modelled). See docs/vehicle.md "The road".
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <ode/ode.h>

#include "adas/vehicle/road_network.h"

namespace adas::vehicle {

static_assert(sizeof(dReal) == sizeof(double), "ODE must be built in double precision (dDOUBLE)");

/// ODE category bits of the road's geoms (a ray's collide bits select what it sees).
enum road_category : unsigned long {
    category_ground = 1u << 0,    ///< the ground: the plane and, on a net with elevation, the road mesh
    category_line = 1u << 1,      ///< a painted line (lane boundary or road edge)
    category_road_edge = 1u << 2, ///< a line that is the edge of the carriageway (set together with category_line)
    category_surface = 1u << 3,   ///< a lane surface (normal or internal)
};

/// One painted line: a polyline with what it separates.
struct road_line {
    std::vector<vec2> points;
    std::vector<double> z;    ///< height of each point [m] (its lane's elevation)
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
    /// The ground plane (not in the space): z = 0, or on a net with elevation ground_below_road_m below the lowest
    /// road point.
    dGeomID ground() const noexcept { return ground_; }
    /// The lane surfaces as one triangle mesh (not in a space) on a net with elevation; nullptr on a flat net.
    dGeomID road_surface() const noexcept { return road_surface_; }
    /// The net has elevation: the ground is road_surface() above ground() (else the plane z = 0 alone).
    bool has_elevation() const noexcept { return road_surface_ != nullptr; }
    /// Height of the ground (road mesh or plane) at `point`: the first hit of a ray straight down from `from_z`
    /// (at most 1 m above the highest road point) [m]. 0 on a flat net.
    double ground_z(const vec2& point, double from_z = std::numeric_limits<double>::infinity()) const;
    /// The painted lines and their straight pieces (one box each, in this order).
    const std::vector<road_line>& lines() const noexcept { return lines_; }
    const std::vector<line_segment>& segments() const noexcept { return segments_; }

    /// Casts a horizontal ray at marker height above `ground_z_m` (the road's height at `origin`) from `origin`
    /// along the unit vector `direction` over `length_m` against the lines (category_line). Only lines at most 45° from perpendicular to the ray count (a camera looking
    /// sideways sees lines running along the vehicle, not the ones it crosses). Hits sorted by distance, ties by
    /// segment index, so the result never depends on the space's internal order.
    std::vector<line_hit> cast_lines(const vec2& origin, const vec2& direction, double length_m, double ground_z_m = 0) const;
    /// True when a vertical ray at `point` from 1 m above `ground_z_m` to 1 m below meets a lane surface (on a lane
    /// or inside a junction).
    bool on_surface(const vec2& point, double ground_z_m = 0) const;

    /// Half the thickness of the line boxes [m] (hits are corrected by it to the line's centre).
    static constexpr double line_half_thickness_m = 0.01;
    /// Height of the rays that look for lines [m].
    static constexpr double marker_height_m = 0.5;
    /// On a net with elevation the plane lies this far below the lowest point of the road mesh [m]: far enough that
    /// it never competes with the road (netconvert rounds z to 1 cm), near enough that leaving the road where it is
    /// lowest is a kerb, not a fall.
    static constexpr double ground_below_road_m = 0.2;

private:
    explicit road_geometry(const road_network* net);
    void add_line(road_line line);
    void add_surface(const net_lane& lane);
    void add_mesh_lane(const net_lane& lane);
    void build_road_surface();

    dSpaceID line_space_ = nullptr;
    dSpaceID surface_space_ = nullptr;
    dGeomID ground_ = nullptr;
    dGeomID ray_ = nullptr;
    bool elevated_ = false;                 ///< the net has elevation (boxes tilted, mesh built)
    dGeomID road_surface_ = nullptr;        ///< the lane surfaces' mesh (elevated nets)
    dGeomID ground_ray_ = nullptr;          ///< vertical ray for ground_z (closest hit on the mesh)
    dTriMeshDataID mesh_data_ = nullptr;
    std::vector<double> mesh_vertices_;     ///< x, y, z per vertex (ODE keeps pointers into these)
    std::vector<dTriIndex> mesh_indices_;   ///< three per triangle, counter-clockwise seen from above
    double highest_z_ = 0;                  ///< highest vertex of the mesh [m]
    std::vector<road_line> lines_;
    std::vector<line_segment> segments_;
};

/// The nearest hit of `ray` on the ground: the plane and, when `mesh` is not null, the road mesh (for a downward ray
/// the highest ground below it). Set the ray's closest-hit flag (dGeomRaySetClosestHit) for the mesh.
bool nearest_ground_hit(dGeomID ray, dGeomID plane, dGeomID mesh, dContactGeom& contact);

/// Initialises ODE once per process (dInitODE2) and closes it when the last user goes away.
class ode_library {
public:
    ode_library();
    ~ode_library();
    ode_library(const ode_library&) = delete;
    ode_library& operator=(const ode_library&) = delete;
};

} // namespace adas::vehicle
