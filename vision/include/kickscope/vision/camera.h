// A pinhole camera mounted on a robot: intrinsics from resolution and horizontal field of view, the mount pose
// (height, forward offset, downward tilt), and the projections pixel <-> bearing and floor point <-> pixel.
#pragma once

#include <optional>

#include "kickscope/core/field.h"

namespace kickscope::vision {

/// Pinhole intrinsics in pixels. Continuous pixel coordinates: pixel (i, j) covers [i, i+1) x [j, j+1), so the
/// centre of the top-left pixel is (0.5, 0.5) and a centred principal point is (width/2, height/2). u grows to
/// the right, v downwards. No lens distortion.
struct CameraIntrinsics {
  int width_px = 640;
  int height_px = 480;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
};

/// Square pixels and a centred principal point; `hfov_rad` is the full horizontal field of view (0, pi).
CameraIntrinsics intrinsics_from_hfov(int width_px, int height_px, double hfov_rad);

/// Where the camera sits on the robot. Robot frame: x forward, y left, z up, origin on the floor under the
/// robot's centre. The optical axis points along +x, pitched down by `tilt_rad` (positive = looking down).
struct CameraMount {
  double height_m = 0.14;
  double forward_m = 0.0;  ///< optical centre ahead of the robot's centre
  double tilt_rad = 0.0;
};

struct Camera {
  CameraIntrinsics intrinsics;
  CameraMount mount;
  /// Points closer than this along the optical axis are clipped (rendering) or not projected.
  double near_m = 0.01;
};

/// A robot (or camera carrier) pose in the field frame.
struct Pose2 {
  Vec2 pos_m = Vec2::Zero();
  double theta_rad = 0.0;
};

/// The command line's default robot camera: 70 degrees horizontal field of view, optical centre 0.14 m above
/// the floor (just under the top of a 0.15 m SSL robot) over the robot's centre, tilted 10 degrees down (the
/// horizon 1/6 of the image height above the centre at 640 x 480; the floor is in view from 0.18 m ahead).
inline constexpr double kDefaultHfovDeg = 70.0;
inline constexpr double kDefaultCameraHeightM = 0.14;
inline constexpr double kDefaultTiltDeg = 10.0;
Camera default_camera(int width_px, int height_px);

/// Field frame -> robot frame (2D, floor plane) and back.
Vec2 field_to_robot(const Pose2& pose, const Vec2& p_field_m);
Vec2 robot_to_field(const Pose2& pose, const Vec2& p_robot_m);

/// A point in the robot frame (metres) -> camera frame (x right, y down, z along the optical axis; metres).
Vec3 robot_to_camera(const Camera& camera, const Vec3& p_robot_m);
/// Direction of the viewing ray through pixel (u, v), in the robot frame (not normalised).
Vec3 pixel_ray_robot(const Camera& camera, const Vec2& pixel);

/// Projects a robot-frame point to continuous pixel coordinates; empty when it is not in front of the near
/// plane. The result may lie outside the image.
std::optional<Vec2> project_robot_point(const Camera& camera, const Vec3& p_robot_m);
/// Same for a field-frame point (x, y in the field frame, z above the floor) seen from `pose`.
std::optional<Vec2> project_field_point(const Camera& camera, const Pose2& pose, const Vec3& p_field_m);

/// Horizontal bearing of the ray through pixel (u, v) about the camera's vertical axis: radians, CCW from the
/// robot's forward axis (a target left of the image centre has a positive bearing). With zero tilt this is
/// atan((cx - u) / fx).
double pixel_bearing_rad(const Camera& camera, const Vec2& pixel);

/// Where the ray through pixel (u, v) meets the horizontal plane at height `plane_z_m`, in the robot frame;
/// empty when the ray does not reach the plane going forward (at or above the horizon for the floor).
std::optional<Vec2> pixel_to_floor(const Camera& camera, const Vec2& pixel, double plane_z_m = 0.0);

/// True when a continuous pixel position lies inside the image.
bool in_image(const Camera& camera, const Vec2& pixel);

}  // namespace kickscope::vision
