#include "adas/vehicle/road_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>

namespace adas::vehicle {

namespace {

std::mutex ode_mutex;
int ode_users = 0;

// Geom data: index + 1 into segments_ (so that 0/nullptr means "not a line").
void* tag(std::size_t index) { return reinterpret_cast<void*>(static_cast<std::uintptr_t>(index + 1)); }
std::size_t untag(void* data) { return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(data)) - 1; }

/// Distance from p to a polyline.
double distance_to_polyline(const vec2& p, const std::vector<vec2>& line)
{
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < line.size(); ++i) {
        const vec2 d = line[i] - line[i - 1];
        const double t = std::clamp((p - line[i - 1]).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (line[i - 1] + t * d - p).norm());
    }
    return best;
}

/// The point halfway along a polyline.
vec2 polyline_middle(const std::vector<vec2>& line)
{
    double left = 0.5 * polyline_length(line);
    for (std::size_t i = 1; i < line.size(); ++i) {
        const vec2 d = line[i] - line[i - 1];
        const double len = d.norm();
        if (left <= len) return line[i - 1] + d * (left / len);
        left -= len;
    }
    return line.back();
}

struct ray_context {
    const road_geometry* geometry;
    dGeomID ray;
    vec2 direction;
    std::vector<line_hit>* hits;
};

void collect_line_hit(void* data, dGeomID o1, dGeomID o2)
{
    auto* ctx = static_cast<ray_context*>(data);
    dGeomID other = o1 == ctx->ray ? o2 : o1;
    dContactGeom contact;
    if (dCollide(ctx->ray, other, 1, &contact, sizeof(dContactGeom)) < 1) return;
    const std::size_t index = untag(dGeomGetData(other));
    const line_segment& seg = ctx->geometry->segments()[index];
    const vec2 normal(-seg.direction.y(), seg.direction.x());
    const double cos_incidence = std::abs(ctx->direction.dot(normal));
    if (cos_incidence < std::sqrt(0.5)) return; // a line crossing the ray's path, not one alongside the vehicle
    line_hit h;
    // ODE reports the hit on the box face; the line's centre is half a thickness further along the ray.
    h.along_ray_m = contact.depth + road_geometry::line_half_thickness_m / cos_incidence;
    h.perpendicular_m = h.along_ray_m * cos_incidence;
    h.segment = index;
    ctx->hits->push_back(h);
}

/// [m] each lane surface reaches this far beyond its half width (adjacent lanes overlap)
constexpr double surface_overlap_m = 0.02;

/// Rotation of a box whose x axis runs along the 3D piece (d, dz) and whose y axis stays horizontal (the box's
/// side faces are vertical: a horizontal ray perpendicular to the piece meets them as on a flat road).
void tilted_rotation(dMatrix3 r, const vec2& d, double dz)
{
    dRFrom2Axes(r, d.x(), d.y(), dz, -d.y(), d.x(), 0);
}

struct surface_context {
    dGeomID ray;
    bool hit = false;
};

void collect_surface_hit(void* data, dGeomID o1, dGeomID o2)
{
    auto* ctx = static_cast<surface_context*>(data);
    if (ctx->hit) return;
    dGeomID other = o1 == ctx->ray ? o2 : o1;
    dContactGeom contact;
    if (dCollide(ctx->ray, other, 1, &contact, sizeof(dContactGeom)) > 0) ctx->hit = true;
}

} // namespace

bool nearest_ground_hit(dGeomID ray, dGeomID plane, dGeomID mesh, dContactGeom& contact)
{
    bool hit = dCollide(ray, plane, 1, &contact, sizeof(dContactGeom)) > 0;
    if (mesh) {
        dContactGeom m;
        if (dCollide(ray, mesh, 1, &m, sizeof(dContactGeom)) > 0 && (!hit || m.depth < contact.depth)) {
            contact = m;
            hit = true;
        }
    }
    return hit;
}

ode_library::ode_library()
{
    std::lock_guard<std::mutex> lock(ode_mutex);
    if (ode_users++ == 0) {
        dInitODE2(0);
        dRandSetSeed(0); // nothing we use draws random numbers; fixed anyway
    }
}

ode_library::~ode_library()
{
    std::lock_guard<std::mutex> lock(ode_mutex);
    if (--ode_users == 0) dCloseODE();
}

road_geometry::road_geometry() : road_geometry(nullptr) {}

road_geometry::road_geometry(const road_network* net)
{
    elevated_ = net && net->has_elevation();
    // The ground plane is infinite: it lives outside the space (the wheels collide with it directly).
    ground_ = dCreatePlane(nullptr, 0, 0, 1, 0);
    dGeomSetCategoryBits(ground_, category_ground);
    dGeomSetCollideBits(ground_, 0);
    ray_ = dCreateRay(nullptr, 1.0);
    dGeomSetCategoryBits(ray_, 0);
    if (!net) {
        line_space_ = dSimpleSpaceCreate(nullptr);
        surface_space_ = dSimpleSpaceCreate(nullptr);
        return;
    }
    // Static geometry over a known area: a quadtree over the net's bounding box, leaves of about 50 m.
    vec2 lo(std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& l : net->lanes())
        for (const auto& p : l.shape) {
            lo = lo.cwiseMin(p);
            hi = hi.cwiseMax(p);
        }
    lo -= vec2(20, 20);
    hi += vec2(20, 20);
    const vec2 size = hi - lo, mid = 0.5 * (lo + hi);
    const double largest = std::max(size.x(), size.y());
    const int depth = std::clamp(static_cast<int>(std::ceil(std::log2(largest / 50.0))), 1, 10);
    dVector3 centre = {mid.x(), mid.y(), marker_height_m, 0};
    dVector3 extents = {size.x(), size.y(), 4 * marker_height_m, 0};
    if (elevated_) {
        double zlo = std::numeric_limits<double>::infinity(), zhi = -zlo;
        for (const auto& l : net->lanes())
            for (double z : l.elevation) {
                zlo = std::min(zlo, z);
                zhi = std::max(zhi, z);
            }
        centre[2] = 0.5 * (zlo + zhi) + marker_height_m;
        extents[2] = zhi - zlo + 4 * marker_height_m;
    }
    // Lines and surfaces in separate spaces: a ray then only visits the geoms it can hit.
    line_space_ = dQuadTreeSpaceCreate(nullptr, centre, extents, depth);
    surface_space_ = dQuadTreeSpaceCreate(nullptr, centre, extents, depth);
}

road_geometry::road_geometry(const road_network& net) : road_geometry(&net)
{
    const auto& edges = net.edges();
    const auto& lanes = net.lanes();
    // The lanes of an edge that are road for this vehicle, rightmost first.
    auto road_lanes = [&](const net_edge& e) {
        std::vector<const net_lane*> out;
        for (std::size_t li : e.lanes)
            if (lanes[li].drivable) out.push_back(&lanes[li]);
        return out;
    };
    std::map<std::pair<std::string, std::string>, std::vector<std::size_t>> by_ends; // (from, to) → edges
    for (std::size_t i = 0; i < edges.size(); ++i)
        if (!edges[i].internal) by_ends[{edges[i].from, edges[i].to}].push_back(i);

    for (std::size_t ei = 0; ei < edges.size(); ++ei) {
        const net_edge& e = edges[ei];
        for (std::size_t li : e.lanes) {
            add_surface(lanes[li]);
            if (elevated_) add_mesh_lane(lanes[li]);
        }
        if (e.internal) continue; // junctions carry no painted lines
        const auto rl = road_lanes(e);
        if (rl.empty()) continue;
        for (std::size_t i = 0; i < rl.size(); ++i) {
            road_line line;
            line.points = offset_polyline(rl[i]->shape, -0.5 * rl[i]->width_m);
            line.z = rl[i]->elevation;
            line.road_edge = i == 0;
            line.description = (i == 0 ? "right edge of lane " : "line right of lane ") + rl[i]->id;
            add_line(std::move(line));
        }
        // The leftmost lane's left boundary: the centre line of a two-way road when the opposite edge's leftmost
        // lane shares it (drawn once, by the edge with the smaller id), else the left edge of the carriageway.
        const net_lane& top = *rl.back();
        road_line left;
        left.points = offset_polyline(top.shape, 0.5 * top.width_m);
        left.z = top.elevation;
        left.road_edge = true;
        left.description = "left edge of lane " + top.id;
        if (auto it = by_ends.find({e.to, e.from}); it != by_ends.end()) {
            for (std::size_t oi : it->second) {
                const auto orl = road_lanes(edges[oi]);
                if (orl.empty()) continue;
                const auto other = offset_polyline(orl.back()->shape, 0.5 * orl.back()->width_m);
                if (distance_to_polyline(polyline_middle(left.points), other) < 0.25) {
                    left.road_edge = false;
                    left.description = "centre line between lanes " + top.id + " and " + orl.back()->id;
                    if (edges[oi].id < e.id) left.points.clear(); // the other edge draws it
                    break;
                }
            }
        }
        if (!left.points.empty()) add_line(std::move(left));
    }
    if (elevated_) build_road_surface();
}

road_geometry::~road_geometry()
{
    if (ray_) dGeomDestroy(ray_);
    if (ground_ray_) dGeomDestroy(ground_ray_);
    if (road_surface_) dGeomDestroy(road_surface_);
    if (mesh_data_) dGeomTriMeshDataDestroy(mesh_data_);
    if (ground_) dGeomDestroy(ground_);
    // Destroying a space destroys the geoms in it (cleanup mode is on by default).
    if (line_space_) dSpaceDestroy(line_space_);
    if (surface_space_) dSpaceDestroy(surface_space_);
}

void road_geometry::add_line(road_line line)
{
    const std::size_t line_index = lines_.size();
    const unsigned long category = category_line | (line.road_edge ? category_road_edge : 0ul);
    for (std::size_t i = 1; i < line.points.size(); ++i) {
        line_segment seg;
        seg.line = line_index;
        seg.a = line.points[i - 1];
        seg.b = line.points[i];
        const vec2 d = seg.b - seg.a;
        const double len = d.norm();
        if (len < 1e-6) continue;
        seg.direction = d / len;
        seg.road_edge = line.road_edge;
        const vec2 mid = 0.5 * (seg.a + seg.b);
        dMatrix3 r;
        dGeomID box;
        if (!elevated_) {
            box = dCreateBox(line_space_, len, 2 * line_half_thickness_m, 2 * marker_height_m);
            dRFromAxisAndAngle(r, 0, 0, 1, std::atan2(d.y(), d.x()));
            dGeomSetRotation(box, r);
            dGeomSetPosition(box, mid.x(), mid.y(), marker_height_m);
        } else {
            // Along the piece's grade, centred marker height above it: a ray at marker height over the road beside
            // the line meets its vertical side face wherever along the piece it looks.
            const double dz = line.z[i] - line.z[i - 1];
            box = dCreateBox(line_space_, std::hypot(len, dz), 2 * line_half_thickness_m, 2 * marker_height_m);
            tilted_rotation(r, d, dz);
            dGeomSetRotation(box, r);
            dGeomSetPosition(box, mid.x(), mid.y(), 0.5 * (line.z[i] + line.z[i - 1]) + marker_height_m);
        }
        dGeomSetCategoryBits(box, category);
        dGeomSetCollideBits(box, 0);
        dGeomSetData(box, tag(segments_.size()));
        segments_.push_back(seg);
    }
    lines_.push_back(std::move(line));
}

void road_geometry::add_surface(const net_lane& lane)
{
    for (std::size_t i = 1; i < lane.shape.size(); ++i) {
        const vec2 d = lane.shape[i] - lane.shape[i - 1];
        const double len = d.norm();
        if (len < 1e-6) continue;
        // Lengthened by a quarter width at both ends so that the pieces overlap at bends (no gaps outside), and
        // widened by 2 cm on each side: netconvert rounds shapes to 1 cm by default, so the centres of two 3.25 m
        // lanes can lie 3.26 m apart, and a strip between them would be off the road.
        const vec2 mid = 0.5 * (lane.shape[i] + lane.shape[i - 1]);
        dMatrix3 r;
        dGeomID box;
        if (!elevated_) {
            box = dCreateBox(surface_space_, len + 0.5 * lane.width_m, lane.width_m + 2 * surface_overlap_m, 0.1);
            dRFromAxisAndAngle(r, 0, 0, 1, std::atan2(d.y(), d.x()));
            dGeomSetRotation(box, r);
            dGeomSetPosition(box, mid.x(), mid.y(), -0.05);
        } else { // along the piece's grade, its top face in the road
            const double dz = lane.elevation[i] - lane.elevation[i - 1];
            box = dCreateBox(surface_space_, std::hypot(len, dz) + 0.5 * lane.width_m, lane.width_m + 2 * surface_overlap_m, 0.1);
            tilted_rotation(r, d, dz);
            dGeomSetRotation(box, r);
            const double z_mid = 0.5 * (lane.elevation[i] + lane.elevation[i - 1]);
            dGeomSetPosition(box, mid.x() - 0.05 * r[2], mid.y() - 0.05 * r[6], z_mid - 0.05 * r[10]);
        }
        dGeomSetCategoryBits(box, category_surface);
        dGeomSetCollideBits(box, 0);
        dGeomSetData(box, nullptr);
    }
}

void road_geometry::add_mesh_lane(const net_lane& lane)
{
    // The centre line lengthened at both ends along its end pieces (and their grade) by a quarter width, as the
    // surface boxes are: where a lane meets the next one at an angle (into a junction) no wedge is left open.
    // Offset by the half width plus the boxes' overlap, so adjacent lanes overlap too.
    const auto& s = lane.shape;
    const auto& z = lane.elevation;
    const std::size_t n = s.size();
    const double ext = 0.25 * lane.width_m;
    std::vector<vec2> centre;
    std::vector<double> height;
    centre.reserve(n + 2);
    height.reserve(n + 2);
    {
        const vec2 d = s[1] - s[0];
        const double len = d.norm();
        centre.push_back(s[0] - d * (ext / len));
        height.push_back(z[0] - (z[1] - z[0]) * (ext / len));
    }
    centre.insert(centre.end(), s.begin(), s.end());
    height.insert(height.end(), z.begin(), z.end());
    {
        const vec2 d = s[n - 1] - s[n - 2];
        const double len = d.norm();
        centre.push_back(s[n - 1] + d * (ext / len));
        height.push_back(z[n - 1] + (z[n - 1] - z[n - 2]) * (ext / len));
    }
    const double half = 0.5 * lane.width_m + surface_overlap_m;
    const auto left = offset_polyline(centre, half), right = offset_polyline(centre, -half);
    const auto first = static_cast<dTriIndex>(mesh_vertices_.size() / 3);
    for (std::size_t i = 0; i < centre.size(); ++i) { // vertex first + 2i on the right, + 2i + 1 on the left
        mesh_vertices_.insert(mesh_vertices_.end(), {right[i].x(), right[i].y(), height[i]});
        mesh_vertices_.insert(mesh_vertices_.end(), {left[i].x(), left[i].y(), height[i]});
    }
    for (std::size_t i = 0; i + 1 < centre.size(); ++i) {
        const auto r0 = static_cast<dTriIndex>(first + 2 * i), l0 = r0 + 1, r1 = r0 + 2, l1 = r0 + 3;
        mesh_indices_.insert(mesh_indices_.end(), {r0, r1, l1, r0, l1, l0});
    }
}

void road_geometry::build_road_surface()
{
    if (mesh_indices_.empty()) return;
    double lowest = std::numeric_limits<double>::infinity();
    highest_z_ = -lowest;
    for (std::size_t i = 2; i < mesh_vertices_.size(); i += 3) {
        lowest = std::min(lowest, mesh_vertices_[i]);
        highest_z_ = std::max(highest_z_, mesh_vertices_[i]);
    }
    mesh_data_ = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(mesh_data_, mesh_vertices_.data(), 3 * sizeof(double),
                                static_cast<int>(mesh_vertices_.size() / 3), mesh_indices_.data(),
                                static_cast<int>(mesh_indices_.size()), 3 * sizeof(dTriIndex));
    road_surface_ = dCreateTriMesh(nullptr, mesh_data_, nullptr, nullptr, nullptr);
    dGeomSetCategoryBits(road_surface_, category_ground);
    dGeomSetCollideBits(road_surface_, 0);
    // Off the road nothing but this plane is there: below every road point, so a downward ray that meets the road
    // meets it first.
    dGeomPlaneSetParams(ground_, 0, 0, 1, lowest - ground_below_road_m);
    ground_ray_ = dCreateRay(nullptr, 1.0);
    dGeomSetCategoryBits(ground_ray_, 0);
    dGeomRaySetClosestHit(ground_ray_, 1);
}

double road_geometry::ground_z(const vec2& point, double from_z) const
{
    if (!road_surface_) return 0.0;
    dVector4 plane;
    dGeomPlaneGetParams(ground_, plane);
    const double top = std::min(from_z, highest_z_ + 1.0);
    const double length = std::max(top - plane[3], 0.0) + 1.0;
    dGeomRaySetLength(ground_ray_, length);
    dGeomRaySet(ground_ray_, point.x(), point.y(), top, 0, 0, -1);
    dContactGeom c;
    if (!nearest_ground_hit(ground_ray_, ground_, road_surface_, c)) return plane[3];
    return top - c.depth;
}

std::vector<line_hit> road_geometry::cast_lines(const vec2& origin, const vec2& direction, double length_m, double ground_z_m) const
{
    std::vector<line_hit> hits;
    if (!(length_m > 0) || segments_.empty()) return hits;
    dGeomRaySetLength(ray_, length_m);
    dGeomRaySet(ray_, origin.x(), origin.y(), ground_z_m + marker_height_m, direction.x(), direction.y(), 0);
    dGeomSetCollideBits(ray_, category_line);
    ray_context ctx{this, ray_, direction, &hits};
    dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(line_space_), &ctx, &collect_line_hit);
    std::sort(hits.begin(), hits.end(), [](const line_hit& a, const line_hit& b) {
        return a.along_ray_m != b.along_ray_m ? a.along_ray_m < b.along_ray_m : a.segment < b.segment;
    });
    return hits;
}

bool road_geometry::on_surface(const vec2& point, double ground_z_m) const
{
    dGeomRaySetLength(ray_, 2.0);
    dGeomRaySet(ray_, point.x(), point.y(), ground_z_m + 1.0, 0, 0, -1);
    dGeomSetCollideBits(ray_, category_surface);
    surface_context ctx{ray_};
    dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(surface_space_), &ctx, &collect_surface_hit);
    return ctx.hit;
}

} // namespace adas::vehicle
