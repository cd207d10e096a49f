// Tests of the waypoint stack (arrival within 7 cm) and the path to the ball around its circle.
#include <cmath>

#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/waypoints.h"

namespace kickscope::firmware::rcj {
namespace {

TEST(rcj_waypoints_test, top_is_the_last_pushed_and_arrival_pops_within_7_cm) {
  WaypointStack s;
  EXPECT_FLOAT_EQ(s.tolerance(), 0.07f);
  EXPECT_TRUE(s.empty());
  ASSERT_TRUE(s.push(Vec2f(1.0f, 0.0f)));
  ASSERT_TRUE(s.push(Vec2f(0.5f, 0.0f)));
  EXPECT_EQ(s.size(), 2);
  EXPECT_FLOAT_EQ(s.top().x(), 0.5f);
  EXPECT_NEAR(s.direction_from(Vec2f(0.5f, -0.5f)), 1.5707963f, 1e-6f);
  EXPECT_TRUE(s.advance(Vec2f(0.42f, 0.0f)));  // 8 cm away: not there yet
  EXPECT_EQ(s.size(), 2);
  EXPECT_TRUE(s.advance(Vec2f(0.44f, 0.0f)));  // 6 cm: reached, next is (1, 0)
  EXPECT_EQ(s.size(), 1);
  EXPECT_FLOAT_EQ(s.top().x(), 1.0f);
  EXPECT_FALSE(s.advance(Vec2f(0.95f, 0.02f)));
  EXPECT_TRUE(s.empty());
}

TEST(rcj_waypoints_test, advance_pops_every_point_already_reached) {
  WaypointStack s;
  s.push(Vec2f(0.5f, 0.0f));
  s.push(Vec2f(0.03f, 0.0f));
  s.push(Vec2f(0.0f, 0.02f));
  EXPECT_TRUE(s.advance(Vec2f(0.0f, 0.0f)));
  EXPECT_EQ(s.size(), 1);
}

TEST(rcj_waypoints_test, capacity_is_fixed) {
  WaypointStack s;
  for (int i = 0; i < kMaxWaypoints; ++i) ASSERT_TRUE(s.push(Vec2f(0.0f, 0.0f)));
  EXPECT_FALSE(s.push(Vec2f(1.0f, 1.0f)));
  EXPECT_EQ(s.size(), kMaxWaypoints);
}

TEST(rcj_waypoints_test, robot_behind_the_ball_goes_straight) {
  WaypointStack s;
  BallPathConfig c;  // r = 0.20, line points every 0.15 m
  const int n = plan_ball_path(Vec2f(-0.8f, 0.0f), Vec2f(0.0f, 0.0f), Vec2f(1.095f, 0.0f), c, &s);
  ASSERT_GT(n, 2);
  // Bottom: push-through point; then behind the ball; every other point on the line y = 0 in between.
  EXPECT_NEAR(s.at(0).x(), 0.15f, 1e-5f);
  EXPECT_NEAR(s.at(1).x(), -0.20f, 1e-5f);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(s.at(i).y(), 0.0f, 1e-5f);
  for (int i = 2; i < n; ++i) EXPECT_LT(s.at(i).x(), s.at(i - 1).x());  // nearer the robot towards the top
  EXPECT_NEAR(s.top().x(), -0.65f, 1e-5f);
}

TEST(rcj_waypoints_test, robot_in_front_of_the_ball_goes_round_the_circle) {
  WaypointStack s;
  BallPathConfig c;
  const Vec2f ball(0.0f, 0.0f);
  const Vec2f robot(0.6f, 0.3f);  // between the ball and the goal at +x, a little to the left
  const int n = plan_ball_path(robot, ball, Vec2f(1.095f, 0.0f), c, &s);
  ASSERT_GT(n, 4);
  EXPECT_NEAR(s.at(1).x(), -0.20f, 1e-5f);
  EXPECT_NEAR(s.at(1).y(), 0.0f, 1e-5f);
  // Nothing before the push-through comes closer to the ball than the circle, and the way round is the left
  // (+y) side where the robot already is.
  for (int i = 1; i < n; ++i) {
    EXPECT_GE((s.at(i) - ball).norm(), c.circle_radius_m - 1e-4f) << i;
    EXPECT_GE(s.at(i).y(), -1e-4f) << i;
  }
  // The straight part ends on the tangent: there the radius is perpendicular to the way from the robot.
  int tangent = -1;
  for (int i = n - 1; i >= 1; --i) {
    if (std::abs((s.at(i) - ball).norm() - c.circle_radius_m) < 1e-4f) {
      tangent = i;
      break;
    }
  }
  ASSERT_GE(tangent, 2);
  const Vec2f t = s.at(tangent);
  EXPECT_NEAR((t - ball).dot(robot - t), 0.0f, 1e-4f);
  // Arc points 20 degrees apart.
  const Vec2f a = s.at(tangent - 1) - ball;
  const Vec2f b = t - ball;
  EXPECT_NEAR(std::acos(a.dot(b) / (a.norm() * b.norm())), c.arc_step_rad, 1e-3f);
}

TEST(rcj_waypoints_test, mirrored_robot_goes_round_the_other_side) {
  WaypointStack s;
  const int n = plan_ball_path(Vec2f(0.6f, -0.3f), Vec2f(0.0f, 0.0f), Vec2f(1.095f, 0.0f), BallPathConfig{}, &s);
  ASSERT_GT(n, 4);
  for (int i = 1; i < n; ++i) EXPECT_LE(s.at(i).y(), 1e-4f) << i;
}

TEST(rcj_waypoints_test, robot_inside_the_circle_moves_out_along_it) {
  WaypointStack s;
  BallPathConfig c;
  const int n = plan_ball_path(Vec2f(0.1f, 0.05f), Vec2f(0.0f, 0.0f), Vec2f(1.095f, 0.0f), c, &s);
  ASSERT_GE(n, 3);
  for (int i = 1; i < n; ++i) EXPECT_NEAR((s.at(i) - Vec2f(0.0f, 0.0f)).norm(), c.circle_radius_m, 1e-4f) << i;
}

TEST(rcj_waypoints_test, points_stay_inside_the_walls_for_a_ball_in_a_corner) {
  WaypointStack s;
  BallPathConfig c;  // 0.10 m inside the walls: |x| <= 1.115, |y| <= 0.81
  const int n = plan_ball_path(Vec2f(0.5f, -0.3f), Vec2f(0.97f, -0.83f), Vec2f(1.095f, 0.0f), c, &s);
  ASSERT_GT(n, 2);
  for (int i = 0; i < n; ++i) {
    EXPECT_LE(std::abs(s.at(i).x()), 1.115f + 1e-5f) << i;
    EXPECT_LE(std::abs(s.at(i).y()), 0.81f + 1e-5f) << i;
  }
}

}  // namespace
}  // namespace kickscope::firmware::rcj
