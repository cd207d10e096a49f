// Diagonal-pair drive with compass compensation and rotation mixing on the real motors (see drive.h).
#include "kickscope/firmware/rcj/drive.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware::rcj {

namespace {

// Seed-convention wheel order of control::RcjHeadingMixer: front-left, front-right, rear-right, rear-left.
constexpr int kSeedFl = 0;
constexpr int kSeedFr = 1;
constexpr int kSeedRr = 2;
constexpr int kSeedRl = 3;
const std::array<control::MotorSide, control::kMaxWheels> kSeedSides{
    control::MotorSide::kLeft, control::MotorSide::kRight, control::MotorSide::kRight, control::MotorSide::kLeft};

// Real motor indices of robot_io.h.
constexpr size_t kRealFl = 0;
constexpr size_t kRealRl = 1;
constexpr size_t kRealRr = 2;
constexpr size_t kRealFr = 3;

/// Drive power from which the multiplicative mixing alone turns the robot fast enough.
constexpr float kFullMixPower = 0.4f;

MotorDuties seed_to_real(const control::WheelSpeeds& w) {
  MotorDuties m{};
  m[kRealFl] = -w[kSeedFl];
  m[kRealRl] = -w[kSeedRl];
  m[kRealRr] = w[kSeedRr];
  m[kRealFr] = w[kSeedFr];
  return m;
}

}  // namespace

MotorDuties diagonal_to_motors(const control::DiagonalPowers& d) {
  return seed_to_real({d.diag_right, d.diag_left, d.diag_right, d.diag_left});
}

MotorDuties mix_drive(float drive_rad, float power, float compass_rad, float turn_ccw) {
  const control::DiagonalPowers d = control::rcj_diagonal_drive(drive_rad, compass_rad, power);
  control::WheelSpeeds w{d.diag_right, d.diag_left, d.diag_right, d.diag_left};
  // The seed's mixing turns through the forward component of the drive, power * cos(phi): it takes the share
  // |cos(phi)| * min(1, power / kFullMixPower) of the turn, the additive term the rest.
  const float forward = power > 1e-4f ? std::cos(drive_rad - compass_rad) : 0.0f;
  const float share = std::abs(forward) * std::min(1.0f, power / kFullMixPower);
  if (share > 0.0f) {
    const float turn_cw = -turn_ccw * share * (forward >= 0.0f ? 1.0f : -1.0f);
    w = control::rcj_rotation_mix(w, kSeedSides, control::kMaxWheels, turn_cw);
  }
  MotorDuties m = seed_to_real(w);
  const float additive = turn_ccw * (1.0f - share);
  float peak = 0.0f;
  for (float& duty : m) {
    duty += additive;
    peak = std::max(peak, std::abs(duty));
  }
  if (peak > 1.0f) {
    for (float& duty : m) duty /= peak;
  }
  return m;
}

MotorDuties DriveController::update(float drive_rad, float power, float target_heading_rad, float compass_rad,
                                    float dt_s, float max_turn) {
  last_turn_ = std::clamp(heading_.update(target_heading_rad, compass_rad, dt_s), -max_turn, max_turn);
  return mix_drive(drive_rad, power, compass_rad, last_turn_);
}

}  // namespace kickscope::firmware::rcj
