// Wall map of the SSL and RoboCupJunior fields and ray casting against it (vision/wall_map.h).
#include "kickscope/vision/wall_map.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace kickscope::vision {
namespace {

TEST(wall_map_test, division_b_walls_and_goals) {
  const FieldGeometry f = ssl_2024::division_b();
  const WallMap map = make_wall_map(f);
  EXPECT_EQ(map.segments.size(), 10u);  // 4 boundary walls + 3 per goal
  // From the centre: +x hits the goal's back wall at 4.5 + 0.18 m, +y the side wall at 3.0 + 0.7 m.
  EXPECT_NEAR(cast_ray(map, Vec2(0.0, 0.0), 0.0, 20.0), 4.68, 1e-9);
  EXPECT_NEAR(cast_ray(map, Vec2(0.0, 0.0), 0.5 * std::numbers::pi, 20.0), 3.7, 1e-9);
  // Beside the goal (y = 1 m) the ray along +x reaches the end wall at 4.5 + 0.7 m.
  EXPECT_NEAR(cast_ray(map, Vec2(0.0, 1.0), 0.0, 20.0), 5.2, 1e-9);
  // Diagonal to the corner (5.2, 3.7) from the centre.
  EXPECT_NEAR(cast_ray(map, Vec2(0.0, 0.0), std::atan2(3.7, 5.2), 20.0), std::hypot(5.2, 3.7), 1e-9);
  // Out of range: no return.
  EXPECT_EQ(cast_ray(map, Vec2(0.0, 0.0), 0.5 * std::numbers::pi, 3.0), 0.0);
}

TEST(wall_map_test, robocup_junior_walls) {
  const WallMap map = make_wall_map(rcj_2024::soccer_field());
  EXPECT_NEAR(cast_ray(map, Vec2(0.0, 0.0), -0.5 * std::numbers::pi, 5.0), 0.91, 1e-9);
  EXPECT_NEAR(cast_ray(map, Vec2(0.0, 0.0), std::numbers::pi, 5.0), 1.095 + 0.074, 1e-9);
  EXPECT_NEAR(distance_to_walls(map, Vec2(0.0, 0.5)), 0.41, 1e-9);
  // Next to a goal post the nearest wall is the goal's side wall.
  EXPECT_NEAR(distance_to_walls(map, Vec2(1.0, 0.35)), std::hypot(0.095, 0.05), 1e-9);
}

TEST(wall_map_test, distance_grid_agrees_with_exact_distance) {
  const WallMap map = make_wall_map(rcj_2024::soccer_field());
  const DistanceGrid grid(map, 0.01);
  for (const Vec2& p : {Vec2(0.0, 0.0), Vec2(0.5, -0.3), Vec2(-1.1, 0.85), Vec2(1.15, 0.0)}) {
    EXPECT_NEAR(grid.at(p), distance_to_walls(map, p), 0.01) << p.transpose();
  }
  EXPECT_EQ(grid.at(Vec2(5.0, 0.0)), DistanceGrid::kOutsideM);
}

}  // namespace
}  // namespace kickscope::vision
