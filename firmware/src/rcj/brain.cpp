// The RoboCupJunior robot's main loop (see brain.h); first version: holds still unless playing, then turns and
// drives towards the ball bearing the camera reports.
#include "kickscope/firmware/rcj/brain.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware::rcj {

Brain::Brain(const BrainConfig& config) : config_(config) {
  estimate_.role = config.initial_role;
}

void Brain::reset(float x_m, float y_m, float heading_rad) {
  estimate_.pos_valid = true;
  estimate_.x_m = x_m;
  estimate_.y_m = y_m;
  estimate_.heading_rad = heading_rad;
  estimate_.ball_valid = false;
}

Actuators Brain::step(const Sensors& sensors, const GameState& game, float dt_s) {
  (void)dt_s;
  Actuators out;
  estimate_.heading_rad = sensors.compass_rad;
  if (!game.playing || !sensors.ball_seen) return out;
  // Bearing of the blob from the image centre (x right in the image is clockwise from the robot's front).
  const CameraModel& cam = config_.geometry.camera;
  const float fx = 0.5f * static_cast<float>(cam.width_px) / std::tan(0.5f * cam.hfov_rad);
  const float bearing = std::atan((0.5f * static_cast<float>(cam.width_px) - sensors.ball_x_px) / fx);
  // Wheel i at 45 + 90 i degrees drives 90 degrees CCW of its mount: duty = sin(direction - mount).
  for (int i = 0; i < kMotorCount; ++i) {
    const float mount = 0.7853982f + 1.5707963f * static_cast<float>(i);
    out.motor_duty[static_cast<size_t>(i)] = std::clamp(0.5f * std::sin(bearing - mount) + 0.3f * bearing, -1.0f, 1.0f);
  }
  out.dribbler_duty = sensors.ball_in_mouth ? 1.0f : 0.0f;
  return out;
}

}  // namespace kickscope::firmware::rcj
