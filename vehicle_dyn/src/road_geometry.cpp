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
    const dVector3 centre = {mid.x(), mid.y(), marker_height_m, 0};
    const dVector3 extents = {size.x(), size.y(), 4 * marker_height_m, 0};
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
        for (std::size_t li : e.lanes) add_surface(lanes[li]);
        if (e.internal) continue; // junctions carry no painted lines
        const auto rl = road_lanes(e);
        if (rl.empty()) continue;
        for (std::size_t i = 0; i < rl.size(); ++i) {
            road_line line;
            line.points = offset_polyline(rl[i]->shape, -0.5 * rl[i]->width_m);
            line.road_edge = i == 0;
            line.description = (i == 0 ? "right edge of lane " : "line right of lane ") + rl[i]->id;
            add_line(std::move(line));
        }
        // The leftmost lane's left boundary: the centre line of a two-way road when the opposite edge's leftmost
        // lane shares it (drawn once, by the edge with the smaller id), else the left edge of the carriageway.
        const net_lane& top = *rl.back();
        road_line left;
        left.points = offset_polyline(top.shape, 0.5 * top.width_m);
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
}

road_geometry::~road_geometry()
{
    if (ray_) dGeomDestroy(ray_);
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
        dGeomID box = dCreateBox(line_space_, len, 2 * line_half_thickness_m, 2 * marker_height_m);
        dMatrix3 r;
        dRFromAxisAndAngle(r, 0, 0, 1, std::atan2(d.y(), d.x()));
        dGeomSetRotation(box, r);
        dGeomSetPosition(box, mid.x(), mid.y(), marker_height_m);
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
        dGeomID box = dCreateBox(surface_space_, len + 0.5 * lane.width_m, lane.width_m + 2 * surface_overlap_m, 0.1);
        dMatrix3 r;
        dRFromAxisAndAngle(r, 0, 0, 1, std::atan2(d.y(), d.x()));
        dGeomSetRotation(box, r);
        dGeomSetPosition(box, mid.x(), mid.y(), -0.05);
        dGeomSetCategoryBits(box, category_surface);
        dGeomSetCollideBits(box, 0);
        dGeomSetData(box, nullptr);
    }
}

std::vector<line_hit> road_geometry::cast_lines(const vec2& origin, const vec2& direction, double length_m) const
{
    std::vector<line_hit> hits;
    if (!(length_m > 0) || segments_.empty()) return hits;
    dGeomRaySetLength(ray_, length_m);
    dGeomRaySet(ray_, origin.x(), origin.y(), marker_height_m, direction.x(), direction.y(), 0);
    dGeomSetCollideBits(ray_, category_line);
    ray_context ctx{this, ray_, direction, &hits};
    dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(line_space_), &ctx, &collect_line_hit);
    std::sort(hits.begin(), hits.end(), [](const line_hit& a, const line_hit& b) {
        return a.along_ray_m != b.along_ray_m ? a.along_ray_m < b.along_ray_m : a.segment < b.segment;
    });
    return hits;
}

bool road_geometry::on_surface(const vec2& point) const
{
    dGeomRaySetLength(ray_, 2.0);
    dGeomRaySet(ray_, point.x(), point.y(), 1.0, 0, 0, -1);
    dGeomSetCollideBits(ray_, category_surface);
    surface_context ctx{ray_};
    dSpaceCollide2(ray_, reinterpret_cast<dGeomID>(surface_space_), &ctx, &collect_surface_hit);
    return ctx.hit;
}

} // namespace adas::vehicle
