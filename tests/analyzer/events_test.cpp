// Events on scripted scenarios: kicks, possession hysteresis, passes and interceptions, shots and their
// outcomes, goals, attack starts, zones and offside decisions.
#include <gtest/gtest.h>

#include "scenario.h"

namespace kickscope::analysis {
namespace {

using scenario::Scenario;
using scenario::ScenarioOptions;
using scenario::ScriptRobot;

/// Yellow attacks +x (blue defends +x). Y1 at (0.5, 0), Y2 at (2.0, 1.2), blue keeper B0 on its goal line,
/// B1 and B2 defenders.
Scenario base_scenario(ScenarioOptions options = {}) {
  Scenario s(options);
  s.robots = {{TeamColor::kYellow, 1, Vec2(0.5, 0.0)},
              {TeamColor::kYellow, 2, Vec2(2.0, 1.2)},
              {TeamColor::kBlue, 0, Vec2(4.4, 0.0)},
              {TeamColor::kBlue, 1, Vec2(3.0, -1.5)},
              {TeamColor::kBlue, 2, Vec2(1.0, -2.5)}};
  s.blue_keeper = 0;
  return s;
}

TEST(events_test, kick_is_found_with_kicker_and_speed) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.give_ball(0, Vec2(2.0, 1.2));
  s.run(a, 0.2);
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(2.0, 1.2), 4.0);
  s.run(a, 1.5);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.kicks.size(), 1u);
  const Kick& k = r.kicks[0];
  EXPECT_EQ(k.team, TeamColor::kYellow);
  EXPECT_EQ(k.robot_id, 1u);
  EXPECT_NEAR(k.speed_mps, 4.0, 0.25);
  EXPECT_NEAR(k.t_s, 1000.0 + 0.7, 0.04);
  EXPECT_LT((k.pos_m - Vec2(0.5, 0.0)).norm(), 0.15);
  EXPECT_FALSE(k.chipped);
}

TEST(events_test, the_kicker_is_the_robot_with_the_ball_at_its_front_not_the_nearest) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.headings_rad.assign(s.robots.size(), std::nullopt);
  s.headings_rad[0] = 0.0;  // Y1 faces +x
  s.give_ball(0, Vec2(2.0, 0.0));
  // B2 contests the ball side-on, a little nearer to it than the kicker.
  s.robots[4].pos_m = Vec2(0.64, -0.10);
  s.headings_rad[4] = 1.57;
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(2.0, 0.0), 4.0);
  s.run(a, 1.0);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.kicks.size(), 1u);
  EXPECT_EQ(r.kicks[0].team, TeamColor::kYellow);
  EXPECT_EQ(r.kicks[0].robot_id, 1u);
}

TEST(events_test, a_kick_from_the_boundary_wall_is_no_kick_and_without_a_boundary_none_is_known) {
  // Y1 faces +x with the ball at its front and kicks it along +x. Division B: the wall is 0.7 m beyond the touch
  // line (y = 3.7 m), where it changes the ball's motion within the fits; a geometry whose boundary width is 0 (a
  // log that sends none) names no wall, and a kick from its touch line (y = 3.0 m) counts.
  struct Case {
    const char* name;
    double robot_y_m;
    double boundary_m;
    size_t kicks;
  };
  for (const Case& c : {Case{"in the field", 0.0, 0.7, 1}, Case{"at the wall", 3.7 - 0.0215 - 0.01, 0.7, 0},
                        Case{"at the line, no boundary", 3.0 - 0.0215 - 0.01, 0.0, 1}}) {
    AnalysisConfig cfg;
    MatchAnalyzer a(cfg);
    Scenario s = base_scenario();
    s.field.boundary_width_m = s.field.boundary_goal_line_m = c.boundary_m;
    s.headings_rad.assign(s.robots.size(), std::nullopt);
    s.headings_rad[0] = 0.0;
    if (c.robot_y_m != 0.0) s.robots[0].pos_m = Vec2(0.5, c.robot_y_m);
    s.give_ball(0, s.robots[0].pos_m + Vec2(1.0, 0.0));
    s.referee(Command::kForceStart);
    s.run(a, 0.5);
    s.kick(s.robots[0].pos_m + Vec2(2.0, 0.0), 3.0);
    s.run(a, 1.0);
    EXPECT_EQ(a.finish().kicks.size(), c.kicks) << c.name;
  }
}

TEST(events_test, a_ball_that_jumps_and_rests_away_from_any_robot_was_not_kicked) {
  // Y1 faces +x with the ball at its front; the ball is put 0.15 m farther on within one frame and rests there (a
  // ball moved by hand after a failed placement), as against a kick of the same first step that rolls on.
  for (const bool jump : {false, true}) {
    AnalysisConfig cfg;
    MatchAnalyzer a(cfg);
    Scenario s = base_scenario();
    s.headings_rad.assign(s.robots.size(), std::nullopt);
    s.headings_rad[0] = 0.0;
    s.give_ball(0, Vec2(2.0, 0.0));
    s.referee(Command::kForceStart);
    s.run(a, 0.5);
    if (jump) {
      s.ball_m += Vec2(0.15, 0.0);
    } else {
      s.kick(Vec2(2.0, 0.0), 5.0);
    }
    s.run(a, 1.0);
    const MatchResult r = a.finish();
    EXPECT_EQ(r.kicks.size(), jump ? 0u : 1u) << "jump: " << jump;
  }
}

TEST(events_test, shot_blocked_within_two_frames_is_a_shot) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.robots[1].pos_m = Vec2(3.0, 0.4);
  s.headings_rad.assign(s.robots.size(), std::nullopt);
  s.headings_rad[1] = std::atan2(-0.4, 1.5);  // Y2 faces the goal centre
  s.give_ball(1, Vec2(4.5, 0.0));
  // Y1 stands 0.33 m in front of Y2 and stops the shot after 0.115 m, within the second camera frame.
  s.robots[0].pos_m = s.robots[1].pos_m + 0.33 * Vec2(1.5, -0.4).normalized();
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(4.5, 0.0), 5.5, 0.0);
  s.run(a, 1.0);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.shots.size(), 1u);
  const Kick& k = r.kicks[r.shots[0].kick];
  EXPECT_EQ(k.robot_id, 2u);
  EXPECT_TRUE(k.blocked);
  EXPECT_GE(k.speed_mps, 3.0);
  EXPECT_EQ(r.shots[0].outcome, ShotOutcome::kMissed);  // a teammate stopped it
  EXPECT_TRUE(r.passes.empty());
}

TEST(events_test, a_pass_stopped_by_an_opponent_within_one_frame_is_the_kickers_kick) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.headings_rad.assign(s.robots.size(), 0.0);
  s.headings_rad[4] = std::acos(-1.0);  // B2 faces Y1
  s.give_ball(0, Vec2(2.0, 0.0));       // Y1 faces +x, the ball at its front
  // B2 stands 0.27 m in front of Y1: the kicked ball meets it after 0.055 m, within the next camera frame, and
  // stops there (one step of the kick, then a ball at rest: no fit after the kick shows it).
  s.robots[4].pos_m = Vec2(0.77, 0.0);
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(2.0, 0.0), 3.5, 0.0);
  s.run(a, 1.0);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.kicks.size(), 1u);
  const Kick& k = r.kicks[0];
  EXPECT_EQ(k.team, TeamColor::kYellow);
  EXPECT_EQ(k.robot_id, 1u);
  EXPECT_TRUE(k.blocked);
  EXPECT_NEAR(k.t_s, 1000.5, 0.04);
  EXPECT_GE(k.speed_mps, 2.0);  // one step: a lower bound
}

TEST(events_test, a_shot_turned_at_once_by_an_opponent_at_the_ball_is_the_kickers_and_a_contest_is_nobodys) {
  // Y1 faces the goal (+x) with the ball at its front; B2 faces the ball from 30 degrees to Y1's right. Y1 shoots
  // and B2's hull turns the ball at once: it leaves at 5.5 m/s, 45 degrees off Y1's heading, away from B2. With
  // B2's hull 2 cm from the ball (not touching it) only Y1 held the ball: Y1's shot, along its heading. With B2
  // touching the ball at its front, both held it and either may have kicked: no one is credited.
  struct Case {
    const char* name;
    double b2_from_ball_m;
    size_t kicks;
  };
  for (const Case& c : {Case{"opponent 1.5 cm off the ball", 0.126, 1}, Case{"opponent touching it", 0.105, 0}}) {
    AnalysisConfig cfg;
    MatchAnalyzer a(cfg);
    Scenario s = base_scenario();
    s.headings_rad.assign(s.robots.size(), std::nullopt);
    s.headings_rad[0] = 0.0;
    s.give_ball(0, Vec2(2.0, 0.0));
    const double side = -30.0 * std::acos(-1.0) / 180.0;
    s.robots[4].pos_m = s.ball_m + c.b2_from_ball_m * Vec2(std::cos(side), std::sin(side));
    s.headings_rad[4] = side + std::acos(-1.0);  // B2 faces the ball
    s.referee(Command::kForceStart);
    s.run(a, 0.5);
    s.kick(s.ball_m + Vec2(1.0, 1.0), 5.5, 1.0);
    s.run(a, 1.0);
    const MatchResult r = a.finish();
    ASSERT_EQ(r.kicks.size(), c.kicks) << c.name;
    if (c.kicks == 0) continue;
    const Kick& k = r.kicks[0];
    EXPECT_EQ(k.team, TeamColor::kYellow);
    EXPECT_EQ(k.robot_id, 1u);
    EXPECT_TRUE(k.blocked);
    EXPECT_NEAR(k.dir.x(), 1.0, 1e-6);  // along the heading
    EXPECT_GE(k.speed_mps, 5.0);
    EXPECT_EQ(r.shots.size(), 1u);
  }
}

TEST(events_test, a_ball_squeezed_out_between_two_robots_is_no_kick) {
  // Y1 drives at 1.2 m/s (+x) with the ball at its front into the corner of B2, which stands at the ball's side
  // (touching it, 0.11 m from its centre): their gap closes at about 0.9 m/s. The ball leaves along Y1's heading
  // at 2.4 m/s, 1.2 m/s faster than Y1: no more than two hulls closing at that speed can give it ((1 + 0.8)
  // times the closing speed plus 0.8), so no kick; at 5.5 m/s it is Y1's kick.
  for (const double speed_mps : {2.4, 5.5}) {
    AnalysisConfig cfg;
    MatchAnalyzer a(cfg);
    Scenario s = base_scenario();
    s.headings_rad.assign(s.robots.size(), std::nullopt);
    s.headings_rad[0] = 0.0;
    s.headings_rad[4] = 0.5 * std::acos(-1.0);  // B2 faces +y
    s.robots[4].pos_m = Vec2(0.23, -0.108);
    s.referee(Command::kForceStart);
    const double step_m = 1.2 / 60.0;
    for (int i = 0; i <= 40; ++i) {
      s.robots[0].pos_m = Vec2(0.1 + (i - 20) * step_m, 0.0);
      if (i < 20) s.ball_m = s.robots[0].pos_m + Vec2(0.11, 0.0);
      if (i == 20) s.kick(s.ball_m + Vec2(1.0, 0.0), speed_mps, 1.0);
      s.run(a, 1.0 / 60.0);
    }
    s.run(a, 0.5);
    const MatchResult r = a.finish();
    ASSERT_EQ(r.kicks.size(), speed_mps > 5.0 ? 1u : 0u) << speed_mps << " m/s";
    if (!r.kicks.empty()) {
      EXPECT_EQ(r.kicks[0].robot_id, 1u);
    }
  }
}

TEST(events_test, completed_pass_and_interception) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.give_ball(0, Vec2(2.0, 1.2));
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(2.0, 1.2), 3.5);  // Y1 -> Y2
  s.run(a, 1.5);
  s.robots[4].pos_m = Vec2(1.25, 0.6);  // B2 steps into the lane back to Y1
  s.run(a, 0.2);
  s.kick(Vec2(0.5, 0.0), 3.0);  // Y2 -> Y1: intercepted by B2
  s.run(a, 2.0);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.kicks.size(), 2u);
  ASSERT_EQ(r.passes.size(), 2u);
  EXPECT_EQ(r.passes[0].outcome, PassOutcome::kCompleted);
  EXPECT_EQ(r.passes[0].receiver_id, 2u);
  EXPECT_EQ(r.passes[1].outcome, PassOutcome::kIntercepted);
  EXPECT_EQ(r.passes[1].receiver_team, TeamColor::kBlue);
  EXPECT_EQ(r.passes[1].receiver_id, 2u);
  EXPECT_EQ(r.passes[1].intended_receiver_id, 1u);
  EXPECT_TRUE(r.shots.empty());
  // Possession: yellow from the force start, then blue won the ball at B2.
  ASSERT_GE(r.possessions.size(), 2u);
  EXPECT_EQ(r.possessions[0].team, TeamColor::kYellow);
  EXPECT_EQ(r.possessions[0].cause, StartCause::kForceStart);
  EXPECT_EQ(r.possessions[1].team, TeamColor::kBlue);
  EXPECT_EQ(r.possessions[1].cause, StartCause::kWon);
  EXPECT_LT((r.possessions[1].start_pos_m - Vec2(1.25, 0.6)).norm(), 0.2);
}

TEST(events_test, ball_rolling_past_an_opponent_does_not_change_possession) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  // B2 stands 0.13 m beside the pass line: inside the touch distance, but the ball is not deflected.
  const Vec2 dir = Vec2(1.5, 1.2).normalized();
  s.robots[4].pos_m = Vec2(0.5, 0.0) + dir * 1.0 + Vec2(-dir.y(), dir.x()) * 0.13;
  s.give_ball(0, Vec2(2.0, 1.2));
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(2.0, 1.2), 4.0);
  s.run(a, 1.5);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.passes.size(), 1u);
  EXPECT_EQ(r.passes[0].outcome, PassOutcome::kCompleted);
  ASSERT_EQ(r.possessions.size(), 1u);
  EXPECT_EQ(r.possessions[0].team, TeamColor::kYellow);
}

TEST(events_test, stoppage_ends_possession_and_kicks_in_stoppage_are_not_passes) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.give_ball(0, Vec2(2.0, 1.2));
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.referee(Command::kStop);
  s.run(a, 0.2);
  s.kick(Vec2(2.0, 1.2), 3.5);  // during STOP (ball placement, say)
  s.run(a, 1.5);
  const MatchResult r = a.finish();
  EXPECT_EQ(r.kicks.size(), 1u);
  EXPECT_TRUE(r.passes.empty());
  ASSERT_EQ(r.possessions.size(), 1u);
  EXPECT_EQ(r.possessions[0].end, EndCause::kStoppage);
}

TEST(events_test, shot_saved_by_goalkeeper_and_blocked_by_defender) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.robots[1].pos_m = Vec2(3.0, 0.4);  // Y2 shoots from close range
  s.give_ball(1, Vec2(4.5, 0.0));
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(4.5, 0.0), 5.0);  // straight at the keeper B0
  s.run(a, 1.0);
  s.give_ball(1, Vec2(4.5, -0.3));
  s.robots[3].pos_m = Vec2(3.9, -0.02);  // B1 steps into the path
  s.run(a, 0.5);
  s.kick(Vec2(4.5, -0.3), 5.0);
  s.run(a, 1.0);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.shots.size(), 2u);
  EXPECT_EQ(r.shots[0].outcome, ShotOutcome::kSaved);
  EXPECT_EQ(r.shots[1].outcome, ShotOutcome::kBlocked);
  EXPECT_EQ(r.shots[0].zone, (Zone{Third::kAttacking, Lane::kCenter, false}));
  EXPECT_EQ(zone_name(r.shots[0].zone), "AT-Center");
}

TEST(events_test, goal_from_score_matched_to_the_shot) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.robots[2].pos_m = Vec2(4.4, 1.5);   // keeper out of position
  s.robots[1].pos_m = Vec2(3.7, -1.1);  // Y2 in the near band, right lane
  s.give_ball(1, Vec2(4.5, 0.2));
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(Vec2(4.5, 0.2), 5.0);
  s.run(a, 1.0);
  s.referee(Command::kStop);
  s.score(TeamColor::kYellow);
  s.run(a, 0.5);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.goals.size(), 1u);
  EXPECT_EQ(r.goals[0].team, TeamColor::kYellow);
  ASSERT_TRUE(r.goals[0].kick);
  ASSERT_EQ(r.shots.size(), 1u);
  EXPECT_EQ(r.shots[0].outcome, ShotOutcome::kGoal);
  EXPECT_EQ(zone_name(r.shots[0].zone), "AT-Near-Right");
  EXPECT_EQ(r.info.yellow_score, 1u);
  // The phase reached the attacking third and ended in a shot: one attack start, at the force start.
  ASSERT_EQ(r.attack_starts.size(), 1u);
  EXPECT_EQ(r.attack_starts[0].cause, StartCause::kForceStart);
  EXPECT_LT((r.attack_starts[0].pos_m - Vec2(3.7, -1.1)).norm(), 0.2);
}

TEST(events_test, revoked_goal_is_marked) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.run(a, 0.2);
  s.score(TeamColor::kBlue);
  s.run(a, 0.2);
  s.blue_score = 0;
  s.score(TeamColor::kYellow);  // sends blue 0 (revoked) and yellow 1
  s.run(a, 0.2);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.goals.size(), 2u);
  EXPECT_EQ(r.goals[0].team, TeamColor::kBlue);
  EXPECT_TRUE(r.goals[0].revoked);
  EXPECT_EQ(r.goals[1].team, TeamColor::kYellow);
  EXPECT_FALSE(r.goals[1].revoked);
}

TEST(events_test, free_kick_starts_an_attack_at_the_ball) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.robots[0].pos_m = Vec2(-1.0, 0.5);
  s.robots[1].pos_m = Vec2(2.0, 0.5);
  s.give_ball(0, Vec2(2.0, 0.5));
  s.referee(Command::kStop);
  s.run(a, 0.5);
  s.referee(Command::kDirectFreeYellow);
  s.run(a, 0.3);
  s.kick(Vec2(2.0, 0.5), 4.0);  // into the attacking third (x > 1.5)
  s.run(a, 1.5);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.attack_starts.size(), 1u);
  EXPECT_EQ(r.attack_starts[0].cause, StartCause::kFreeKick);
  EXPECT_EQ(r.attack_starts[0].team, TeamColor::kYellow);
  EXPECT_LT((r.attack_starts[0].pos_m - Vec2(-0.89, 0.5)).norm(), 0.05);
  EXPECT_EQ(zone_name(r.attack_starts[0].zone), "MT-Center");
}

TEST(events_test, offside_decisions) {
  AnalysisConfig cfg;
  // Defenders (blue, defending +x): keeper at 4.4, B1 at 3.0, B2 at 1.0. Second-rearmost: B1 at x = 3.0.
  for (const double receiver_x : {3.4, 2.6}) {
    MatchAnalyzer a(cfg);
    Scenario s = base_scenario();
    s.robots[1].pos_m = Vec2(receiver_x, 1.5);
    s.give_ball(0, s.robots[1].pos_m);
    s.referee(Command::kForceStart);
    s.run(a, 0.5);
    s.kick(s.robots[1].pos_m, 4.5);
    s.run(a, 1.5);
    const MatchResult r = a.finish();
    ASSERT_EQ(r.passes.size(), 1u) << receiver_x;
    ASSERT_TRUE(r.passes[0].offside) << receiver_x;
    const OffsideDecision& od = *r.passes[0].offside;
    EXPECT_NEAR(od.line_x_m, 3.0, 0.02);
    EXPECT_NEAR(od.receiver_x_m, receiver_x, 0.02);
    EXPECT_EQ(od.offside, receiver_x > 3.0) << receiver_x;
  }
}

TEST(events_test, receiver_behind_the_ball_or_in_own_half_is_not_offside) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  // Two defenders far back in their own half: the line is at -1.0; receiver in its own half at -0.5.
  s.robots = {{TeamColor::kYellow, 1, Vec2(-2.0, 0.0)},
              {TeamColor::kYellow, 2, Vec2(-0.5, 1.5)},
              {TeamColor::kBlue, 0, Vec2(-1.0, -2.0)},
              {TeamColor::kBlue, 1, Vec2(-1.5, -2.5)}};
  s.give_ball(0, s.robots[1].pos_m);
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(s.robots[1].pos_m, 4.0);
  s.run(a, 1.5);
  const MatchResult r = a.finish();
  ASSERT_EQ(r.passes.size(), 1u);
  ASSERT_TRUE(r.passes[0].offside);
  EXPECT_NEAR(r.passes[0].offside->line_x_m, -1.5, 0.02);
  EXPECT_FALSE(r.passes[0].offside->offside);
}

TEST(events_test, offside_line_is_sampled_during_running_play_only) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s = base_scenario();
  s.referee(Command::kStop);
  s.run(a, 1.0);
  s.referee(Command::kForceStart);
  s.run(a, 1.0);
  const MatchResult r = a.finish();
  size_t blue = 0;
  for (const auto& o : r.offside_samples) {
    EXPECT_GE(o.t_s, 1001.0);
    if (o.defending == TeamColor::kBlue) {
      ++blue;
      EXPECT_NEAR(o.line_x_m, 3.0, 0.02);
    }
  }
  EXPECT_NEAR(static_cast<double>(blue), 10.0, 1.0);  // 10 Hz for one second
}

TEST(events_test, zones_follow_the_attack_direction) {
  const FieldGeometry f = ssl_2024::division_b();
  EXPECT_EQ(zone_name(zone_of(f, Vec2(4.0, 0.2), 1)), "AT-Near-Center");
  EXPECT_EQ(zone_name(zone_of(f, Vec2(-4.0, -0.2), -1)), "AT-Near-Center");
  EXPECT_EQ(zone_name(zone_of(f, Vec2(2.0, 2.0), 1)), "AT-Left");
  EXPECT_EQ(zone_name(zone_of(f, Vec2(2.0, 2.0), -1)), "DT-Right");
  EXPECT_EQ(zone_name(zone_of(f, Vec2(0.0, -1.2), 1)), "MT-Right");
}

}  // namespace
}  // namespace kickscope::analysis
