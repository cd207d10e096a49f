// Trapezoidal motion profiles: rest-to-rest 1D position moves (with the triangular case), velocity ramps at
// bounded acceleration, and a 2D move whose axes start and finish together.
//
// Limits after the KIKS 2024 team description paper section 3.1 (docs/sources.md): e.g. 2 m/s^2, 2 m/s.
// Closed form (distance d, acceleration a, velocity v): trapezoid if d >= v^2 / a with duration d / v + v / a,
// otherwise a triangle with peak sqrt(a d) and duration 2 sqrt(d / a).
#pragma once

#include "kickscope/core/control/vec.h"

namespace kickscope::control {

struct ProfileLimits {
  float max_acc_mps2 = 2.0f;
  float max_vel_mps = 2.0f;
};

struct ProfileSample {
  float pos_m = 0.0f;
  float vel_mps = 0.0f;
  float acc_mps2 = 0.0f;
};

/// Rest-to-rest move from `start_m` to `end_m`. Limits must be positive (asserted).
class TrapezoidProfile {
 public:
  TrapezoidProfile() = default;
  TrapezoidProfile(float start_m, float end_m, const ProfileLimits& limits);
  /// The same move stretched to last `duration_s` (>= the minimum duration; shorter is raised to it) by
  /// lowering the cruise velocity at the same acceleration.
  static TrapezoidProfile with_duration(float start_m, float end_m, const ProfileLimits& limits, float duration_s);

  /// State at `t_s` after the start; before 0 the start, after duration_s() the end at rest.
  ProfileSample sample(float t_s) const;
  float duration_s() const { return 2.0f * t_acc_s_ + t_cruise_s_; }
  float peak_vel_mps() const { return v_peak_mps_; }
  float accel_time_s() const { return t_acc_s_; }
  bool triangular() const { return t_cruise_s_ <= 0.0f; }

 private:
  float start_m_ = 0.0f;
  float dir_ = 1.0f;     ///< sign of the move
  float dist_m_ = 0.0f;  ///< |end - start|
  float acc_mps2_ = 1.0f;
  float v_peak_mps_ = 0.0f;
  float t_acc_s_ = 0.0f;
  float t_cruise_s_ = 0.0f;
};

/// Velocity change from `v0` to `v1` (clamped to +-max_vel) at max_acc: sampled in closed form.
class VelocityRampProfile {
 public:
  VelocityRampProfile() = default;
  VelocityRampProfile(float v0_mps, float v1_mps, const ProfileLimits& limits);
  /// Velocity in vel_mps, displacement since t = 0 in pos_m.
  ProfileSample sample(float t_s) const;
  float duration_s() const { return duration_s_; }

 private:
  float v0_mps_ = 0.0f;
  float v1_mps_ = 0.0f;
  float acc_mps2_ = 0.0f;  ///< signed
  float duration_s_ = 0.0f;
};

/// Stateful ramp for control loops: each update moves the output towards the (clamped) target by at most
/// max_acc * dt.
class VelocityRamp {
 public:
  VelocityRamp() = default;
  explicit VelocityRamp(const ProfileLimits& limits) : limits_(limits) {}
  float update(float target_mps, float dt_s);
  void reset(float v_mps) { v_mps_ = v_mps; }
  float value() const { return v_mps_; }
  void set_limits(const ProfileLimits& limits) { limits_ = limits; }

 private:
  ProfileLimits limits_;
  float v_mps_ = 0.0f;
};

/// 2D stateful ramp: limits the norm of the velocity change per step and the norm of the velocity.
class VelocityRamp2D {
 public:
  VelocityRamp2D() = default;
  explicit VelocityRamp2D(const ProfileLimits& limits) : limits_(limits) {}
  Vec2f update(const Vec2f& target_mps, float dt_s);
  void reset(const Vec2f& v_mps) { v_mps_ = v_mps; }
  const Vec2f& value() const { return v_mps_; }
  void set_limits(const ProfileLimits& limits) { limits_ = limits; }

 private:
  ProfileLimits limits_;
  Vec2f v_mps_ = Vec2f::Zero();
};

struct ProfileSample2D {
  Vec2f pos_m = Vec2f::Zero();
  Vec2f vel_mps = Vec2f::Zero();
  Vec2f acc_mps2 = Vec2f::Zero();
};

/// Rest-to-rest 2D move with the same limits on each axis: the axis with the longer minimum duration is planned
/// at the limits, the other one takes the same time (with_duration), so both start and finish together.
class TrapezoidProfile2D {
 public:
  TrapezoidProfile2D() = default;
  TrapezoidProfile2D(const Vec2f& start_m, const Vec2f& end_m, const ProfileLimits& limits);
  ProfileSample2D sample(float t_s) const;
  float duration_s() const { return x_.duration_s() > y_.duration_s() ? x_.duration_s() : y_.duration_s(); }
  const TrapezoidProfile& x() const { return x_; }
  const TrapezoidProfile& y() const { return y_; }

 private:
  TrapezoidProfile x_;
  TrapezoidProfile y_;
};

}  // namespace kickscope::control
