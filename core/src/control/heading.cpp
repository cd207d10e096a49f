// Heading hold and RoboCupJunior diagonal-pair drive mixing (see heading.h).
#include "kickscope/core/control/heading.h"

#include <cmath>

#include "kickscope/core/control/vec.h"

namespace kickscope::control {

float HeadingHold::update(float target_rad, float heading_rad, float dt_s) {
  if (!primed_) {
    unwrapped_rad_ = heading_rad;
    primed_ = true;
  } else {
    unwrapped_rad_ += wrap_angle_f(heading_rad - last_heading_rad_);
  }
  last_heading_rad_ = heading_rad;
  // Setpoint = continuous heading + wrapped error: the PID error is the shorter way round and its derivative
  // acts on the real turn rate.
  const float setpoint = unwrapped_rad_ + wrap_angle_f(target_rad - heading_rad);
  return pid_.update(setpoint, unwrapped_rad_, 0.0f, dt_s);
}

DiagonalPowers rcj_diagonal_drive(float drive_rad, float compass_rad, float power) {
  const float theta_r = deg_to_rad_f(45.0f) - compass_rad + drive_rad;
  return {power * std::cos(theta_r), power * std::sin(theta_r)};
}

WheelSpeeds rcj_rotation_mix(const WheelSpeeds& cmd, const std::array<MotorSide, kMaxWheels>& side, int num_wheels,
                             float turn_cw) {
  const float ratio = 1.0f + std::abs(turn_cw);
  // Clockwise: left side faster, right side slower; counter-clockwise the opposite.
  const float left = turn_cw >= 0.0f ? ratio : 1.0f / ratio;
  const float right = 1.0f / left;
  WheelSpeeds out = cmd;
  for (int i = 0; i < num_wheels && i < kMaxWheels; ++i) out[i] *= side[i] == MotorSide::kLeft ? left : right;
  return out;
}

WheelSpeeds RcjHeadingMixer::update(float drive_rad, float power, float target_heading_rad, float compass_rad,
                                    float dt_s) {
  const DiagonalPowers d = rcj_diagonal_drive(drive_rad, compass_rad, power);
  const WheelSpeeds cmd{d.diag_right, d.diag_left, d.diag_right, d.diag_left};
  // A positive (CCW) heading error needs a counter-clockwise turn, i.e. a negative clockwise command.
  const float ccw = heading_.update(target_heading_rad, compass_rad, dt_s);
  return rcj_rotation_mix(cmd, side_, kMaxWheels, -ccw);
}

}  // namespace kickscope::control
