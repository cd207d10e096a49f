// Ball location from the camera on its tilting servo (docs/sources.md, "Ball Location"), into field
// coordinates with the compass and the position estimate, and the servo control that keeps the ball centred.
//
// Seed: D_t = D_bcY + D_c + D_cr with D_bcY = sin(theta_c) * D_cb (the camera-to-ball distance D_cb from the
// blob's height by a fitted curve) and D_c, D_cr the mount offsets; then (X_b, Y_b) = D_t (sin(-theta_cmp),
// cos(-theta_cmp)) in the seed's frame. Our reading, for robot_io.h's pinhole CameraModel on the robot's axis
// (D_cr = 0): the blob centre's pixel gives a ray in the camera frame, the servo tilt turns it into the robot
// frame, and the ray meets the horizontal plane of the ball's centre (height ball_radius) at the ball: exact
// for a pinhole camera and much less sensitive to a pixel of noise than the size. When that ray is too close to
// horizontal (the ball far away, or above the horizon by noise), the distance along the ray comes from the blob
// height instead, as in the seed: D_cb = f_y * 2 * ball_radius / height_px. Then field = position +
// rotate(local, compass) (the seed's equation 3 in the SSL frame).
#pragma once

#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

using control::Vec2f;

struct BallObservation {
  bool valid = false;
  bool from_size = false;     ///< the distance came from the blob height, not the ground-plane ray
  Vec2f local_m{0.0f, 0.0f};  ///< ball centre in the robot frame (x forward, y left)
  float distance_m = 0.0f;    ///< horizontal distance from the robot's centre
};

/// Focal lengths in pixels of `camera` (horizontal, vertical).
float focal_x_px(const CameraModel& camera);
float focal_y_px(const CameraModel& camera);

/// The ball in the robot frame from one blob at servo tilt `tilt_rad`. `min_depression_rad`: the ray must point
/// this far below the ball-centre plane for the ground-plane method (else the blob height is used; invalid
/// when that is <= 0 too).
BallObservation ball_from_blob(const CameraModel& camera, float tilt_rad, float x_px, float y_px, float height_px,
                               float ball_radius_m, float min_depression_rad = 0.035f);

/// The observation in field coordinates for a robot at `robot_m` with compass heading `heading_rad`.
inline Vec2f ball_to_field(const Vec2f& local_m, const Vec2f& robot_m, float heading_rad) {
  return robot_m + control::local_to_global(local_m, heading_rad);
}

struct TiltConfig {
  float gain = 0.5f;               ///< fraction of the vertical angle error corrected per tick
  float search_rad = -0.35f;       ///< tilt to return to while the ball is not seen (20 degrees down)
  float search_rate_radps = 1.0f;  ///< how fast it returns there
};

/// Servo command that keeps the ball in the vertical centre of the image (the seed's "Y" test): the blob's
/// vertical angle from the optical axis times `gain` added to the current tilt; without a ball the tilt moves
/// towards `search_rad`. Clamped to the camera's tilt range.
float tilt_command(const CameraModel& camera, const TiltConfig& config, float tilt_rad, bool ball_seen, float y_px,
                   float dt_s);

}  // namespace kickscope::firmware::rcj
