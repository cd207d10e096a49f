// The RoboCupJunior referee: kick-offs, goals, lack of progress to the nearest free neutral spot, out of
// bounds, halves.
#include <gtest/gtest.h>

#include "kickscope/sim/rcj_referee.h"

namespace kickscope::sim {
namespace {

std::vector<RcjRobot> four_robots() {
  std::vector<RcjRobot> robots;
  for (TeamColor t : {TeamColor::kYellow, TeamColor::kBlue}) {
    for (uint32_t id = 0; id < 2; ++id) {
      RcjRobot r;
      r.team = t;
      r.id = id;
      r.pos_m = Vec2(t == TeamColor::kYellow ? -0.6 : 0.6, id == 0 ? 0.6 : -0.6);
      robots.push_back(r);
    }
  }
  return robots;
}

BallState ball_at(const Vec2& p) {
  BallState b;
  b.pos_m = p;
  return b;
}

TEST(RcjNeutralSpot, NearestFree) {
  EXPECT_EQ(nearest_free_neutral_spot(Vec2(0.5, 0.45), {}, 0.09, 0.021), Vec2(0.45, 0.4));
  // That spot is taken by a robot: the next nearest, the centre.
  EXPECT_EQ(nearest_free_neutral_spot(Vec2(0.5, 0.45), {Vec2(0.45, 0.35)}, 0.09, 0.021), Vec2(0.0, 0.0));
  // A robot 0.15 m away does not block it (0.09 + 0.021 + 0.02 = 0.131 m clearance).
  EXPECT_EQ(nearest_free_neutral_spot(Vec2(0.5, 0.45), {Vec2(0.45, 0.55)}, 0.09, 0.021), Vec2(0.45, 0.4));
  // Every spot taken: the nearest anyway.
  const auto spots = rcj_2024::neutral_spots();
  const std::vector<Vec2> all(spots.begin(), spots.end());
  EXPECT_EQ(nearest_free_neutral_spot(Vec2(-0.5, -0.3), all, 0.09, 0.021), Vec2(-0.45, -0.4));
}

TEST(RcjKickoff, PositionsInOwnHalf) {
  for (int sign : {1, -1}) {
    for (bool kicking : {true, false}) {
      for (uint32_t slot : {0u, 1u}) {
        const Vec2 p = rcj_kickoff_position(sign, kicking, slot);
        EXPECT_LT(p.x() * sign, 0.0);  // own half
        if (!kicking) {
          EXPECT_GT(p.norm(), 0.30 + 0.09);  // outside the centre circle
        }
      }
    }
  }
}

class RcjRefereeTest : public ::testing::Test {
 protected:
  RcjRefereeTest() {
    config_.start_t_s = 100.0;
    config_.half_duration_s = 30.0;
  }
  /// Steps at 100 Hz until t_s (exclusive) with the ball at `ball`; returns the last non-empty action.
  RcjRefereeAction run_until(RcjReferee& ref, double t_end, const BallState& ball) {
    RcjRefereeAction last;
    for (; t_ < t_end - 1e-9; t_ += 0.01) {
      RcjRefereeAction a = ref.update(t_, ball, robots_, TeamColor::kYellow);
      if (a.kickoff_for || a.ball_to_m || !a.out_of_bounds.empty()) last = a;
    }
    return last;
  }
  RcjRefereeConfig config_;
  std::vector<RcjRobot> robots_ = four_robots();
  double t_ = 100.0;
};

TEST_F(RcjRefereeTest, KickoffThenPlay) {
  RcjReferee ref(config_);
  const RcjRefereeAction a = ref.update(t_, ball_at(Vec2::Zero()), robots_, TeamColor::kUnknown);
  t_ += 0.01;
  ASSERT_TRUE(a.kickoff_for);
  EXPECT_EQ(*a.kickoff_for, TeamColor::kYellow);
  EXPECT_EQ(ref.command(), Command::kPrepareKickoffYellow);
  EXPECT_FALSE(ref.playing(0));
  run_until(ref, 101.05, ball_at(Vec2::Zero()));
  EXPECT_EQ(ref.command(), Command::kNormalStart);
  EXPECT_EQ(ref.stage(), Stage::kNormalFirstHalf);
  EXPECT_TRUE(ref.playing(0));
  EXPECT_EQ(ref.attack_sign(TeamColor::kYellow), 1);
  EXPECT_EQ(ref.attack_sign(TeamColor::kBlue), -1);
}

TEST_F(RcjRefereeTest, GoalRestartsWithTheConcededTeam) {
  RcjReferee ref(config_);
  run_until(ref, 101.5, ball_at(Vec2::Zero()));
  // Yellow attacks +x: the ball fully over the +x goal line between the posts.
  ref.update(t_, ball_at(Vec2(1.095 + 0.025, 0.1)), robots_, TeamColor::kYellow);
  t_ += 0.01;
  EXPECT_EQ(ref.team(TeamColor::kYellow).score, 1u);
  EXPECT_EQ(ref.command(), Command::kStop);
  EXPECT_FALSE(ref.playing(0));
  const auto notes = ref.take_notes();
  bool goal_event = false;
  for (const GameNote& n : notes) goal_event = goal_event || (n.event && n.event->type == GameEventType::kGoal);
  EXPECT_TRUE(goal_event);
  const RcjRefereeAction a = run_until(ref, t_ + 2.05, ball_at(Vec2(1.12, 0.1)));
  ASSERT_TRUE(a.kickoff_for);
  EXPECT_EQ(*a.kickoff_for, TeamColor::kBlue);
  EXPECT_EQ(ref.command(), Command::kPrepareKickoffBlue);
  EXPECT_EQ(ref.team(TeamColor::kYellow).score, 1u);  // counted once
  // Over the line beside the goal is no goal.
  RcjReferee ref2(config_);
  t_ = 100.0;
  run_until(ref2, 101.5, ball_at(Vec2::Zero()));
  ref2.update(t_, ball_at(Vec2(1.12, 0.35)), robots_, TeamColor::kYellow);
  EXPECT_EQ(ref2.team(TeamColor::kYellow).score, 0u);
}

TEST_F(RcjRefereeTest, LackOfProgressMovesTheBallToTheNearestFreeSpot) {
  RcjReferee ref(config_);
  run_until(ref, 101.5, ball_at(Vec2::Zero()));
  // The ball sits still at (-0.5, -0.45); a robot stands on the nearest spot (-0.45, -0.4).
  robots_[1].pos_m = Vec2(-0.45, -0.4);
  const BallState ball = ball_at(Vec2(-0.5, -0.45));
  RcjRefereeAction a = run_until(ref, 101.5 + 9.9, ball);
  EXPECT_FALSE(a.ball_to_m);
  a = run_until(ref, 101.5 + 10.2, ball);
  ASSERT_TRUE(a.ball_to_m);
  EXPECT_EQ(*a.ball_to_m, Vec2(0.0, 0.0));  // centre: nearer than (-0.45, 0.4)
  EXPECT_EQ(*a.ball_from_m, ball.pos_m);
  EXPECT_EQ(ref.command(), Command::kNormalStart);  // play goes on
}

TEST_F(RcjRefereeTest, OutOfBoundsRobotIsPutBackAndWaits) {
  RcjReferee ref(config_);
  run_until(ref, 101.5, ball_at(Vec2::Zero()));
  robots_[2].pos_m = Vec2(1.125, 0.5);
  robots_[2].on_wall = true;
  const RcjRefereeAction a = ref.update(t_, ball_at(Vec2::Zero()), robots_, TeamColor::kYellow);
  t_ += 0.01;
  ASSERT_EQ(a.out_of_bounds.size(), 1u);
  EXPECT_EQ(a.out_of_bounds[0].robot, 2u);
  EXPECT_NEAR(a.out_of_bounds[0].to_m.x(), 1.095 - 0.09 - 0.02, 1e-9);  // wholly inside the outer line
  EXPECT_NEAR(a.out_of_bounds[0].to_m.y(), 0.5, 1e-9);
  EXPECT_FALSE(ref.playing(2));
  EXPECT_TRUE(ref.playing(0));
  robots_[2].on_wall = false;
  run_until(ref, t_ + 1.9, ball_at(Vec2::Zero()));
  EXPECT_FALSE(ref.playing(2));
  run_until(ref, t_ + 0.2, ball_at(Vec2::Zero()));
  EXPECT_TRUE(ref.playing(2));
}

TEST_F(RcjRefereeTest, TwoHalvesWithChangedEnds) {
  RcjReferee ref(config_);
  // Keep the ball moving so that lack of progress never triggers.
  for (; t_ < 100.0 + 1.0 + 30.0 + 5.0 + 1.0 + 30.0 + 2.0; t_ += 0.01) {
    const double phase = 0.5 * (t_ - 100.0);
    ref.update(t_, ball_at(Vec2(0.6 * std::cos(phase), 0.3 * std::sin(phase))), robots_, TeamColor::kYellow);
    if (ref.stage() == Stage::kNormalSecondHalf) {
      EXPECT_EQ(ref.attack_sign(TeamColor::kYellow), -1);
    }
  }
  EXPECT_EQ(ref.stage(), Stage::kPostGame);
  EXPECT_TRUE(ref.finished());
  bool second_half_kickoff_blue = false;
  for (const GameNote& n : ref.take_notes()) {
    if (n.command == Command::kPrepareKickoffBlue) second_half_kickoff_blue = true;
  }
  EXPECT_TRUE(second_half_kickoff_blue);
}

}  // namespace
}  // namespace kickscope::sim
