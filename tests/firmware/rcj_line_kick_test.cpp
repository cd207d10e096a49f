// Tests of the line escape, the kick decision and the dribbler.
#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/line_kick.h"

namespace kickscope::firmware::rcj {
namespace {

TEST(rcj_line_kick_test, backs_off_opposite_the_modules_on_the_line) {
  LineGuard g;
  EXPECT_FALSE(g.update({false, false, false}, 0.01f));
  EXPECT_TRUE(g.update({true, false, false}, 0.01f));  // front
  EXPECT_NEAR(std::abs(g.escape_body_rad()), 3.1415927f, 1e-5f);
  EXPECT_TRUE(g.update({false, true, false}, 0.01f));  // left: go right
  EXPECT_NEAR(g.escape_body_rad(), -1.5707963f, 1e-5f);
  EXPECT_TRUE(g.update({true, false, true}, 0.01f));  // front and right: back and to the left
  EXPECT_NEAR(g.escape_body_rad(), 2.3561945f, 1e-5f);
  EXPECT_TRUE(g.update({false, true, true}, 0.01f));  // both sides: back off
  EXPECT_NEAR(std::abs(g.escape_body_rad()), 3.1415927f, 1e-5f);
}

TEST(rcj_line_kick_test, escape_holds_for_its_time_after_the_line) {
  LineGuard g;  // hold 0.30 s
  g.update({true, false, false}, 0.01f);
  for (int i = 0; i < 29; ++i) EXPECT_TRUE(g.update({false, false, false}, 0.01f)) << i;
  EXPECT_FALSE(g.update({false, false, false}, 0.02f));
}

TEST(rcj_line_kick_test, outer_line_escape_points_back_into_the_field) {
  float dir = 0.0f;
  EXPECT_FALSE(outer_line_escape(Vec2f(0.0f, 0.0f), 1.095f, 0.79f, 0.14f, &dir));
  EXPECT_FALSE(outer_line_escape(Vec2f(0.85f, 0.0f), 1.095f, 0.79f, 0.14f, &dir));  // penalty line only
  ASSERT_TRUE(outer_line_escape(Vec2f(1.0f, 0.1f), 1.095f, 0.79f, 0.14f, &dir));
  EXPECT_NEAR(std::abs(dir), 3.1415927f, 1e-6f);
  ASSERT_TRUE(outer_line_escape(Vec2f(0.2f, -0.7f), 1.095f, 0.79f, 0.14f, &dir));
  EXPECT_NEAR(dir, 1.5707963f, 1e-6f);
  ASSERT_TRUE(outer_line_escape(Vec2f(-1.0f, 0.75f), 1.095f, 0.79f, 0.14f, &dir));  // corner
  EXPECT_NEAR(dir, -0.7853982f, 1e-6f);
}

TEST(rcj_line_kick_test, escape_towards_a_given_direction_holds_too) {
  LineGuard g;
  EXPECT_FALSE(g.update_towards(false, 1.0f, 0.01f));
  EXPECT_TRUE(g.update_towards(true, 1.0f, 0.01f));
  EXPECT_FLOAT_EQ(g.escape_body_rad(), 1.0f);
  EXPECT_TRUE(g.update_towards(false, 2.0f, 0.1f));
  EXPECT_FLOAT_EQ(g.escape_body_rad(), 1.0f);  // kept while holding
  EXPECT_TRUE(g.update_towards(false, 2.0f, 0.1f));
  EXPECT_FALSE(g.update_towards(false, 2.0f, 0.11f));
}

TEST(rcj_line_kick_test, kicks_only_with_the_ball_and_the_goal_ahead) {
  // Goal at +x, mouth at x = 1.095, |y| < 0.30.
  EXPECT_TRUE(should_kick(true, Vec2f(0.3f, 0.0f), 0.0f, 1, 1.095f, 0.30f));
  EXPECT_FALSE(should_kick(false, Vec2f(0.3f, 0.0f), 0.0f, 1, 1.095f, 0.30f));       // no ball
  EXPECT_FALSE(should_kick(true, Vec2f(0.3f, 0.0f), 3.1415927f, 1, 1.095f, 0.30f));  // facing our own goal
  EXPECT_FALSE(should_kick(true, Vec2f(0.3f, 0.0f), 0.0f, -1, 1.095f, 0.30f));       // attacking the other way
  EXPECT_TRUE(should_kick(true, Vec2f(-0.3f, 0.1f), 3.1415927f, -1, 1.095f, 0.30f));
  EXPECT_FALSE(should_kick(true, Vec2f(-0.5f, 0.0f), 0.0f, 1, 1.095f, 0.30f));  // 1.6 m: too far
  // Aimed at y = 0.3 + 0.4 tan(30 deg) ... well outside the post: no.
  EXPECT_FALSE(should_kick(true, Vec2f(0.7f, 0.1f), 0.5235988f, 1, 1.095f, 0.30f));
  // Aimed at y = 0.1 + 0.395 tan(20 deg) = 0.244: inside the 0.25 m allowed by the 5 cm margin.
  EXPECT_TRUE(should_kick(true, Vec2f(0.7f, 0.1f), 0.3490659f, 1, 1.095f, 0.30f));
  EXPECT_FALSE(should_kick(true, Vec2f(0.7f, 0.0f), 1.5707963f, 1, 1.095f, 0.30f));  // along the goal line
}

TEST(rcj_line_kick_test, dribbler_runs_with_the_ball_in_the_mouth) {
  EXPECT_FLOAT_EQ(dribbler_duty(true), 1.0f);
  EXPECT_FLOAT_EQ(dribbler_duty(false), 0.0f);
}

}  // namespace
}  // namespace kickscope::firmware::rcj
