// Closed-form beacon and wall fixes of the thesis method (see beacon_localizer.h).
#include "kickscope/vision/beacon_localizer.h"

#include <cmath>
#include <numbers>

namespace kickscope::vision {

WallLine wall_line(const Vec2& on_wall_m, const Vec2& normal) {
  const Vec2 n = normal.normalized();
  return {n, n.dot(on_wall_m)};
}

WallReading wall_from_side_rangefinders(double r_front_m, double r_rear_m, double spacing_m, double offset_m) {
  const double angle = std::atan2(r_rear_m - r_front_m, spacing_m);
  // Each sensor ranges perpendicular to the robot's side; the wall's normal distance of the sensor line's
  // midpoint is the mean reading times cos(angle).
  return {(0.5 * (r_front_m + r_rear_m) + offset_m) * std::cos(angle), angle};
}

std::optional<Vec2> beacon_fix(const WallLine& wall, const Vec2& beacon_m, double distance_m, double heading_rad,
                               double bearing_rad) {
  const double psi = heading_rad + bearing_rad;
  const Vec2 u(std::cos(psi), std::sin(psi));
  const double nu = wall.normal.dot(u);
  if (nu <= 1e-9) return std::nullopt;
  return Vec2(beacon_m - (distance_m / nu) * u);
}

std::optional<Vec2> two_wall_fix(const WallLine& wall_a, double distance_a_m, const WallLine& wall_b,
                                 double distance_b_m) {
  // normal_a . p = offset_a - d_a, normal_b . p = offset_b - d_b (Cramer's rule).
  const Vec2& na = wall_a.normal;
  const Vec2& nb = wall_b.normal;
  const double det = na.x() * nb.y() - na.y() * nb.x();
  if (std::abs(det) < 1e-6) return std::nullopt;
  const double ra = wall_a.offset_m - distance_a_m, rb = wall_b.offset_m - distance_b_m;
  return Vec2((ra * nb.y() - na.y() * rb) / det, (na.x() * rb - ra * nb.x()) / det);
}

double heading_from_beacon(const Vec2& pos_m, const Vec2& beacon_m, double bearing_rad) {
  const Vec2 d = beacon_m - pos_m;
  return std::remainder(std::atan2(d.y(), d.x()) - bearing_rad, 2.0 * std::numbers::pi);
}

}  // namespace kickscope::vision
