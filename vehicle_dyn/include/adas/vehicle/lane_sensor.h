#pragma once
/// The lane camera: what the LKA sees (paper Algorithm 1), measured by ray casts against road_geometry.
///
/// Measuring point P: on the ground below the vehicle's centre line, camera.x_from_cg_m ahead of the CG (the front
/// axle in the presets). Horizontal rays go from P to the vehicle's left and right (perpendicular to its heading) and
/// from the preview point P + preview·heading, at marker height above the road there (on a net with elevation the
/// road's height at the preview point is found by a ray down onto the road mesh). A line is seen when it lies within the sight range
/// min(camera.range_m, visibility) of P (for the preview rays: of P, along the line of sight).
/// Not seen → the distance outputs are −1, the angles 0 with road_angle_valid false, lane_index −1.
#include "adas/vehicle/road_geometry.h"
#include "adas/vehicle/vehicle_spec.h"

namespace adas::vehicle {

/// One reading of the lane camera.
struct lane_reading {
    double lane_d_left_m = -1;   ///< P to the nearest line on the left, perpendicular to that line; −1 none seen
    double lane_d_right_m = -1;  ///< P to the nearest line on the right; −1 none seen
    double lane_width_m = -1;    ///< lane_d_left + lane_d_right when both are seen, else −1
    double road_width_m = -1;    ///< between the left and right edges of the carriageway across P; −1 unless both seen
    double veh_road_angle_rad = 0; ///< direction of the lane lines seen between P and the preview point, relative to
                                   ///< the vehicle heading, CCW positive (road turns left of the vehicle → positive)
    double seg_rel_yaw_rad = 0;  ///< heading of the line segment beside P relative to the vehicle heading, CCW positive
    int lane_index = -1;         ///< lanes between P and the right edge of the carriageway: 0 = rightmost lane (on a
                                 ///< two-way road 0 = own lane, 1 = oncoming lane); −1 when the right edge is not seen
    bool road_angle_valid = false; ///< veh_road_angle and seg_rel_yaw were measured
    bool on_road = false;        ///< P lies on a lane surface (normal or junction)
};

/// Reads the lane lines around a pose.
class lane_sensor {
public:
    /// A camera as the vehicle file describes it.
    explicit lane_sensor(const camera_spec& camera) : camera_(camera) {}

    /// `point` is the measuring point P on the ground and `ground_z_m` the road's height there, `yaw_rad` the vehicle
    /// heading, `visibility_m` the weather's.
    lane_reading read(const road_geometry& road, const vec2& point, double yaw_rad, double visibility_m,
                      double ground_z_m = 0) const;

    const camera_spec& camera() const noexcept { return camera_; }

private:
    camera_spec camera_;
};

/// Angle wrapped to (−π, π].
double wrap_angle(double a);

} // namespace adas::vehicle
