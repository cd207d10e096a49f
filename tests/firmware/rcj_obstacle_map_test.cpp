// Tests of the bit-packed obstacle map: bit layout, setting from unexplained echoes, clearing along the cone.
#include <array>

#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/obstacle_map.h"

namespace kickscope::firmware::rcj {
namespace {

TEST(rcj_obstacle_map_test, bit_matrix_is_182_by_243_in_5589_bytes) {
  EXPECT_EQ(BitMatrix::kBytes, 5589u);
  EXPECT_EQ(sizeof(BitMatrix), 5589u);
  BitMatrix m;
  EXPECT_EQ(m.count(), 0);
  m.write(0, 0, true);
  m.write(7, 0, true);
  m.write(181, 242, true);
  m.write(181, 242, true);  // idempotent
  EXPECT_TRUE(m.read(0, 0));
  EXPECT_FALSE(m.read(1, 0));
  EXPECT_TRUE(m.read(7, 0));
  EXPECT_FALSE(m.read(8, 0));
  EXPECT_TRUE(m.read(181, 242));
  EXPECT_EQ(m.count(), 3);
  m.write(7, 0, false);
  m.write(7, 0, false);
  EXPECT_FALSE(m.read(7, 0));
  EXPECT_TRUE(m.read(0, 0));
  EXPECT_EQ(m.count(), 2);
  // Out of range: reads false, writes ignored.
  m.write(182, 0, true);
  m.write(-1, 3, true);
  m.write(0, 243, true);
  EXPECT_FALSE(m.read(182, 0));
  EXPECT_EQ(m.count(), 2);
  m.clear();
  EXPECT_EQ(m.count(), 0);
}

TEST(rcj_obstacle_map_test, field_cells_are_square_centimetres) {
  ObstacleMap map;
  map.set(Vec2f(0.0f, 0.0f), true);
  EXPECT_TRUE(map.occupied(Vec2f(0.004f, 0.004f)));  // same cell
  EXPECT_FALSE(map.occupied(Vec2f(0.012f, 0.0f)));   // next cell along x
  EXPECT_FALSE(map.occupied(Vec2f(0.0f, -0.002f)));  // y = 0 is the lower edge of its cell
  map.set(Vec2f(1.214f, 0.909f), true);              // the last cell inside the walls
  map.set(Vec2f(1.3f, 0.0f), true);                  // outside: ignored
  EXPECT_TRUE(map.bits().read(181, 242));
  EXPECT_EQ(map.count(), 2);
}

TEST(rcj_obstacle_map_test, an_unexplained_echo_marks_its_arc_and_clears_before_it) {
  ObstacleMap map;
  map.set(Vec2f(0.25f, 0.0f), true);  // an old obstacle between the sensor and the new echo
  // Sensor at the centre looking +x, an echo at 0.5 m: a robot, far from every wall.
  map.update_from_sonar(Vec2f(0.0f, 0.0f), 0.0f, 0.2617994f, 0.5f);
  EXPECT_FALSE(map.occupied(Vec2f(0.25f, 0.0f)));
  EXPECT_TRUE(map.occupied(Vec2f(0.5f, 0.0f)));
  // The arc spans +-7.5 degrees: y up to 0.5 sin(7.5 deg) = 0.065 m.
  EXPECT_TRUE(map.any_within(Vec2f(0.496f, 0.06f), 0.012f));
  EXPECT_FALSE(map.any_within(Vec2f(0.5f, 0.10f), 0.02f));
  const int marked = map.count();
  EXPECT_GE(marked, 12);
  EXPECT_LE(marked, 16);
  // The obstacle left: the echo now comes from 1.0 m and the old arc is cleared.
  map.update_from_sonar(Vec2f(0.0f, 0.0f), 0.0f, 0.2617994f, 1.0f);
  EXPECT_FALSE(map.any_within(Vec2f(0.5f, 0.0f), 0.08f));
  EXPECT_TRUE(map.occupied(Vec2f(1.0f, 0.0f)));
}

TEST(rcj_obstacle_map_test, wall_echoes_are_not_obstacles_and_no_echo_clears) {
  ObstacleMap map;
  // Sensor at (1.0, 0.5) looking +x: the end wall 0.215 m away explains the echo.
  map.update_from_sonar(Vec2f(1.0f, 0.5f), 0.0f, 0.2617994f, 0.215f);
  // Sensor at (0, 0.7) looking +y: the side wall at 0.21 m.
  map.update_from_sonar(Vec2f(0.0f, 0.7f), 1.5707963f, 0.2617994f, 0.21f);
  // In front of the goal the back wall is 1.169 - 0.8 = 0.369 m away.
  map.update_from_sonar(Vec2f(0.8f, 0.0f), 0.0f, 0.2617994f, 0.369f);
  EXPECT_EQ(map.count(), 0);
  // A wall seen at an angle: sensor at (0, -0.3) looking at 60 degrees, the side wall 1.21 m away, its normal 30
  // degrees off the axis; the echo comes along the cone's edge nearest the normal (22.5 degrees off it), range
  // 1.21 / cos(22.5 deg) = 1.3097 m. The rest of that arc lies in front of the wall but is no obstacle.
  map.update_from_sonar(Vec2f(0.0f, -0.3f), 1.0471976f, 0.2617994f, 1.3097f);
  // A goal post echo: sensor at (0.8, 0.35) looking at -15 degrees, the post (1.095, 0.30) 5.4 degrees off the
  // axis at 0.299 m.
  map.update_from_sonar(Vec2f(0.8f, 0.35f), -0.2617994f, 0.2617994f, 0.299f);
  EXPECT_EQ(map.count(), 0);
  EXPECT_NEAR(expected_cone_range(FieldModel{}, Vec2f(0.0f, -0.3f), 1.0471976f, 0.2617994f), 1.3097f, 1e-3f);
  map.set(Vec2f(-0.5f, 0.0f), true);
  map.update_from_sonar(Vec2f(0.0f, 0.0f), 3.1415927f, 0.2617994f, 0.0f);  // no echo: cleared to 1.5 m
  EXPECT_EQ(map.count(), 0);
}

TEST(rcj_obstacle_map_test, collect_returns_nearest_points_first) {
  ObstacleMap map;
  // Cell centres lie on whole centimetres in x (x = 0 is the middle of a row) and on half ones in y.
  map.set(Vec2f(0.30f, 0.005f), true);
  map.set(Vec2f(0.10f, 0.005f), true);
  map.set(Vec2f(0.80f, 0.005f), true);
  std::array<Vec2f, 4> pts{};
  const size_t n = map.collect(Vec2f(0.0f, 0.0f), 0.5f, 1, pts);
  ASSERT_EQ(n, 2u);
  EXPECT_NEAR(pts[0].x(), 0.10f, 1e-4f);
  EXPECT_NEAR(pts[0].y(), 0.005f, 1e-4f);
  EXPECT_NEAR(pts[1].x(), 0.30f, 1e-4f);
  std::array<Vec2f, 1> one{};
  EXPECT_EQ(map.collect(Vec2f(0.0f, 0.0f), 1.0f, 1, one), 1u);
  EXPECT_NEAR(one[0].x(), 0.10f, 1e-4f);
  EXPECT_TRUE(map.any_within(Vec2f(0.8f, 0.0f), 0.01f));
  EXPECT_FALSE(map.any_within(Vec2f(0.6f, 0.0f), 0.15f));
}

}  // namespace
}  // namespace kickscope::firmware::rcj
