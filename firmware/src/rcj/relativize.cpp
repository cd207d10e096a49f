// Relative indices of motors and sonars by heading (see relativize.h).
#include "kickscope/firmware/rcj/relativize.h"

#include <cmath>

#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

namespace {

int wrap_index(int i, int n) {
  const int r = i % n;
  return r < 0 ? r + n : r;
}

}  // namespace

int zone_shift(float heading_rad, int n) {
  const float zone = 2.0f * control::kPiF / static_cast<float>(n);
  const float h = control::wrap_angle_f(heading_rad);
  return wrap_index(static_cast<int>(std::floor((h + 0.5f * zone) / zone)), n);
}

int relative_index(int real, float heading_rad, int n) {
  return wrap_index(real + zone_shift(heading_rad, n), n);
}

int real_index(int relative, float heading_rad, int n) {
  return wrap_index(relative - zone_shift(heading_rad, n), n);
}

int sonar_looking_at(float field_angle_rad, float heading_rad) {
  // The sonar whose zone (centred on it) contains the body angle field angle - heading.
  return zone_shift(field_angle_rad - heading_rad, kSonarCount);
}

float sonar_field_angle(int sonar, float heading_rad) {
  return control::wrap_angle_f(heading_rad + kSonarSpacingRad * static_cast<float>(sonar));
}

}  // namespace kickscope::firmware::rcj
