// Heading hold while translating (a PID on the wrapped heading error giving omega), and the RoboCupJunior
// diagonal-pair drive with "speed up one side, slow the other" rotation mixing (the RoboCupJunior robot,
// "Robot movement"; docs/sources.md).
#pragma once

#include <array>
#include <cstdint>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/control/pid.h"

namespace kickscope::control {

/// omega = PID(wrap(target - heading)); the output limits of `pid` bound omega (rad/s).
class HeadingHold {
 public:
  HeadingHold() = default;
  explicit HeadingHold(const PidConfig& pid) : pid_(pid) {}
  /// Returns omega (rad/s, CCW) that turns `heading_rad` towards `target_rad` by the shorter way.
  float update(float target_rad, float heading_rad, float dt_s);
  void reset() {
    pid_.reset();
    primed_ = false;
  }
  const Pid& pid() const { return pid_; }

 private:
  Pid pid_;
  float unwrapped_rad_ = 0.0f;  ///< continuous heading, so the derivative on the measurement never sees a wrap
  float last_heading_rad_ = 0.0f;
  bool primed_ = false;
};

/// Powers of the two diagonal motor pairs of an X-configured 4-wheel RoboCupJunior robot.
struct DiagonalPowers {
  float diag_right = 0.0f;  ///< pair that drives along the front-right diagonal (-45 degrees from forward)
  float diag_left = 0.0f;   ///< pair that drives along the front-left diagonal (+45 degrees)
};

/// Splits a drive of `power` in field direction `drive_rad` for a robot whose compass reads `compass_rad`
/// (both CCW from the field forward axis) onto the diagonals: theta_r = 45 deg - compass + drive,
/// diag_right = power cos(theta_r), diag_left = power sin(theta_r) (seed 000: theta_r = 45 - beta_cmp + beta_m).
DiagonalPowers rcj_diagonal_drive(float drive_rad, float compass_rad, float power);

enum class MotorSide : uint8_t { kLeft, kRight };

/// Rotation while moving by mixing (seed 000): to turn clockwise the motors left of the robot's front are
/// multiplied by `ratio` and the right ones divided by it; `turn_cw` > 0 turns clockwise, < 0
/// counter-clockwise, and ratio = 1 + |turn_cw|. Commands of wheels beyond `num_wheels` are left unchanged.
WheelSpeeds rcj_rotation_mix(const WheelSpeeds& cmd, const std::array<MotorSide, kMaxWheels>& side, int num_wheels,
                             float turn_cw);

/// The compass-compensated RoboCupJunior drive: diagonal powers plus a heading PID whose output (clockwise
/// positive, limited by the PID output limits) sets the left/right mixing ratio.
class RcjHeadingMixer {
 public:
  RcjHeadingMixer() = default;
  RcjHeadingMixer(const PidConfig& pid, const std::array<MotorSide, kMaxWheels>& side) : heading_(pid), side_(side) {}
  /// Motor commands for wheels [front-left, front-right, rear-right, rear-left]: the front-left/rear-right pair
  /// gets diag_right, the front-right/rear-left pair diag_left; then mixed towards `target_heading_rad`.
  WheelSpeeds update(float drive_rad, float power, float target_heading_rad, float compass_rad, float dt_s);

 private:
  HeadingHold heading_;
  std::array<MotorSide, kMaxWheels> side_{MotorSide::kLeft, MotorSide::kRight, MotorSide::kRight, MotorSide::kLeft};
};

}  // namespace kickscope::control
