// Line sensors, kicker and dribbler (docs/sources.md, RCJ robot: bottom layer, devices): back off a white line so the
// robot stays in the field, kick when the ball is in the mouth and the goal is ahead, run the dribbler while
// the ball is in the mouth.
#pragma once

#include <array>

#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

using control::Vec2f;

/// Body-frame directions of the line modules (robot_io.h: front, left, right).
inline constexpr std::array<float, kLineSensorCount> kLineSensorAngleRad{0.0f, 1.5707963f, -1.5707963f};

struct LineGuardConfig {
  float hold_s = 0.30f;  ///< keep backing off this long after the last line reading
  float power = 0.6f;
};

/// Backs the robot off a line: while a module sees the line (and hold_s after), the escape direction is opposite
/// the mean direction of the modules that saw it (body frame), or one the caller knows better (update_towards).
class LineGuard {
 public:
  explicit LineGuard(const LineGuardConfig& config = {}) : config_(config) {}
  /// Returns true while escaping (direction from the modules: without a position estimate).
  bool update(const std::array<bool, kLineSensorCount>& line, float dt_s);
  /// Same with a known escape direction (robot frame) while `seen`.
  bool update_towards(bool seen, float escape_body_rad, float dt_s);
  bool active() const { return remaining_s_ > 0.0f; }
  /// Escape direction in the robot frame (valid while active).
  float escape_body_rad() const { return escape_rad_; }
  float power() const { return config_.power; }
  void reset() { remaining_s_ = 0.0f; }

 private:
  LineGuardConfig config_;
  float remaining_s_ = 0.0f;
  float escape_rad_ = 0.0f;
};

/// The outer white line (|x| = half_length_line_m, |y| = half_width_line_m, the field's playing area) near
/// `pos_m`: true when the robot centre is within `near_m` of it (or beyond it), with the field direction back
/// into the field in `*escape_field_rad` (away from each nearby line; both near a corner). Lines that are
/// not near (penalty area, centre) are no reason to back off.
bool outer_line_escape(const Vec2f& pos_m, float half_length_line_m, float half_width_line_m, float near_m,
                       float* escape_field_rad);

struct KickConfig {
  float max_distance_m = 1.3f;  ///< the goal mouth must be nearer than this along the heading
  float post_margin_m = 0.05f;  ///< the heading ray must pass this far inside the posts
};

/// True when the ball is in the mouth and the robot's heading ray from `pos_m` crosses the mouth of the goal at
/// x = attack_sign * goal_line_x_m (|y| < goal_half_width_m - margin) within max_distance_m.
bool should_kick(bool ball_in_mouth, const Vec2f& pos_m, float heading_rad, int attack_sign, float goal_line_x_m,
                 float goal_half_width_m, const KickConfig& config = {});

/// Dribbler duty: on (1) while the ball is in the mouth (seed), else off.
inline float dribbler_duty(bool ball_in_mouth) {
  return ball_in_mouth ? 1.0f : 0.0f;
}

}  // namespace kickscope::firmware::rcj
