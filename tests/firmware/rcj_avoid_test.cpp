// Tests of the circle-propagation obstacle avoidance: free way, the shorter side, a wall of points, blocked.
#include <algorithm>
#include <array>
#include <vector>

#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/avoid.h"

namespace kickscope::firmware::rcj {
namespace {

/// Points on the outline of a robot of radius 0.09 m at `c` (what the sonar map holds of it).
std::vector<Vec2f> robot_outline(const Vec2f& c) {
  std::vector<Vec2f> pts;
  for (int k = 0; k < 16; ++k) {
    const float a = 0.3926991f * static_cast<float>(k);
    pts.emplace_back(c + 0.09f * Vec2f(std::cos(a), std::sin(a)));
  }
  return pts;
}

void expect_clear(const CircleTrajectory& t, const std::vector<Vec2f>& obstacles, float clearance) {
  for (int i = 0; i < t.count; ++i) {
    for (const Vec2f& o : obstacles) EXPECT_GE((t.centre[static_cast<size_t>(i)] - o).norm(), clearance - 1e-5f);
  }
}

TEST(rcj_avoid_test, a_free_way_goes_straight) {
  const std::vector<Vec2f> obstacles = robot_outline(Vec2f(0.5f, 0.5f));
  const AvoidResult r =
      avoid_obstacles_circles(Vec2f(0.0f, 0.0f), Vec2f(1.0f, 0.0f), obstacles, AvoidConfig{}, nullptr);
  EXPECT_EQ(r.side, AvoidSide::kStraight);
  EXPECT_FLOAT_EQ(r.next_m.x(), 1.0f);
}

TEST(rcj_avoid_test, a_robot_slightly_left_of_the_way_is_passed_on_the_right) {
  const std::vector<Vec2f> obstacles = robot_outline(Vec2f(0.5f, 0.04f));
  const AvoidConfig config;
  const AvoidResult r = avoid_obstacles_circles(Vec2f(0.0f, 0.0f), Vec2f(1.0f, 0.0f), obstacles, config, nullptr);
  EXPECT_EQ(r.side, AvoidSide::kRight);
  EXPECT_TRUE(r.trajectory.reached);
  expect_clear(r.trajectory, obstacles, config.clearance_m);
  EXPECT_LT(r.next_m.y(), 0.01f);
  // Both sides reach the target here; the right one needs fewer circles.
  const CircleTrajectory left =
      propagate_circles(Vec2f(0.0f, 0.0f), Vec2f(1.0f, 0.0f), obstacles, AvoidSide::kLeft, config, nullptr);
  EXPECT_TRUE(left.reached);
  EXPECT_GT(left.count, r.trajectory.count);
  expect_clear(left, obstacles, config.clearance_m);
  for (int i = 0; i < left.count - 1; ++i) {
    if (left.centre[static_cast<size_t>(i)].x() > 0.4f && left.centre[static_cast<size_t>(i)].x() < 0.6f) {
      EXPECT_GT(left.centre[static_cast<size_t>(i)].y(), 0.1f);
    }
  }
}

TEST(rcj_avoid_test, a_long_wall_of_points_on_the_right_sends_it_left) {
  // Points from y = -0.9 up to y = +0.1 at x = 0.5: round the right end is blocked by the side wall.
  std::vector<Vec2f> obstacles;
  for (int k = 0; k <= 50; ++k) obstacles.emplace_back(0.5f, -0.9f + 0.02f * static_cast<float>(k));
  const FieldModel field;
  const AvoidConfig config;
  const AvoidResult r = avoid_obstacles_circles(Vec2f(0.0f, 0.0f), Vec2f(0.9f, -0.2f), obstacles, config, &field);
  EXPECT_EQ(r.side, AvoidSide::kLeft);
  EXPECT_TRUE(r.trajectory.reached);
  expect_clear(r.trajectory, obstacles, config.clearance_m);
  const CircleTrajectory right =
      propagate_circles(Vec2f(0.0f, 0.0f), Vec2f(0.9f, -0.2f), obstacles, AvoidSide::kRight, config, &field);
  EXPECT_FALSE(right.reached);
  for (int i = 0; i < r.trajectory.count; ++i) {
    EXPECT_TRUE(inside_field(field, r.trajectory.centre[static_cast<size_t>(i)], config.wall_margin_m));
  }
}

TEST(rcj_avoid_test, the_side_taken_last_time_is_kept_unless_clearly_worse) {
  const std::vector<Vec2f> obstacles = robot_outline(Vec2f(0.5f, 0.02f));
  const AvoidConfig config;  // switch margin 0.15 m
  const Vec2f start(0.0f, 0.0f);
  const Vec2f target(1.0f, 0.0f);
  EXPECT_EQ(avoid_obstacles_circles(start, target, obstacles, config, nullptr).side, AvoidSide::kRight);
  // Both sides reach the target: having gone left last tick, it stays left.
  const AvoidResult r = avoid_obstacles_circles(start, target, obstacles, config, nullptr, AvoidSide::kLeft);
  EXPECT_EQ(r.side, AvoidSide::kLeft);
  float highest = 0.0f;
  for (int i = 0; i < r.trajectory.count; ++i)
    highest = std::max(highest, r.trajectory.centre[static_cast<size_t>(i)].y());
  EXPECT_GT(highest, 0.15f);  // passes above the robot
  // But not into a dead end: with the side wall of points the left is the only way and wins.
  std::vector<Vec2f> wall;
  for (int k = 0; k <= 50; ++k) wall.emplace_back(0.5f, -0.9f + 0.02f * static_cast<float>(k));
  const FieldModel field;
  EXPECT_EQ(avoid_obstacles_circles(start, Vec2f(0.9f, -0.2f), wall, config, &field, AvoidSide::kRight).side,
            AvoidSide::kLeft);
}

TEST(rcj_avoid_test, point_clear_checks_the_clearance) {
  const std::vector<Vec2f> obstacles = robot_outline(Vec2f(0.5f, 0.0f));
  EXPECT_FALSE(point_clear(Vec2f(0.5f, 0.0f), obstacles, 0.15f));
  EXPECT_FALSE(point_clear(Vec2f(0.5f, 0.2f), obstacles, 0.15f));  // 0.11 m from the outline's top
  EXPECT_TRUE(point_clear(Vec2f(0.5f, 0.25f), obstacles, 0.15f));
}

TEST(rcj_avoid_test, surrounded_robot_is_blocked) {
  std::vector<Vec2f> obstacles;
  for (int k = 0; k < 36; ++k) {
    const float a = 0.1745329f * static_cast<float>(k);
    obstacles.emplace_back(0.2f * std::cos(a), 0.2f * std::sin(a));
  }
  const CircleTrajectory t =
      propagate_circles(Vec2f(0.0f, 0.0f), Vec2f(1.0f, 0.0f), obstacles, AvoidSide::kLeft, AvoidConfig{}, nullptr);
  EXPECT_TRUE(t.blocked);
  EXPECT_EQ(t.count, 0);
  const AvoidResult r =
      avoid_obstacles_circles(Vec2f(0.0f, 0.0f), Vec2f(1.0f, 0.0f), obstacles, AvoidConfig{}, nullptr);
  EXPECT_FLOAT_EQ(r.next_m.x(), 0.0f);  // stays where it is
}

}  // namespace
}  // namespace kickscope::firmware::rcj
