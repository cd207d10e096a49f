// The thesis's beacon method (vision/beacon_localizer.h): exact on noise-free inputs.
#include "kickscope/vision/beacon_localizer.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "kickscope/core/units.h"

namespace kickscope::vision {
namespace {

/// Noise-free readings of a robot at `pos` with heading `heading` against `wall` and `beacon`.
struct Readings {
  double distance_m, bearing_rad;
};
Readings read(const WallLine& wall, const Vec2& beacon, const Vec2& pos, double heading) {
  const Vec2 d = beacon - pos;
  return {wall.offset_m - wall.normal.dot(pos), std::remainder(std::atan2(d.y(), d.x()) - heading, 2.0 * kPi)};
}

TEST(beacon_localizer_test, thesis_eq_3_1_robot_perpendicular_to_the_wall) {
  // Thesis set-up: beacon at the origin on a wall along y, robot facing the wall at x = -0.6 m, y = 0.4 m: the
  // camera sees the beacon at phi1 with tan(phi1) = -0.4 / 0.6 and y = x tan(phi1).
  const WallLine wall = wall_line(Vec2(0.0, 0.0), Vec2(1.0, 0.0));
  const double phi1 = std::atan2(-0.4, 0.6);
  const auto p = beacon_fix(wall, Vec2(0.0, 0.0), 0.6, 0.0, phi1);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->x(), -0.6, 1e-12);
  EXPECT_NEAR(p->y(), 0.4, 1e-12);
}

TEST(beacon_localizer_test, exact_for_any_heading_on_the_division_b_end_wall) {
  const FieldGeometry f = ssl_2024::division_b();
  const double x_wall = f.wall_area().max_m.x();
  const WallLine wall = wall_line(Vec2(x_wall, 0.0), Vec2(1.0, 0.0));
  const Vec2 beacon(x_wall, 1.5);
  for (const Vec2& pos : {Vec2(0.0, 0.0), Vec2(3.0, -2.5), Vec2(-4.0, 3.0)}) {
    for (double heading : {-1.0, 0.0, 0.7, 2.0}) {
      const Readings r = read(wall, beacon, pos, heading);
      const auto p = beacon_fix(wall, beacon, r.distance_m, heading, r.bearing_rad);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR((*p - pos).norm(), 0.0, 1e-9) << pos.transpose() << " heading " << heading;
    }
  }
}

TEST(beacon_localizer_test, no_fix_when_the_beacon_ray_runs_away_from_the_wall) {
  const WallLine wall = wall_line(Vec2(1.0, 0.0), Vec2(1.0, 0.0));
  EXPECT_FALSE(beacon_fix(wall, Vec2(1.0, 0.0), 0.5, kPi, 0.0).has_value());
  EXPECT_FALSE(beacon_fix(wall, Vec2(1.0, 0.0), 0.5, 0.5 * kPi, 0.0).has_value());
}

TEST(beacon_localizer_test, two_walls_and_beacon_heading) {
  const FieldGeometry f = rcj_2024::soccer_field();
  const Rect w = f.wall_area();
  const WallLine side = wall_line(Vec2(0.0, w.max_m.y()), Vec2(0.0, 1.0));
  const WallLine end = wall_line(Vec2(w.min_m.x(), 0.0), Vec2(-1.0, 0.0));
  const Vec2 pos(-0.7, 0.3);
  const auto p = two_wall_fix(side, w.max_m.y() - pos.y(), end, pos.x() - w.min_m.x());
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR((*p - pos).norm(), 0.0, 1e-12);
  EXPECT_FALSE(two_wall_fix(side, 0.5, wall_line(Vec2(0.0, w.min_m.y()), Vec2(0.0, -1.0)), 0.5).has_value());
  const Vec2 beacon(0.0, w.max_m.y());
  const double heading = 0.4;
  const Readings r = read(side, beacon, pos, heading);
  EXPECT_NEAR(heading_from_beacon(*p, beacon, r.bearing_rad), heading, 1e-12);
}

TEST(beacon_localizer_test, side_rangefinders_give_distance_and_angle) {
  // Parallel to the wall: both read 0.3 m, sensor line 0.07 m from the centre.
  WallReading r = wall_from_side_rangefinders(0.3, 0.3, 0.1, 0.07);
  EXPECT_NEAR(r.distance_m, 0.37, 1e-12);
  EXPECT_NEAR(r.angle_rad, 0.0, 1e-12);
  // Turned by a towards the wall: perpendicular rays 0.1 m apart read d/cos(a) -+ 0.05 tan(a) at the two sensors.
  const double a = 0.2, d = 0.4;
  const double front = d / std::cos(a) - 0.05 * std::tan(a), rear = d / std::cos(a) + 0.05 * std::tan(a);
  r = wall_from_side_rangefinders(front, rear, 0.1, 0.0);
  EXPECT_NEAR(r.angle_rad, a, 1e-12);
  EXPECT_NEAR(r.distance_m, d, 1e-12);
}

}  // namespace
}  // namespace kickscope::vision
