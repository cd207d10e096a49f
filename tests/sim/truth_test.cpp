// The ground-truth recorder's shot and kick lines: the shot definition of docs/analysis.md ("Ground truth")
// applied to hand-made kicks, with the outcome wide for shots past a post and out beside the goal, and smothered
// kicks, shots deflected into the goal by a defender, and shots by their path whatever the kicker meant.
#include "kickscope/sim/truth.h"

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kickscope::sim {
namespace {

using Json = nlohmann::json;

/// A yellow shot from (2.5, 0) towards the goal at x = +4.5 (posts at y = +-0.5) with velocity `vel_mps`.
KickInfo shot_at(double t_s, const Vec2& vel_mps) {
  KickInfo k;
  k.t_s = t_s;
  k.team = TeamColor::kYellow;
  k.robot = 1;
  k.pos_m = Vec2(2.5, 0.0);
  k.vel_mps = vel_mps;
  k.intent = KickIntent::kShot;
  k.attack_sign = 1;
  k.opponent_keeper = 0;
  return k;
}

/// The truth's lines of one `type` ("shot", "kick", "pass"), in order.
std::vector<Json> lines_of(const TruthRecorder& truth, const std::string& type) {
  std::vector<Json> lines;
  std::istringstream in(truth.to_jsonl());
  for (std::string line; std::getline(in, line);) {
    Json j = Json::parse(line);
    if (j.at("type") == type) lines.push_back(std::move(j));
  }
  return lines;
}

TEST(truth_test, a_shot_past_a_post_by_up_to_1_5_m_is_wide_unless_a_teammate_receives_it) {
  TruthRecorder truth(4.5, 1.0);
  truth.set_live(true);
  // Over 2 m to the goal line: (5, 2.5) crosses it at y = 1.0, 0.5 m past the post.
  truth.kick(shot_at(10.0, Vec2(5.0, 2.5)));
  truth.ball_stopped(11.0, Vec2(4.0, 0.8));
  truth.kick(shot_at(20.0, Vec2(5.0, 2.5)));
  truth.touch(20.4, TeamColor::kBlue, 0, Vec2(4.3, 0.9));  // the keeper reaches it: still wide
  truth.kick(shot_at(30.0, Vec2(5.0, 2.5)));
  truth.touch(30.3, TeamColor::kYellow, 2, Vec2(3.5, 0.5));  // a teammate receives it: no shot
  // (5, 6) crosses at y = 2.4, 1.9 m past the post: no shot.
  truth.kick(shot_at(40.0, Vec2(5.0, 6.0)));
  truth.ball_stopped(41.0, Vec2(4.0, 2.0));
  // (5, 0.5) crosses at y = 0.2, between the posts; out over the goal line beside the goal, or over a touch line.
  truth.kick(shot_at(50.0, Vec2(5.0, 0.5)));
  truth.ball_out(50.5, true, TeamColor::kYellow, Vec2(4.5, 0.6));
  truth.kick(shot_at(60.0, Vec2(5.0, 0.5)));
  truth.ball_out(60.5, false, TeamColor::kYellow, Vec2(4.0, 3.0));

  const std::vector<Json> shots = lines_of(truth, "shot");
  ASSERT_EQ(shots.size(), 6u);
  const char* outcomes[] = {"wide", "wide", "missed", "missed", "wide", "missed"};
  const bool aimed[] = {false, false, false, false, true, true};
  const bool aimed_wide[] = {true, true, false, false, false, false};
  for (size_t i = 0; i < shots.size(); ++i) {
    EXPECT_EQ(shots[i].at("outcome"), outcomes[i]) << shots[i].dump();
    EXPECT_EQ(shots[i].at("aimed"), aimed[i]) << shots[i].dump();
    EXPECT_EQ(shots[i].value("aimed_wide", false), aimed_wide[i]) << shots[i].dump();
  }
  EXPECT_DOUBLE_EQ(shots[0].at("goal_line_y").get<double>(), 1.0);
  EXPECT_EQ(truth.counts().shots, 6u);
  EXPECT_EQ(truth.counts().shots_on_target, 0u);  // the keeper's touch of a wide shot is no save
}

TEST(truth_test, a_kick_that_meets_another_robot_within_one_ball_diameter_is_smothered_whatever_its_intent) {
  TruthRecorder truth(4.5, 1.0);
  truth.set_live(true);
  KickInfo clear = shot_at(10.0, Vec2(-3.0, 1.0));
  clear.intent = KickIntent::kClear;
  truth.kick(clear);
  truth.touch(10.005, TeamColor::kBlue, 3, Vec2(2.47, 0.01));  // 0.032 m on: smothered
  KickInfo pass = shot_at(20.0, Vec2(-3.0, 1.0));
  pass.intent = KickIntent::kPass;
  truth.kick(pass);
  truth.touch(20.015, TeamColor::kBlue, 3, Vec2(2.452, 0.016));  // 0.0506 m on: a kick the camera sees
  const std::vector<Json> kicks = lines_of(truth, "kick"), passes = lines_of(truth, "pass");
  ASSERT_EQ(kicks.size(), 2u);
  EXPECT_TRUE(kicks[0].value("smothered", false)) << kicks[0].dump();
  EXPECT_FALSE(kicks[1].value("smothered", false)) << kicks[1].dump();
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_FALSE(passes[0].value("smothered", false)) << passes[0].dump();
}

TEST(truth_test, a_smothered_kick_deflected_on_past_the_robot_is_a_kick_and_one_stopped_or_sent_back_is_not) {
  TruthRecorder truth(4.5, 1.0);
  truth.set_live(true);
  const Vec2 kick_vel(-3.0, 1.0);
  auto kick_into_robot = [&](double t_s) {
    KickInfo pass = shot_at(t_s, kick_vel);
    pass.intent = KickIntent::kPass;
    truth.kick(pass);
    truth.touch(t_s + 0.005, TeamColor::kBlue, 3, Vec2(2.48, 0.01));  // 0.022 m on
  };
  kick_into_robot(10.0);  // glances off and goes on along the kick: a kick
  truth.ball_step(10.005, Vec2(-2.0, 2.0), false);
  truth.ball_step(10.010, Vec2(-2.5, 1.5), true);
  kick_into_robot(20.0);  // sent back at the kicker
  truth.ball_step(20.010, Vec2(1.8, -0.6), true);
  kick_into_robot(30.0);  // still at the robots after 45 ms (stopped or held there)
  truth.ball_step(30.040, Vec2(-3.0, 1.0), false);
  truth.ball_step(30.050, Vec2(-3.0, 1.0), true);
  const std::vector<Json> kicks = lines_of(truth, "kick"), passes = lines_of(truth, "pass");
  ASSERT_EQ(kicks.size(), 3u);
  ASSERT_EQ(passes.size(), 3u);
  EXPECT_FALSE(kicks[0].value("smothered", false)) << kicks[0].dump();
  EXPECT_FALSE(passes[0].value("smothered", false)) << passes[0].dump();
  EXPECT_TRUE(kicks[1].value("smothered", false)) << kicks[1].dump();
  EXPECT_TRUE(passes[1].value("smothered", false)) << passes[1].dump();
  EXPECT_TRUE(kicks[2].value("smothered", false)) << kicks[2].dump();
  EXPECT_TRUE(passes[2].value("smothered", false)) << passes[2].dump();
}

TEST(truth_test, a_kick_its_own_kickers_dribbler_catches_before_the_ball_left_is_smothered_and_only_that_one) {
  TruthRecorder truth(4.5, 1.0);
  truth.set_live(true);
  KickInfo pass = shot_at(10.0, Vec2(-2.5, 1.0));
  pass.intent = KickIntent::kPass;
  truth.kick(pass);
  truth.kicker_caught(TeamColor::kBlue, 1);    // another robot's dribbler: not this kick's kicker
  truth.kicker_caught(TeamColor::kYellow, 1);  // the kicker's, contact unbroken: the ball never left
  truth.kick(shot_at(10.4, Vec2(3.0, 0.0)));   // kicked again: the first kick resolves as retouched
  truth.touch(11.0, TeamColor::kBlue, 0, Vec2(4.4, 0.0));
  const std::vector<Json> kicks = lines_of(truth, "kick"), passes = lines_of(truth, "pass");
  ASSERT_EQ(kicks.size(), 2u);
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_TRUE(kicks[0].value("smothered", false)) << kicks[0].dump();
  EXPECT_TRUE(passes[0].value("smothered", false)) << passes[0].dump();
  EXPECT_EQ(passes[0].value("outcome", ""), "retouched");
  EXPECT_FALSE(kicks[1].value("smothered", false)) << kicks[1].dump();
}

TEST(truth_test, a_shot_a_defender_deflects_into_its_own_goal_scored_unless_its_team_touched_the_ball_since) {
  TruthRecorder truth(4.5, 1.0);
  truth.set_live(true);
  // Along the goal line, 12 m past the post there: no shot by its path; the keeper turns it in.
  truth.kick(shot_at(10.0, Vec2(0.1, -6.0)));
  truth.touch(10.3, TeamColor::kBlue, 0, Vec2(4.45, 0.45));
  truth.goal(10.35, TeamColor::kYellow, TeamColor::kYellow, 1, Vec2(4.52, 0.3), Vec2(2.5, 0.0));
  // At the goal, blocked by a defender; a teammate of the shooter touches the ball before it goes in.
  truth.kick(shot_at(20.0, Vec2(5.0, 0.5)));
  truth.touch(20.2, TeamColor::kBlue, 3, Vec2(3.5, 0.1));
  truth.touch(20.6, TeamColor::kYellow, 2, Vec2(3.9, 0.2));
  truth.goal(21.0, TeamColor::kYellow, TeamColor::kYellow, 1, Vec2(4.52, 0.1), Vec2(2.5, 0.0));
  const std::vector<Json> shots = lines_of(truth, "shot");
  ASSERT_EQ(shots.size(), 2u);
  EXPECT_EQ(shots[0].value("outcome", ""), "goal") << shots[0].dump();
  EXPECT_FALSE(shots[0].value("aimed", true));
  EXPECT_EQ(shots[1].value("outcome", ""), "blocked") << shots[1].dump();
  EXPECT_EQ(truth.counts().shots_on_target, 1u);
}

TEST(truth_test, a_shot_is_a_kick_whose_path_is_one_whatever_its_intent_and_fast_enough_to_arrive_at_3_m_s) {
  TruthRecorder truth(4.5, 1.0);
  truth.set_live(true);
  // Meant as a pass, but at the goal at 5 m/s: a shot the keeper saves, no pass.
  KickInfo pass = shot_at(10.0, Vec2(5.0, 0.0));
  pass.intent = KickIntent::kPass;
  pass.target_robot = 3;
  truth.kick(pass);
  truth.touch(10.4, TeamColor::kBlue, 0, Vec2(4.4, 0.0));
  // Meant as a clear, 1 m past the post, out over the goal line: a wide shot.
  KickInfo clear = shot_at(20.0, Vec2(5.0, 3.0));
  clear.intent = KickIntent::kClear;
  truth.kick(clear);
  truth.ball_out(20.5, true, TeamColor::kYellow, Vec2(4.5, 1.2));
  // Meant as a shot, at 2.5 m/s: 2 m on it arrives at 1.8 m/s, an attempt and no shot.
  truth.kick(shot_at(30.0, Vec2(2.5, 0.0)));
  truth.ball_stopped(32.0, Vec2(4.4, 0.0));
  const std::vector<Json> shots = lines_of(truth, "shot"), passes = lines_of(truth, "pass");
  ASSERT_EQ(shots.size(), 3u);
  EXPECT_EQ(shots[0].value("outcome", ""), "saved") << shots[0].dump();
  EXPECT_TRUE(shots[0].value("aimed", false));
  EXPECT_EQ(shots[1].value("outcome", ""), "wide") << shots[1].dump();
  EXPECT_TRUE(shots[1].value("aimed_wide", false));
  EXPECT_FALSE(shots[2].value("aimed", true)) << shots[2].dump();
  EXPECT_EQ(shots[2].value("outcome", ""), "missed");
  EXPECT_TRUE(passes.empty()) << passes[0].dump();
}

}  // namespace
}  // namespace kickscope::sim
