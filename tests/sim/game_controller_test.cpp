// The simulator's game controller: kick-off sequence, goals, ball out, placement, free kicks, halves.
#include "kickscope/sim/game_controller.h"

#include "kickscope/sim/ball.h"

#include <gtest/gtest.h>

#include <vector>

namespace kickscope::sim {
namespace {

constexpr double kT0 = 1000.0;
constexpr double kTickS = 0.01;

GameControllerConfig config() {
  GameControllerConfig c;
  c.field = ssl_2024::division_b();
  c.start_t_s = kT0;
  c.half_duration_s = 60.0;
  c.half_time_break_s = 5.0;
  return c;
}

struct Driver {
  GameController gc{config()};
  GameInput in;
  double t = kT0;
  std::vector<GameNote> notes;
  /// Runs for `s` seconds with the current input; applies teleports.
  void run(double s) {
    const double end = t + s;
    while (t < end) {
      t += kTickS;
      GameAction a = gc.update(t, in);
      if (a.teleport_ball_m) {
        in.ball_pos_m = *a.teleport_ball_m;
        in.ball_vel_mps.setZero();
      }
      for (auto& n : gc.take_notes()) notes.push_back(n);
    }
  }
  std::vector<Command> commands() const {
    std::vector<Command> out;
    for (const auto& n : notes)
      if (n.command) out.push_back(*n.command);
    return out;
  }
  std::vector<GameEventType> events() const {
    std::vector<GameEventType> out;
    for (const auto& n : notes)
      if (n.event) out.push_back(n.event->type);
    return out;
  }
};

TEST(sim_game_controller, kickoff_sequence_and_counter) {
  Driver d;
  d.run(7.0);
  EXPECT_EQ(d.commands(), (std::vector<Command>{Command::kHalt, Command::kStop, Command::kPrepareKickoffBlue,
                                                Command::kNormalStart}));
  const RefereeMessage m = d.gc.packet(d.t);
  EXPECT_EQ(m.command_counter, 3u);
  EXPECT_EQ(m.stage, Stage::kNormalFirstHalf);
  EXPECT_TRUE(m.blue_team_on_positive_half.value());
  EXPECT_NEAR(*m.stage_time_left_s, 60.0 - (d.t - (kT0 + 6.0)), 0.02);
  EXPECT_TRUE(d.gc.ball_in_play());
}

TEST(sim_game_controller, goal_scores_and_restarts_with_kickoff_for_the_other_team) {
  Driver d;
  d.run(7.0);
  // Blue defends +x in the first half: a ball wholly past the +x goal line between the posts is yellow's goal.
  d.in.ball_pos_m = Vec2(4.5 + 0.03, 0.2);
  d.in.last_touch_team = TeamColor::kYellow;
  d.in.last_touch_bot = 3;
  d.in.last_kick_team = TeamColor::kYellow;
  d.in.last_kick_bot = 3;
  d.in.last_kick_pos_m = Vec2(2.0, 0.5);
  d.run(0.05);
  const RefereeMessage m = d.gc.packet(d.t);
  EXPECT_EQ(m.yellow.score, 1u);
  EXPECT_EQ(m.blue.score, 0u);
  EXPECT_EQ(m.command, Command::kStop);
  EXPECT_EQ(m.next_command, Command::kPrepareKickoffBlue);
  ASSERT_EQ(m.game_events.size(), 1u);
  const GameEvent& e = m.game_events[0];
  EXPECT_EQ(e.type, GameEventType::kGoal);
  EXPECT_EQ(e.by_team, TeamColor::kYellow);
  EXPECT_EQ(e.kicking_team, TeamColor::kYellow);
  EXPECT_EQ(e.by_bot, 3u);
  EXPECT_EQ(e.kick_location_m, Vec2(2.0, 0.5));
  // The event stays in the packets until play resumes.
  d.run(3.0);
  EXPECT_EQ(d.gc.command(), Command::kPrepareKickoffBlue);
  EXPECT_EQ(d.gc.packet(d.t).game_events.size(), 1u);
  EXPECT_EQ(d.in.ball_pos_m, Vec2::Zero());
  d.run(3.5);
  EXPECT_EQ(d.gc.command(), Command::kNormalStart);
  EXPECT_TRUE(d.gc.packet(d.t).game_events.empty());
}

TEST(sim_game_controller, ball_on_the_goal_line_is_no_goal) {
  Driver d;
  d.run(7.0);
  d.in.ball_pos_m = Vec2(4.5 + 0.01, 0.0);  // centre past the line, but not the whole ball
  d.run(0.1);
  EXPECT_EQ(d.gc.packet(d.t).yellow.score, 0u);
  EXPECT_EQ(d.gc.command(), Command::kNormalStart);
}

TEST(sim_game_controller, ball_out_placement_then_free_kick_for_the_other_team) {
  Driver d;
  d.run(7.0);
  d.in.ball_pos_m = Vec2(1.0, 3.05);
  d.in.last_touch_team = TeamColor::kBlue;
  d.in.last_touch_bot = 2;
  d.run(0.05);
  ASSERT_EQ(d.events().back(), GameEventType::kBallLeftFieldTouchLine);
  EXPECT_EQ(d.notes.back().command, Command::kStop);
  EXPECT_EQ(d.gc.packet(d.t).game_events.back().by_team, TeamColor::kBlue);
  d.run(1.6);
  EXPECT_EQ(d.gc.command(), Command::kBallPlacementYellow);
  ASSERT_TRUE(d.gc.designated_position().has_value());
  EXPECT_EQ(*d.gc.designated_position(), Vec2(1.0, 2.8));
  EXPECT_EQ(d.gc.packet(d.t).next_command, Command::kDirectFreeYellow);
  // The placing team brings the ball within 0.15 m and leaves it.
  d.in.ball_pos_m = Vec2(1.05, 2.75);
  d.run(0.5);
  EXPECT_EQ(d.events().back(), GameEventType::kPlacementSucceeded);
  EXPECT_EQ(d.gc.command(), Command::kDirectFreeYellow);
  EXPECT_FALSE(d.gc.ball_in_play());
  d.in.ball_pos_m = Vec2(1.2, 2.75);
  d.run(0.05);
  EXPECT_TRUE(d.gc.ball_in_play());
}

TEST(sim_game_controller, failed_placement_teleports_the_ball) {
  Driver d;
  d.run(7.0);
  d.in.ball_pos_m = Vec2(4.6, -2.0);  // over the +x goal line, last touched by yellow (attacking +x)
  d.in.last_touch_team = TeamColor::kYellow;
  d.run(0.05);
  EXPECT_EQ(d.events().back(), GameEventType::kBallLeftFieldGoalLine);
  d.run(1.6 + 15.0);
  EXPECT_EQ(d.events().back(), GameEventType::kPlacementFailed);
  // Goal kick for blue: 1 m from its goal line, 0.2 m from the touch line.
  EXPECT_EQ(d.in.ball_pos_m, Vec2(3.5, -2.8));
  d.run(1.6);
  EXPECT_EQ(d.gc.command(), Command::kDirectFreeBlue);
}

TEST(sim_game_controller, halves_swap_sides_and_end_in_post_game) {
  Driver d;
  d.run(7.0);
  d.in.ball_vel_mps = Vec2(0.5, 0.0);
  for (int i = 0; i < 600 && d.gc.stage() == Stage::kNormalFirstHalf; ++i) {
    d.in.ball_pos_m = Vec2(0.5 * std::sin(i * 0.7), 0.3 * std::cos(i * 0.3));  // keeps the game progressing
    d.run(0.1);
  }
  EXPECT_EQ(d.gc.stage(), Stage::kNormalHalfTime);
  d.run(5.1);
  EXPECT_EQ(d.gc.stage(), Stage::kNormalSecondHalfPre);
  EXPECT_FALSE(d.gc.blue_on_positive_half());
  d.run(6.0);
  EXPECT_EQ(d.gc.stage(), Stage::kNormalSecondHalf);
  for (int i = 0; i < 700 && !d.gc.finished(); ++i) {
    d.in.ball_pos_m = Vec2(0.5 * std::sin(i * 0.7), 0.3 * std::cos(i * 0.3));
    d.run(0.1);
  }
  EXPECT_TRUE(d.gc.finished());
  EXPECT_EQ(d.gc.stage(), Stage::kPostGame);
  std::vector<Stage> stages;
  for (const auto& n : d.notes)
    if (n.stage) stages.push_back(*n.stage);
  EXPECT_EQ(stages, (std::vector<Stage>{Stage::kNormalFirstHalfPre, Stage::kNormalFirstHalf, Stage::kNormalHalfTime,
                                        Stage::kNormalSecondHalfPre, Stage::kNormalSecondHalf, Stage::kPostGame}));
  // The second half starts with yellow's kick-off.
  bool yellow_kickoff = false;
  for (Command c : d.commands()) yellow_kickoff = yellow_kickoff || c == Command::kPrepareKickoffYellow;
  EXPECT_TRUE(yellow_kickoff);
}

TEST(sim_game_controller, no_progress_leads_to_force_start) {
  Driver d;
  d.run(7.0);
  d.in.ball_pos_m = Vec2(1.0, 1.0);
  d.run(10.5);
  EXPECT_EQ(d.events().back(), GameEventType::kNoProgressInGame);
  EXPECT_EQ(d.gc.command(), Command::kStop);
  d.run(2.1);
  EXPECT_EQ(d.gc.command(), Command::kForceStart);
}

}  // namespace
}  // namespace kickscope::sim

namespace kickscope::sim {
namespace {

TEST(sim_game_controller, ball_rolled_into_the_goal_by_physics_is_a_goal) {
  GameControllerConfig cfg = config();
  GameController gc(cfg);
  const auto walls = field_walls(cfg.field);
  BallParams p;
  BallState ball;
  GameInput in;
  double t = kT0;
  auto step = [&](double dt) {
    t += dt;
    in.ball_pos_m = ball.pos_m;
    in.ball_vel_mps = ball.vel_mps;
    GameAction a = gc.update(t, in);
    if (a.teleport_ball_m) ball = BallState{*a.teleport_ball_m};
    step_ball_motion(ball, p, dt);
    collide_ball_with_walls(ball, p, walls, cfg.field.goal_height_m);
  };
  while (gc.command() != Command::kNormalStart) step(0.0025);
  // Blue kicks from its own half towards the -x goal, which yellow defends in the first half.
  ball.pos_m = Vec2(-3.0, 0.3);
  kick_ball(ball, Vec2(-5.0, -0.1), 0.0);
  in.last_touch_team = in.last_kick_team = TeamColor::kBlue;
  in.last_touch_bot = in.last_kick_bot = 2;
  in.last_kick_pos_m = ball.pos_m;
  for (int i = 0; i < 800 && gc.command() == Command::kNormalStart; ++i) step(0.0025);
  EXPECT_EQ(gc.command(), Command::kStop);
  EXPECT_EQ(gc.team(TeamColor::kBlue).score, 1u);
  EXPECT_EQ(gc.team(TeamColor::kYellow).score, 0u);
  EXPECT_LT(ball.pos_m.x(), -cfg.field.half_length());
  EXPECT_GE(ball.pos_m.x(), -cfg.field.half_length() - cfg.field.goal_depth_m);
}

}  // namespace
}  // namespace kickscope::sim
