// Pinhole camera model on a robot: the frames and projections declared in camera.h.
#include "kickscope/vision/camera.h"

#include <cassert>
#include <cmath>
#include <numbers>

#include "kickscope/core/units.h"

namespace kickscope::vision {

namespace {

// Camera axes in the robot frame for a downward tilt t: z_c = (cos t, 0, -sin t) along the optical axis,
// x_c = (0, -1, 0) to the image right, y_c = (-sin t, 0, -cos t) to the image bottom (x_c cross y_c = z_c).
struct Axes {
  Vec3 x;
  Vec3 y;
  Vec3 z;
};

Axes axes(const CameraMount& m) {
  const double c = std::cos(m.tilt_rad);
  const double s = std::sin(m.tilt_rad);
  return {Vec3(0.0, -1.0, 0.0), Vec3(-s, 0.0, -c), Vec3(c, 0.0, -s)};
}

Vec3 optical_centre(const CameraMount& m) {
  return Vec3(m.forward_m, 0.0, m.height_m);
}

}  // namespace

CameraIntrinsics intrinsics_from_hfov(int width_px, int height_px, double hfov_rad) {
  assert(width_px > 0 && height_px > 0 && hfov_rad > 0.0 && hfov_rad < std::numbers::pi);
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fx_px = 0.5 * width_px / std::tan(0.5 * hfov_rad);
  k.fy_px = k.fx_px;
  k.cx_px = 0.5 * width_px;
  k.cy_px = 0.5 * height_px;
  return k;
}

Camera default_camera(int width_px, int height_px) {
  Camera c;
  c.intrinsics = intrinsics_from_hfov(width_px, height_px, deg_to_rad(kDefaultHfovDeg));
  c.mount.height_m = kDefaultCameraHeightM;
  c.mount.tilt_rad = deg_to_rad(kDefaultTiltDeg);
  return c;
}

Vec2 field_to_robot(const Pose2& pose, const Vec2& p_field_m) {
  const Vec2 d = p_field_m - pose.pos_m;
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  return Vec2(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
}

Vec2 robot_to_field(const Pose2& pose, const Vec2& p_robot_m) {
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  return pose.pos_m + Vec2(c * p_robot_m.x() - s * p_robot_m.y(), s * p_robot_m.x() + c * p_robot_m.y());
}

Vec3 robot_to_camera(const Camera& camera, const Vec3& p_robot_m) {
  const Axes a = axes(camera.mount);
  const Vec3 d = p_robot_m - optical_centre(camera.mount);
  return Vec3(a.x.dot(d), a.y.dot(d), a.z.dot(d));
}

Vec3 pixel_ray_robot(const Camera& camera, const Vec2& pixel) {
  const CameraIntrinsics& k = camera.intrinsics;
  const Axes a = axes(camera.mount);
  const double xn = (pixel.x() - k.cx_px) / k.fx_px;
  const double yn = (pixel.y() - k.cy_px) / k.fy_px;
  return xn * a.x + yn * a.y + a.z;
}

std::optional<Vec2> project_robot_point(const Camera& camera, const Vec3& p_robot_m) {
  const Vec3 pc = robot_to_camera(camera, p_robot_m);
  if (pc.z() < camera.near_m) return std::nullopt;
  const CameraIntrinsics& k = camera.intrinsics;
  return Vec2(k.cx_px + k.fx_px * pc.x() / pc.z(), k.cy_px + k.fy_px * pc.y() / pc.z());
}

std::optional<Vec2> project_field_point(const Camera& camera, const Pose2& pose, const Vec3& p_field_m) {
  const Vec2 r = field_to_robot(pose, p_field_m.head<2>());
  return project_robot_point(camera, Vec3(r.x(), r.y(), p_field_m.z()));
}

double pixel_bearing_rad(const Camera& camera, const Vec2& pixel) {
  const Vec3 d = pixel_ray_robot(camera, pixel);
  return std::atan2(d.y(), d.x());
}

std::optional<Vec2> pixel_to_floor(const Camera& camera, const Vec2& pixel, double plane_z_m) {
  const Vec3 d = pixel_ray_robot(camera, pixel);
  const Vec3 o = optical_centre(camera.mount);
  const double dz = plane_z_m - o.z();
  // The plane is reached going forward only when the ray points towards it.
  if (d.z() == 0.0 || dz / d.z() <= 0.0) return std::nullopt;
  const double s = dz / d.z();
  return Vec2(o.x() + s * d.x(), o.y() + s * d.y());
}

bool in_image(const Camera& camera, const Vec2& pixel) {
  return pixel.x() >= 0.0 && pixel.y() >= 0.0 && pixel.x() < camera.intrinsics.width_px &&
         pixel.y() < camera.intrinsics.height_px;
}

}  // namespace kickscope::vision
