// Ball position from the tilting camera's blob, and the tilt servo control (see ball.h).
#include "kickscope/firmware/rcj/ball.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware::rcj {

float focal_x_px(const CameraModel& camera) {
  return 0.5f * static_cast<float>(camera.width_px) / std::tan(0.5f * camera.hfov_rad);
}

float focal_y_px(const CameraModel& camera) {
  return 0.5f * static_cast<float>(camera.height_px) / std::tan(0.5f * camera.vfov_rad);
}

BallObservation ball_from_blob(const CameraModel& camera, float tilt_rad, float x_px, float y_px, float height_px,
                               float ball_radius_m, float min_depression_rad) {
  BallObservation obs;
  // Ray through the blob centre in the camera frame (forward 1, a to the left, b up), turned by the tilt into the
  // robot frame (x forward, y left, z up).
  const float a = -(x_px - 0.5f * static_cast<float>(camera.width_px)) / focal_x_px(camera);
  const float b = -(y_px - 0.5f * static_cast<float>(camera.height_px)) / focal_y_px(camera);
  const float ct = std::cos(tilt_rad);
  const float st = std::sin(tilt_rad);
  const float rx = ct - b * st;
  const float ry = a;
  const float rz = st + b * ct;
  const float horizontal = std::sqrt(rx * rx + ry * ry);
  const float drop = ball_radius_m - camera.height_m;  // ball-centre plane relative to the lens (negative)
  if (std::atan2(rz, horizontal) < -min_depression_rad && drop < 0.0f) {
    const float s = drop / rz;
    obs.local_m = {s * rx, s * ry};
  } else if (height_px > 0.0f) {
    const float along = focal_y_px(camera) * 2.0f * ball_radius_m / height_px;  // lens to ball centre
    const float norm = std::sqrt(horizontal * horizontal + rz * rz);
    obs.local_m = {along * rx / norm, along * ry / norm};
    obs.from_size = true;
  } else {
    return obs;
  }
  obs.valid = true;
  obs.distance_m = obs.local_m.norm();
  return obs;
}

float tilt_command(const CameraModel& camera, const TiltConfig& config, float tilt_rad, bool ball_seen, float y_px,
                   float dt_s) {
  float cmd = tilt_rad;
  if (ball_seen) {
    const float up = std::atan(-(y_px - 0.5f * static_cast<float>(camera.height_px)) / focal_y_px(camera));
    cmd = tilt_rad + config.gain * up;
  } else {
    const float max_step = config.search_rate_radps * std::max(0.0f, dt_s);
    cmd = tilt_rad + std::clamp(config.search_rad - tilt_rad, -max_step, max_step);
  }
  return std::clamp(cmd, camera.tilt_min_rad, camera.tilt_max_rad);
}

}  // namespace kickscope::firmware::rcj
