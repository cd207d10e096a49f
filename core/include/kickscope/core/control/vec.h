// Float 2D vector and angle helpers for the allocation-free control code (MCU-style float maths).
#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Core>

namespace kickscope::control {

/// A 2D vector in metres (positions) or metres per second (velocities), float like on a microcontroller.
using Vec2f = Eigen::Vector2f;

inline constexpr float kPiF = std::numbers::pi_v<float>;

/// Wraps an angle to [-pi, pi).
inline float wrap_angle_f(float a_rad) {
  float r = std::fmod(a_rad + kPiF, 2.0f * kPiF);
  if (r < 0.0f) r += 2.0f * kPiF;
  return r - kPiF;
}

constexpr float deg_to_rad_f(float deg) {
  return deg * kPiF / 180.0f;
}

/// Rotates `v` by `angle_rad` counter-clockwise.
inline Vec2f rotate(const Vec2f& v, float angle_rad) {
  const float c = std::cos(angle_rad);
  const float s = std::sin(angle_rad);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

/// A vector given in the field (global) frame expressed in the frame of a robot facing `orientation_rad`.
inline Vec2f global_to_local(const Vec2f& v_global, float orientation_rad) {
  return rotate(v_global, -orientation_rad);
}
inline Vec2f local_to_global(const Vec2f& v_local, float orientation_rad) {
  return rotate(v_local, orientation_rad);
}

/// Scales `v` down to length `max_norm` if it is longer (direction kept).
inline Vec2f clamp_norm(const Vec2f& v, float max_norm) {
  const float n = v.norm();
  if (n > max_norm && n > 0.0f) return v * (max_norm / n);
  return v;
}

}  // namespace kickscope::control
