// Tests of the team AI on a kinematic harness: keeper, shots, passes, referee situations, match statistics.
#include "kickscope/firmware/team_ai.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "firmware/kinematic_match.h"
#include "support/sanitized.h"

namespace kickscope::firmware {
namespace {

using testing::KinematicMatch;
using testing::MatchStats;

WorldView empty_world() {
  WorldView w;
  w.situation = GameSituation::kRunning;
  w.goalkeeper_id = 0;
  return w;
}

RobotView robot(int id, Vec2f pos, float orientation = 0.0f) {
  return {id, pos, orientation, Vec2f::Zero(), 0.0f};
}

TEST(team_ai_test, a_match_has_passes_shots_goals_steals_and_outs) {
  KinematicMatch m(6, 11u, 22u);
  m.run(300.0f);
  const MatchStats& s = m.stats();
  std::printf("passes %d shots %d clears %d goals %d:%d steals %d outs %d\n", s.passes, s.shots, s.clears,
              s.goals_yellow, s.goals_blue, s.steals, s.outs);
  EXPECT_GE(s.passes, 20);
  EXPECT_GE(s.shots, 5);
  EXPECT_GE(s.goals_yellow + s.goals_blue, 1);
  EXPECT_GE(s.steals, 10);
  EXPECT_GE(s.outs, 1);
}

TEST(team_ai_test, matches_vary_with_the_seed_and_repeat_with_the_same_seed) {
  KinematicMatch a(6, 5u, 6u), b(6, 5u, 6u), c(6, 7u, 6u);
  a.run(30.0f);
  b.run(30.0f);
  c.run(30.0f);
  EXPECT_EQ(a.ball(), b.ball());
  EXPECT_EQ(a.stats().passes, b.stats().passes);
  EXPECT_NE(a.ball(), c.ball());
}

TEST(team_ai_test, halt_stops_everyone) {
  KinematicMatch m(6, 1u, 2u);
  m.run(2.0f);
  m.set_situation(GameSituation::kHalt, GameSituation::kHalt);
  m.run(0.1f);
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < 6; ++i) {
      const MotionCommand& c = m.last(t).intents[i].command;
      EXPECT_EQ(c.vx_mps, 0.0f);
      EXPECT_EQ(c.vy_mps, 0.0f);
      EXPECT_EQ(c.omega_radps, 0.0f);
      EXPECT_EQ(c.kick_speed_mps, 0.0f);
    }
  }
}

TEST(team_ai_test, stop_keeps_half_a_metre_from_the_ball_and_moves_slowly) {
  KinematicMatch m(6, 3u, 4u);
  m.run(5.0f);
  m.set_situation(GameSituation::kStop, GameSituation::kStop);
  m.freeze_ball = true;
  m.place_ball({0.5f, 0.3f});
  m.reset_max_speed();
  m.run(6.0f);
  for (int t = 0; t < 2; ++t) {
    EXPECT_LE(m.max_speed(t), 1.5f);
    for (int i = 0; i < 6; ++i) {
      EXPECT_GE((m.robot(t, i).pos_m - m.ball()).norm(), 0.5f + KinematicMatch::kRobotRadius) << t << " " << i;
      EXPECT_EQ(m.last(t).intents[i].command.kick_speed_mps, 0.0f);
    }
  }
}

TEST(team_ai_test, kickoff_positions) {
  KinematicMatch m(6, 3u, 4u);
  m.run(10.0f);
  m.freeze_ball = true;
  m.place_ball(Vec2f::Zero());
  m.set_situation(GameSituation::kOurKickoff, GameSituation::kTheirKickoff);
  m.run(8.0f);
  int near_ball = 0;
  for (int i = 0; i < 6; ++i) {
    // Blue (attacking -x) stays in its own half (x > 0) and out of the centre circle.
    const RobotView& b = m.robot(1, i);
    EXPECT_GE(b.pos_m.x(), -0.01f) << i;
    EXPECT_GE(b.pos_m.norm(), 0.5f + KinematicMatch::kRobotRadius) << i;
    // Yellow: one kicker at the ball, the rest in its own half.
    const RobotView& y = m.robot(0, i);
    if (y.pos_m.norm() < 0.35f) {
      ++near_ball;
      EXPECT_TRUE(facing(y.pos_m, y.orientation_rad, {4.5f, 0.0f}, 0.1f));
    } else {
      EXPECT_LE(y.pos_m.x(), 0.01f) << i;
    }
  }
  EXPECT_EQ(near_ball, 1);
  // After NORMAL_START the kicker kicks.
  m.freeze_ball = false;
  m.set_situation(GameSituation::kOurKickoff, GameSituation::kTheirKickoff, true);
  const MatchStats before = m.stats();
  m.run(3.0f);
  EXPECT_GT(m.stats().passes + m.stats().shots + m.stats().clears, before.passes + before.shots + before.clears);
}

TEST(team_ai_test, free_kick_is_taken_and_defended_at_distance) {
  KinematicMatch m(6, 31u, 32u);
  m.run(5.0f);
  m.place_ball({1.0f, 1.0f});
  m.freeze_ball = true;
  m.set_situation(GameSituation::kTheirFreeKick, GameSituation::kOurFreeKick);
  m.run(4.0f);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE((m.robot(0, i).pos_m - m.ball()).norm(), 0.5f + KinematicMatch::kRobotRadius) << i;
    EXPECT_EQ(m.last(0).intents[i].command.kick_speed_mps, 0.0f);
  }
  m.freeze_ball = false;
  const MatchStats before = m.stats();
  m.run(4.0f);
  EXPECT_GT(m.stats().passes + m.stats().shots + m.stats().clears, before.passes + before.shots + before.clears);
}

TEST(team_ai_test, penalty_positions) {
  KinematicMatch m(6, 41u, 42u);
  m.run(5.0f);
  m.freeze_ball = true;
  m.place_ball({-2.0f, 0.0f});  // blue's penalty against yellow's goal at -x
  m.set_situation(GameSituation::kTheirPenalty, GameSituation::kOurPenalty);
  m.run(6.0f);
  int kickers = 0;
  for (int i = 1; i < 6; ++i) {
    EXPECT_GE(m.robot(0, i).pos_m.x(), -2.0f + 1.0f) << i;  // yellow: 1 m behind the ball (from the kicker's view)
    if (m.robot(1, i).pos_m.x() < -1.5f) {
      ++kickers;
    } else {
      EXPECT_GE(m.robot(1, i).pos_m.x(), -2.0f + 1.0f) << i;
    }
  }
  EXPECT_EQ(kickers, 1);
  EXPECT_NEAR(m.robot(0, 0).pos_m.x(), -4.5f, 0.05f);  // keeper on its goal line
  m.freeze_ball = false;
  m.set_situation(GameSituation::kTheirPenalty, GameSituation::kOurPenalty, true);
  const int shots = m.stats().shots;
  m.run(3.0f);
  EXPECT_GT(m.stats().shots, shots);
}

TEST(team_ai_test, keeper_stays_between_ball_and_goal) {
  const Vec2f balls[] = {{-3.0f, 2.0f}, {-2.0f, -1.0f}, {0.0f, 0.0f}, {-3.3f, 0.6f}, {-4.0f, -2.5f}};
  for (const Vec2f& ball : balls) {
    KinematicMatch m(6, 8u, 9u);
    m.freeze_ball = true;
    m.place_ball(ball);
    m.run(3.0f);
    const RobotView& k = m.robot(0, 0);
    EXPECT_EQ(m.last(0).intents[0].role, Role::kGoalkeeper);
    EXPECT_NEAR(k.pos_m.x(), -4.35f, 0.05f);
    EXPECT_LE(std::abs(k.pos_m.y()), 0.5f);
    // It covers the straight shot at the goal centre.
    EXPECT_LT(distance_to_segment(k.pos_m, ball, {-4.5f, 0.0f}), KinematicMatch::kRobotRadius) << ball.transpose();
  }
}

TEST(team_ai_test, keeper_clears_a_ball_lying_in_its_defense_area) {
  KinematicMatch m(6, 8u, 9u);
  m.place_ball({-3.8f, 0.6f});
  bool keeper_handled = false;
  for (int k = 0; k < 240; ++k) {
    m.step(1.0f / 60.0f);
    keeper_handled = keeper_handled || m.last(0).intents[0].role == Role::kBallHandler;
  }
  EXPECT_TRUE(keeper_handled);
  const bool still_inside = m.ball().x() < -3.5f && std::abs(m.ball().y()) < 1.0f;
  EXPECT_FALSE(still_inside) << m.ball().transpose();
}

TEST(team_ai_test, shot_targets_the_open_side_of_the_goal) {
  WorldView w = empty_world();
  w.num_own = 2;
  w.own[0] = robot(0, {-4.3f, 0.0f});
  w.own[1] = robot(1, {2.6f - 0.093f - 0.0215f, 0.0f});  // ball at its dribbler, facing +x
  w.ball_pos_m = {2.6f, 0.0f};
  w.num_opponents = 1;
  w.opponents[0] = robot(0, {4.35f, 0.22f}, control::kPiF);  // keeper a bit to the +y side
  const Vec2f keeper[] = {w.opponents[0].pos_m};
  const ShotChoice c = choose_shot(w.ball_pos_m, {4.5f, 0.0f}, 1.0f, keeper, 0.08f);
  EXPECT_LT(c.target_m.y(), -0.1f);
  EXPECT_GT(c.open_width_m, 0.2f);

  TeamAi ai(TeamAiConfig{});
  const RobotIntent& it = ai.tick(w).intents[1];
  EXPECT_EQ(it.role, Role::kBallHandler);
  EXPECT_EQ(it.action, Action::kShoot);
  EXPECT_LT(it.target_m.y(), -0.1f);
  EXPECT_EQ(it.command.kick_speed_mps, 0.0f);  // not yet facing the target
  EXPECT_LT(it.command.omega_radps, 0.0f);     // so it turns clockwise towards it
  // Facing the target it kicks at shot speed.
  const Vec2f d = it.target_m - w.own[1].pos_m;
  w.own[1].orientation_rad = std::atan2(d.y(), d.x());
  w.own[1].pos_m = w.ball_pos_m - d.normalized() * (0.093f + 0.0215f);
  w.t_s = 0.05f;
  const RobotIntent& kick = ai.tick(w).intents[1];
  EXPECT_EQ(kick.action, Action::kShoot);
  EXPECT_GE(kick.command.kick_speed_mps, 5.5f);
  EXPECT_LE(kick.command.kick_speed_mps, 6.5f);
}

TEST(team_ai_test, pass_goes_to_the_free_teammate) {
  WorldView w = empty_world();
  w.num_own = 4;
  w.own[0] = robot(0, {-4.3f, 0.0f});
  w.own[1] = robot(1, {-1.0f - 0.093f - 0.0215f, 0.0f});
  w.ball_pos_m = {-1.0f, 0.0f};
  w.own[2] = robot(2, {1.0f, 1.5f});   // free
  w.own[3] = robot(3, {1.0f, -1.5f});  // lane blocked
  w.num_opponents = 2;
  w.opponents[0] = robot(0, {4.3f, 0.0f}, control::kPiF);
  w.opponents[1] = robot(1, {0.0f, -0.75f}, control::kPiF);
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u}) {
    TeamAiConfig cfg;
    cfg.seed = seed;
    TeamAi ai(cfg);
    const RobotIntent& it = ai.tick(w).intents[1];
    ASSERT_EQ(it.role, Role::kBallHandler);
    EXPECT_EQ(it.action, Action::kPass) << seed;
    EXPECT_EQ(it.target_robot_id, 2) << seed;
    EXPECT_GT(it.target_m.y(), 1.0f);
  }
}

TEST(team_ai_test, defenders_hold_a_line_and_attackers_run_behind_the_defence) {
  KinematicMatch m(6, 12u, 13u);
  m.freeze_ball = true;
  m.place_ball({1.5f, 0.5f});
  m.run(5.0f);
  float def_x_min = 10.0f, def_x_max = -10.0f;
  int defenders = 0, attackers = 0;
  for (int i = 0; i < 6; ++i) {
    const RobotIntent& it = m.last(0).intents[i];
    if (it.role == Role::kDefender) {
      ++defenders;
      def_x_min = std::min(def_x_min, m.robot(0, i).pos_m.x());
      def_x_max = std::max(def_x_max, m.robot(0, i).pos_m.x());
    }
    if (it.role == Role::kAttacker) ++attackers;
  }
  EXPECT_EQ(defenders, 2);
  EXPECT_EQ(attackers, 2);
  EXPECT_LT(def_x_max - def_x_min, 0.05f);  // one line
  EXPECT_LT(def_x_max, 0.0f);               // in our half
}

TEST(team_ai_test, ball_placement_by_us_brings_the_ball_to_the_spot) {
  KinematicMatch m(6, 21u, 22u);
  m.place_ball({1.0f, -2.0f});
  m.set_placement({-1.0f, 0.5f});
  m.set_situation(GameSituation::kOurBallPlacement, GameSituation::kTheirBallPlacement);
  m.run(12.0f);
  EXPECT_LT((m.ball() - Vec2f(-1.0f, 0.5f)).norm(), 0.15f);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(distance_to_segment(m.robot(1, i).pos_m, m.ball(), {-1.0f, 0.5f}), 0.5f) << i;
  }
}

TEST(team_ai_test, commands_are_in_the_robot_frame) {
  WorldView w = empty_world();
  w.num_own = 2;
  w.own[0] = robot(0, {-4.3f, 0.0f});
  w.own[1] = robot(1, {0.0f, -2.0f}, control::kPiF / 2.0f);  // facing +y
  w.ball_pos_m = {2.0f, -2.0f};                              // far away along +x
  TeamAi ai(TeamAiConfig{});
  const RobotIntent& it = ai.tick(w).intents[1];
  ASSERT_GT(it.vel_global_mps.norm(), 0.1f);
  const Vec2f local = control::global_to_local(it.vel_global_mps, control::kPiF / 2.0f);
  EXPECT_NEAR(it.command.vx_mps, local.x(), 1e-5f);
  EXPECT_NEAR(it.command.vy_mps, local.y(), 1e-5f);
  EXPECT_GT(it.vel_global_mps.x(), 0.0f);
  EXPECT_LT(it.command.vy_mps, 0.0f);  // +x global is to the robot's right
}

TEST(team_ai_test, avoids_obstacles_on_the_way) {
  const Vec2f obstacle[] = {Vec2f(1.0f, 0.02f)};
  const Vec2f wp = avoid_obstacles({0.0f, 0.0f}, {2.0f, 0.0f}, obstacle, 0.23f);
  EXPECT_NEAR(wp.x(), 1.0f, 1e-5f);
  EXPECT_GT(std::abs(wp.y() - 0.02f), 0.23f);
  EXPECT_LT(wp.y(), 0.0f);  // the obstacle is slightly left: pass it on the right
  const Vec2f free = avoid_obstacles({0.0f, 0.0f}, {2.0f, 0.0f}, {}, 0.23f);
  EXPECT_EQ(free, Vec2f(2.0f, 0.0f));
}

TEST(team_ai_test, intercept_point_is_on_the_ball_path) {
  const Vec2f p = intercept_point({1.0f, 1.0f}, 2.0f, {0.0f, 0.0f}, {2.0f, 0.0f}, 0.4f);
  EXPECT_NEAR(p.y(), 0.0f, 1e-5f);
  EXPECT_GT(p.x(), 0.5f);
  // The robot gets there no later than the ball.
  const float t_robot = (p - Vec2f(1.0f, 1.0f)).norm() / 2.0f;
  const float t_ball = (2.0f - std::sqrt(4.0f - 2.0f * 0.4f * p.x())) / 0.4f;
  EXPECT_LE(t_robot, t_ball + 0.1f);
  EXPECT_EQ(intercept_point({1.0f, 1.0f}, 2.0f, {0.3f, 0.2f}, {0.0f, 0.0f}, 0.4f), Vec2f(0.3f, 0.2f));
  // A negative value (a BallModel acceleration) means the same deceleration.
  EXPECT_EQ(intercept_point({1.0f, 1.0f}, 2.0f, {0.0f, 0.0f}, {2.0f, 0.0f}, -0.4f), p);
  EXPECT_EQ(ball_position_after({0.0f, 0.0f}, {1.0f, 0.0f}, -0.5f, 10.0f), Vec2f(1.0f, 0.0f));
  EXPECT_FLOAT_EQ(pass_speed_mps(0.5f), 2.2f);
  EXPECT_FLOAT_EQ(pass_speed_mps(10.0f), 4.0f);
}

// The skills as first written (one distance per obstacle, every intercept step evaluated in full): the faster
// versions must give the same floats on random scenes, near-misses included.
Vec2f plain_intercept_point(const Vec2f& robot, float robot_speed, const Vec2f& ball, const Vec2f& ball_vel,
                            float decel) {
  decel = std::abs(decel);
  const float v = ball_vel.norm();
  if (v < 0.1f || robot_speed <= 0.0f) return ball;
  const float t_stop = decel > 0.0f ? v / decel : 5.0f;
  const float horizon = std::min(t_stop, 5.0f);
  const Vec2f dir = ball_vel / v;
  const float t_rest = decel > 0.0f ? v / decel : std::numeric_limits<float>::infinity();
  auto at = [&](float t_s) -> Vec2f {
    if (t_s <= 0.0f) return ball;
    const float t = std::min(t_s, t_rest);
    return ball + dir * (v * t - 0.5f * decel * t * t);
  };
  for (int i = 0; i <= 60; ++i) {
    const float t = horizon * static_cast<float>(i) / static_cast<float>(60);
    const Vec2f p = at(t);
    if ((p - robot).norm() / robot_speed <= t) return p;
  }
  return at(horizon);
}

float plain_distance_to_segment(const Vec2f& p, const Vec2f& a, const Vec2f& b) {
  const Vec2f ab = b - a;
  const float len2 = ab.squaredNorm();
  if (len2 <= 0.0f) return (p - a).norm();
  const float t = std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f);
  return (p - (a + t * ab)).norm();
}

float plain_lane_clearance(const Vec2f& from, const Vec2f& to, const std::vector<Vec2f>& obstacles) {
  float best = std::numeric_limits<float>::infinity();
  for (const Vec2f& o : obstacles) best = std::min(best, plain_distance_to_segment(o, from, to));
  return best;
}

Vec2f plain_avoid_obstacles(const Vec2f& from, const Vec2f& to, const std::vector<Vec2f>& obstacles, float c) {
  const Vec2f path = to - from;
  const float len = path.norm();
  if (len <= 1e-4f) return to;
  const Vec2f dir = path / len;
  int blocking = -1;
  float blocking_s = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Vec2f& o = obstacles[i];
    const float s = (o - from).dot(dir);
    if (s <= 0.0f || s >= len + c) continue;
    if ((o - to).norm() < c) continue;
    if (plain_distance_to_segment(o, from, to) >= c) continue;
    if (s < blocking_s) {
      blocking_s = s;
      blocking = static_cast<int>(i);
    }
  }
  if (blocking < 0) return to;
  const Vec2f o = obstacles[static_cast<size_t>(blocking)];
  const Vec2f normal(-dir.y(), dir.x());
  const Vec2f rel = o - from;
  const float side = dir.x() * rel.y() - dir.y() * rel.x() > 0.0f ? -1.0f : 1.0f;
  const Vec2f first = o + side * (1.3f * c) * normal;
  const Vec2f second = o - side * (1.3f * c) * normal;
  if (plain_lane_clearance(from, first, obstacles) >= 0.8f * c) return first;
  if (plain_lane_clearance(from, second, obstacles) >= 0.8f * c) return second;
  return first;
}

TEST(team_ai_test, intercept_point_lane_clearance_and_avoid_obstacles_equal_their_plain_definitions_bit_for_bit) {
  std::mt19937 gen(2027);
  std::uniform_real_distribution<float> field(-6.0f, 6.0f), speed(0.0f, 7.0f), unit(0.0f, 1.0f);
  // A tenth of the scenes under the sanitizers (their float loops run about a hundred times slower).
  const int scenes = kickscope::testing::kSanitized ? 20000 : 200000;
  int met = 0;
  for (int k = 0; k < scenes; ++k) {
    const Vec2f ball(field(gen), field(gen));
    const float heading = 6.2831853f * unit(gen);
    const Vec2f vel = speed(gen) * Vec2f(std::cos(heading), std::sin(heading));
    const float decel = k % 7 == 0 ? 0.0f : unit(gen);
    const float robot_speed = 0.2f + 3.0f * unit(gen);
    Vec2f robot(field(gen), field(gen));
    if (k % 3 == 0) {
      // On the ball's path at about the time the robot needs to get there: the test's boundary.
      const float t = 5.0f * unit(gen);
      robot = ball_position_after(ball, vel, decel, t) + Vec2f(robot_speed * t * 0.999f, 0.0f);
    }
    const Vec2f got = intercept_point(robot, robot_speed, ball, vel, decel);
    const Vec2f want = plain_intercept_point(robot, robot_speed, ball, vel, decel);
    ASSERT_EQ(got, want) << "case " << k;
    met += got != ball_position_after(ball, vel, decel, 5.0f) ? 1 : 0;
  }
  EXPECT_GT(met, scenes / 4);  // most scenes have an intercept before the horizon
  for (int k = 0; k < scenes / 10; ++k) {
    const Vec2f from(field(gen), field(gen)), to(field(gen), field(gen));
    std::vector<Vec2f> obstacles(1 + k % 22);
    for (Vec2f& o : obstacles) o = Vec2f(field(gen), field(gen));
    float want = std::numeric_limits<float>::infinity();
    for (const Vec2f& o : obstacles) want = std::min(want, plain_distance_to_segment(o, from, to));
    ASSERT_EQ(lane_clearance(from, to, obstacles), want) << "case " << k;
    ASSERT_EQ(avoid_obstacles(from, to, obstacles, 0.23f), plain_avoid_obstacles(from, to, obstacles, 0.23f))
        << "case " << k;
    ASSERT_EQ(distance_to_segment(obstacles[0], from, to), plain_distance_to_segment(obstacles[0], from, to));
  }
}

}  // namespace
}  // namespace kickscope::firmware
