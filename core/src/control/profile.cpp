// Trapezoidal profiles and velocity ramps in closed form (see profile.h).
#include "kickscope/core/control/profile.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace kickscope::control {

TrapezoidProfile::TrapezoidProfile(float start_m, float end_m, const ProfileLimits& limits) {
  assert(limits.max_acc_mps2 > 0.0f && limits.max_vel_mps > 0.0f);
  start_m_ = start_m;
  dir_ = end_m >= start_m ? 1.0f : -1.0f;
  dist_m_ = std::abs(end_m - start_m);
  acc_mps2_ = limits.max_acc_mps2;
  const float a = limits.max_acc_mps2;
  const float v = limits.max_vel_mps;
  if (dist_m_ >= v * v / a) {
    v_peak_mps_ = v;
    t_acc_s_ = v / a;
    t_cruise_s_ = (dist_m_ - v * v / a) / v;
  } else {
    v_peak_mps_ = std::sqrt(a * dist_m_);
    t_acc_s_ = v_peak_mps_ / a;
    t_cruise_s_ = 0.0f;
  }
}

TrapezoidProfile TrapezoidProfile::with_duration(float start_m, float end_m, const ProfileLimits& limits,
                                                 float duration_s) {
  TrapezoidProfile p(start_m, end_m, limits);
  if (duration_s <= p.duration_s() || p.dist_m_ <= 0.0f) return p;
  // Rest-to-rest at acceleration a in time T with cruise v: d = v (T - v / a), the smaller root.
  const float a = limits.max_acc_mps2;
  const float disc = a * a * duration_s * duration_s - 4.0f * a * p.dist_m_;
  const float v = 0.5f * (a * duration_s - std::sqrt(std::max(0.0f, disc)));
  p.v_peak_mps_ = v;
  p.t_acc_s_ = v / a;
  p.t_cruise_s_ = std::max(0.0f, duration_s - 2.0f * p.t_acc_s_);
  return p;
}

ProfileSample TrapezoidProfile::sample(float t_s) const {
  const float a = acc_mps2_;
  const float t1 = t_acc_s_;
  const float t2 = t_acc_s_ + t_cruise_s_;
  const float t3 = t2 + t_acc_s_;
  float s = 0.0f, v = 0.0f, acc = 0.0f;
  if (t_s <= 0.0f) {
    s = 0.0f;
  } else if (t_s < t1) {
    s = 0.5f * a * t_s * t_s;
    v = a * t_s;
    acc = a;
  } else if (t_s < t2) {
    s = 0.5f * a * t1 * t1 + v_peak_mps_ * (t_s - t1);
    v = v_peak_mps_;
  } else if (t_s < t3) {
    const float tr = t3 - t_s;
    s = dist_m_ - 0.5f * a * tr * tr;
    v = a * tr;
    acc = -a;
  } else {
    s = dist_m_;
  }
  return {start_m_ + dir_ * s, dir_ * v, dir_ * acc};
}

VelocityRampProfile::VelocityRampProfile(float v0_mps, float v1_mps, const ProfileLimits& limits) {
  assert(limits.max_acc_mps2 > 0.0f && limits.max_vel_mps > 0.0f);
  v0_mps_ = v0_mps;
  v1_mps_ = std::clamp(v1_mps, -limits.max_vel_mps, limits.max_vel_mps);
  const float dv = v1_mps_ - v0_mps_;
  acc_mps2_ = dv >= 0.0f ? limits.max_acc_mps2 : -limits.max_acc_mps2;
  duration_s_ = std::abs(dv) / limits.max_acc_mps2;
}

ProfileSample VelocityRampProfile::sample(float t_s) const {
  if (t_s <= 0.0f) return {0.0f, v0_mps_, 0.0f};
  if (t_s < duration_s_) return {v0_mps_ * t_s + 0.5f * acc_mps2_ * t_s * t_s, v0_mps_ + acc_mps2_ * t_s, acc_mps2_};
  const float ramp_m = v0_mps_ * duration_s_ + 0.5f * acc_mps2_ * duration_s_ * duration_s_;
  return {ramp_m + v1_mps_ * (t_s - duration_s_), v1_mps_, 0.0f};
}

float VelocityRamp::update(float target_mps, float dt_s) {
  if (dt_s <= 0.0f) return v_mps_;
  const float target = std::clamp(target_mps, -limits_.max_vel_mps, limits_.max_vel_mps);
  const float max_dv = limits_.max_acc_mps2 * dt_s;
  v_mps_ += std::clamp(target - v_mps_, -max_dv, max_dv);
  return v_mps_;
}

Vec2f VelocityRamp2D::update(const Vec2f& target_mps, float dt_s) {
  if (dt_s <= 0.0f) return v_mps_;
  const Vec2f target = clamp_norm(target_mps, limits_.max_vel_mps);
  v_mps_ += clamp_norm(target - v_mps_, limits_.max_acc_mps2 * dt_s);
  return v_mps_;
}

TrapezoidProfile2D::TrapezoidProfile2D(const Vec2f& start_m, const Vec2f& end_m, const ProfileLimits& limits) {
  const TrapezoidProfile x(start_m.x(), end_m.x(), limits);
  const TrapezoidProfile y(start_m.y(), end_m.y(), limits);
  const float t = std::max(x.duration_s(), y.duration_s());
  x_ = TrapezoidProfile::with_duration(start_m.x(), end_m.x(), limits, t);
  y_ = TrapezoidProfile::with_duration(start_m.y(), end_m.y(), limits, t);
}

ProfileSample2D TrapezoidProfile2D::sample(float t_s) const {
  const ProfileSample x = x_.sample(t_s);
  const ProfileSample y = y_.sample(t_s);
  return {{x.pos_m, y.pos_m}, {x.vel_mps, y.vel_mps}, {x.acc_mps2, y.acc_mps2}};
}

}  // namespace kickscope::control
