// Unit conversions used at the importer boundary and angle helpers; everything inside kickscope is SI.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace kickscope {

inline constexpr double kPi = std::numbers::pi;
/// Degrees per radian (multiply radians by it, divide degrees by it).
inline constexpr double kDegPerRad = 180.0 / kPi;
/// A quiet NaN: "no value" in analysis series and stored rows.
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

constexpr double mm_to_m(double mm) {
  return mm * 1e-3;
}
constexpr double m_to_mm(double m) {
  return m * 1e3;
}
constexpr double us_to_s(double us) {
  return us * 1e-6;
}
constexpr double ns_to_s(double ns) {
  return ns * 1e-9;
}
constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

/// Seconds to integer microseconds, rounded to nearest (exact for Unix times with microsecond resolution).
inline int64_t s_to_us(double s) {
  return std::llround(s * 1e6);
}
inline int64_t s_to_ns(double s) {
  return std::llround(s * 1e9);
}

/// Wraps an angle to [-pi, pi).
inline double wrap_angle(double a_rad) {
  double r = std::fmod(a_rad + kPi, 2.0 * kPi);
  if (r < 0) r += 2.0 * kPi;
  return r - kPi;
}

/// Continues `prev_rad` to the value of `a_rad` modulo 2 pi that is nearest to it (orientation unwrapping).
inline double unwrap_angle(double prev_rad, double a_rad) {
  return prev_rad + wrap_angle(a_rad - prev_rad);
}

}  // namespace kickscope
