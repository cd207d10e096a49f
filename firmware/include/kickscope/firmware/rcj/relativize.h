// "Relativization" of motors and sonars (docs/sources.md): which real component plays a fixed field role
// ("the sonar that looks field-forward", "the front-right motor") at the current compass heading.
//
// Seed: i_r = i - [(theta_cmp + theta_i / n' - theta_i0) / theta_i], with theta_i = 360 / n the zone arc and
// theta_i0 the arc from the robot's front to the first component (the fraction is garbled by extraction). Our
// reading: the components are n evenly spaced parts whose zones of theta_i are centred on them, so the zone
// shift is the heading rounded to whole zones, k = floor((theta_cmp + theta_i / 2) / theta_i); theta_i0 cancels
// because the role slots and the components share the same offset. Real indices here run counter-clockwise
// like the heading (robot_io.h), so relative = real + k and real = relative - k (mod n); the seed's minus sign
// belongs to its clockwise numbering.
#pragma once

namespace kickscope::firmware::rcj {

/// Whole zones of 2 pi / n the heading `heading_rad` (CCW) has turned the robot, rounded to the nearest.
int zone_shift(float heading_rad, int n);

/// The relative (field-role) index of real component `real` at `heading_rad`, in [0, n).
int relative_index(int real, float heading_rad, int n);

/// The real component that plays relative index `relative` at `heading_rad`, in [0, n).
int real_index(int relative, float heading_rad, int n);

/// The real sonar whose axis is nearest to field direction `field_angle_rad` (CCW from the field +x axis).
int sonar_looking_at(float field_angle_rad, float heading_rad);

/// Field direction of real sonar `sonar`'s axis at `heading_rad`, wrapped to [-pi, pi).
float sonar_field_angle(int sonar, float heading_rad);

/// The sonars that look field-forward (+x), field-left (+y), field-back (-x) and field-right (-y).
inline int sonar_field_forward(float heading_rad) {
  return sonar_looking_at(0.0f, heading_rad);
}
inline int sonar_field_left(float heading_rad) {
  return sonar_looking_at(1.5707963f, heading_rad);
}
inline int sonar_field_back(float heading_rad) {
  return sonar_looking_at(3.1415927f, heading_rad);
}
inline int sonar_field_right(float heading_rad) {
  return sonar_looking_at(-1.5707963f, heading_rad);
}

/// Relative motor roles (n = 4, zones of 90 degrees centred on the motors at 45 + 90 i degrees).
enum class MotorRole : int { kFrontLeft = 0, kRearLeft = 1, kRearRight = 2, kFrontRight = 3 };

/// The real motor that plays `role` at `heading_rad` (the field's "front" is the attack direction +x).
inline int motor_for_role(MotorRole role, float heading_rad) {
  return real_index(static_cast<int>(role), heading_rad, 4);
}

}  // namespace kickscope::firmware::rcj
