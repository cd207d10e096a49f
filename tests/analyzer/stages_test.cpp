// The event stages of stages.h one by one on small hand-built raw events, each with its exact expected output, and
// analyze() composing them.
#include "kickscope/analyzer/stages.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

namespace kickscope::analysis {
namespace {

const FieldGeometry kField = ssl_2024::division_b();  // 9 x 6 m, goals 1 m wide, defense areas 1 x 2 m

Kick kick_at(double t_s, TeamColor team, std::optional<uint32_t> id, const Vec2& pos_m, const Vec2& dir,
             double speed_mps, std::vector<RobotSnapshot> robots = {}) {
  Kick k;
  k.t_s = t_s;
  k.team = team;
  k.robot_id = id;
  k.pos_m = pos_m;
  k.dir = dir.normalized();
  k.speed_mps = speed_mps;
  k.robots = std::move(robots);
  return k;
}

RefereeCommandEvent command_at(double t_s, Command command, TeamColor team = TeamColor::kUnknown,
                               std::optional<Vec2> ball_pos_m = std::nullopt) {
  RefereeCommandEvent c;
  c.t_s = t_s;
  c.command = command;
  c.team = team;
  c.ball_pos_m = ball_pos_m;
  return c;
}

Contact contact_at(double t_s, TeamColor team, uint32_t id, const Vec2& pos_m, bool strong = true) {
  return Contact{t_s, t_s, team, id, pos_m, strong, std::nullopt};
}

Possession phase(TeamColor team, double t_start_s, double t_end_s, const Vec2& start_pos_m, StartCause cause,
                 EndCause end, bool reached_attacking_third = false, bool ended_in_shot = false) {
  return Possession{team, t_start_s, t_end_s, start_pos_m, cause, end, reached_attacking_third, ended_in_shot};
}

/// Yellow attacks +x, blue -x for the whole match (no referee sides).
RawEvents yellow_attacks_positive() {
  RawEvents raw;
  raw.inferred_blue_on_positive_half = true;
  return raw;
}

TEST(stages_test, orient_kicks_gives_each_kick_its_teams_attack_direction_at_the_kick) {
  RawEvents raw;
  raw.sides = {{100.0, false}, {300.0, true}};  // blue at -x (attacks +x) from the start, at +x from 300 s
  raw.kicks = {kick_at(50.0, TeamColor::kYellow, 1, Vec2(0, 0), Vec2(1, 0), 3.0),
               kick_at(150.0, TeamColor::kBlue, 2, Vec2(0, 0), Vec2(1, 0), 3.0),
               kick_at(350.0, TeamColor::kYellow, 1, Vec2(0, 0), Vec2(1, 0), 3.0),
               kick_at(350.0, TeamColor::kBlue, 2, Vec2(0, 0), Vec2(1, 0), 3.0),
               kick_at(150.0, TeamColor::kUnknown, std::nullopt, Vec2(0, 0), Vec2(1, 0), 3.0)};
  raw.kicks[4].attack_dir = -1;
  const std::vector<Kick> kicks = orient_kicks(raw);
  ASSERT_EQ(kicks.size(), 5u);
  EXPECT_EQ(kicks[0].attack_dir, -1);  // before the first change: by that change
  EXPECT_EQ(kicks[1].attack_dir, 1);
  EXPECT_EQ(kicks[2].attack_dir, 1);
  EXPECT_EQ(kicks[3].attack_dir, -1);
  EXPECT_EQ(kicks[4].attack_dir, -1);  // no team: unchanged
  EXPECT_EQ(raw.kicks[1].attack_dir, 1);
  EXPECT_EQ(raw.kicks[3].attack_dir, 1);  // the input is not changed
  Kick expected = raw.kicks[3];
  expected.attack_dir = -1;
  EXPECT_EQ(kicks[3], expected);  // nothing else changes
}

TEST(stages_test, attack_dir_without_sides_changes_uses_the_inferred_sides) {
  RawEvents raw;
  raw.inferred_blue_on_positive_half = true;
  EXPECT_EQ(attack_dir(raw, TeamColor::kBlue, 10.0), -1);
  EXPECT_EQ(attack_dir(raw, TeamColor::kYellow, 10.0), 1);
  raw.inferred_blue_on_positive_half = false;
  EXPECT_EQ(attack_dir(raw, TeamColor::kBlue, 10.0), 1);
  EXPECT_EQ(attack_dir(raw, TeamColor::kYellow, 10.0), -1);
}

TEST(stages_test, collect_contacts_keeps_touches_and_kicks_in_running_play_in_time_order) {
  RawEvents raw;
  raw.have_referee = true;
  raw.commands = {command_at(0.0, Command::kStop), command_at(10.0, Command::kForceStart),
                  command_at(50.0, Command::kStop)};
  raw.touches = {Touch{5.0, 5.5, TeamColor::kBlue, 4, Vec2(1, 1), true},           // play stopped
                 Touch{30.0, 30.2, TeamColor::kBlue, 4, Vec2(3, 0), false},        // long enough to be strong
                 Touch{12.0, 12.05, TeamColor::kYellow, 2, Vec2(2, 0), false},     // brief: weak
                 Touch{20.0, 20.05, TeamColor::kBlue, 5, Vec2(2, 2), true}};       // controlled: strong
  raw.kicks = {kick_at(60.0, TeamColor::kYellow, 1, Vec2(0, 0), Vec2(1, 0), 3.0),  // play stopped
               kick_at(15.0, TeamColor::kYellow, 3, Vec2(1, 0), Vec2(1, 0), 3.0),
               kick_at(16.0, TeamColor::kUnknown, std::nullopt, Vec2(1, 0), Vec2(1, 0), 3.0)};
  const std::vector<Contact> expected = {
      Contact{12.0, 12.05, TeamColor::kYellow, 2, Vec2(2, 0), false, std::nullopt},
      Contact{15.0, 15.0, TeamColor::kYellow, 3, Vec2(1, 0), true, 1},
      Contact{20.0, 20.05, TeamColor::kBlue, 5, Vec2(2, 2), true, std::nullopt},
      Contact{30.0, 30.2, TeamColor::kBlue, 4, Vec2(3, 0), true, std::nullopt},
  };
  EXPECT_EQ(collect_contacts(raw, EventConfig{}), expected);
}

TEST(stages_test, match_goals_credits_the_teams_last_kick_before_the_ball_went_in) {
  RawEvents raw = yellow_attacks_positive();
  raw.kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(1, 0), Vec2(1, 0), 4.0),
               kick_at(17.0, TeamColor::kYellow, 2, Vec2(3, 0.5), Vec2(1, 0), 5.0),
               kick_at(17.5, TeamColor::kBlue, 1, Vec2(3.5, 0.5), Vec2(1, 0), 2.0),
               kick_at(19.0, TeamColor::kYellow, 2, Vec2(0, 0), Vec2(1, 0), 2.0)};  // after the ball went in
  raw.outs = {BallOut{18.0, Vec2(4.5, 0.2), 1, true}};
  raw.scores = {ScoreChange{20.0, TeamColor::kYellow, 1}};
  const std::vector<Goal> goals = match_goals(raw, EventConfig{});
  const std::vector<Goal> expected = {Goal{20.0, TeamColor::kYellow, 1, Vec2(3, 0.5), false}};
  EXPECT_EQ(goals, expected);
}

TEST(stages_test, match_goals_credits_no_kick_whose_ball_its_team_touched_again_before_it_went_in) {
  RawEvents raw = yellow_attacks_positive();
  raw.kicks = {kick_at(17.0, TeamColor::kYellow, 2, Vec2(3, 0.5), Vec2(1, 0), 5.0),
               kick_at(57.0, TeamColor::kYellow, 2, Vec2(3, 0.5), Vec2(1, 0), 5.0)};
  raw.touches = {Touch{17.1, 17.12, TeamColor::kYellow, 2, Vec2(3.1, 0.5), false},  // its own kick's contact
                 Touch{17.4, 17.45, TeamColor::kBlue, 0, Vec2(4.3, 0.3), false},    // the keeper deflects it in
                 Touch{57.3, 57.8, TeamColor::kBlue, 3, Vec2(3.8, 0.4), true},      // intercepted ...
                 Touch{58.5, 58.7, TeamColor::kYellow, 4, Vec2(3.9, 0.2), false}};  // ... and pushed in
  raw.outs = {BallOut{17.6, Vec2(4.5, 0.2), 1, true}, BallOut{59.0, Vec2(4.5, 0.1), 1, true}};
  raw.scores = {ScoreChange{18.0, TeamColor::kYellow, 1}, ScoreChange{60.0, TeamColor::kYellow, 1}};
  const std::vector<Goal> goals = match_goals(raw, EventConfig{});
  const std::vector<Goal> expected = {Goal{18.0, TeamColor::kYellow, 0, Vec2(3, 0.5), false},
                                      Goal{60.0, TeamColor::kYellow, std::nullopt, std::nullopt, false}};
  EXPECT_EQ(goals, expected);
}

TEST(stages_test, match_goals_takes_the_kick_nearest_the_goal_events_kick_location_and_revokes_on_a_decrement) {
  RawEvents raw = yellow_attacks_positive();
  raw.kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(1, 0), Vec2(1, 0), 4.0),
               kick_at(17.0, TeamColor::kYellow, 2, Vec2(3, 0.5), Vec2(1, 0), 5.0)};
  GameEvent ge;
  ge.type = GameEventType::kGoal;
  ge.by_team = TeamColor::kYellow;
  ge.kick_location_m = Vec2(1.1, 0.1);
  raw.game_events = {GameEventRecord{20.5, ge}};
  raw.scores = {ScoreChange{20.0, TeamColor::kYellow, 1}, ScoreChange{40.0, TeamColor::kBlue, 1},
                ScoreChange{60.0, TeamColor::kYellow, -1}};
  const std::vector<Goal> goals = match_goals(raw, EventConfig{});
  const std::vector<Goal> expected = {Goal{20.0, TeamColor::kYellow, 0, Vec2(1.1, 0.1), true},
                                      Goal{40.0, TeamColor::kBlue, std::nullopt, std::nullopt, false}};
  EXPECT_EQ(goals, expected);
}

TEST(stages_test, classify_kicks_makes_shots_with_outcomes_and_passes_and_drops_kicks_to_nobody) {
  RawEvents raw = yellow_attacks_positive();
  raw.goalkeepers = {GoalkeeperChange{0.0, TeamColor::kBlue, 0}};
  const std::vector<RobotSnapshot> robots = {{TeamColor::kYellow, 1, Vec2(0, 0), Vec2::Zero()},
                                             {TeamColor::kYellow, 2, Vec2(0, 2), Vec2::Zero()}};
  const std::vector<Kick> kicks = {
      kick_at(10.0, TeamColor::kYellow, 1, Vec2(3.0, 0), Vec2(1, 0), 5.0),          // into the goal, scored
      kick_at(20.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0), 5.0),          // on target, the keeper holds it
      kick_at(25.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.1), 5.0),        // on target, a defender blocks it
      kick_at(30.0, TeamColor::kYellow, 1, Vec2(0, 0), Vec2(0, 1), 3.0, robots),    // to Y2, received
      kick_at(40.0, TeamColor::kYellow, 1, Vec2(0, 0), Vec2(0, 1), 3.0, robots),    // to Y2, intercepted
      kick_at(50.0, TeamColor::kYellow, 1, Vec2(0, 0), Vec2(0, -1), 3.0, robots)};  // to nobody
  const std::vector<Contact> contacts = {
      contact_at(20.3, TeamColor::kBlue, 0, Vec2(4.4, 0)), contact_at(25.2, TeamColor::kBlue, 3, Vec2(3.5, 0.1)),
      contact_at(30.8, TeamColor::kYellow, 2, Vec2(0, 1.9)), contact_at(40.4, TeamColor::kBlue, 4, Vec2(0.1, 1.0))};
  const std::vector<Goal> goals = {Goal{11.0, TeamColor::kYellow, 0, Vec2(3.0, 0), false}};
  const KickClassification out = classify_kicks(kicks, contacts, goals, raw, kField, EventConfig{});

  const Zone at_center{Third::kAttacking, Lane::kCenter, false};
  const std::vector<Shot> shots = {
      Shot{0, TeamColor::kYellow, 1, 10.0, Vec2(3.0, 0), 5.0, ShotOutcome::kGoal, at_center},
      Shot{1, TeamColor::kYellow, 1, 20.0, Vec2(2.5, 0), 5.0, ShotOutcome::kSaved, at_center},
      Shot{2, TeamColor::kYellow, 1, 25.0, Vec2(2.5, 0), 5.0, ShotOutcome::kBlocked, at_center}};
  EXPECT_EQ(out.shots, shots);
  const std::vector<Pass> passes = {Pass{3, TeamColor::kYellow, 1, PassOutcome::kCompleted, TeamColor::kYellow, 2, 2,
                                         30.8, Vec2(0, 1.9), std::nullopt},
                                    Pass{4, TeamColor::kYellow, 1, PassOutcome::kIntercepted, TeamColor::kBlue, 4, 2,
                                         40.4, Vec2(0.1, 1.0), std::nullopt}};
  EXPECT_EQ(out.passes, passes);
}

TEST(stages_test, classify_kicks_a_shot_kicked_into_a_defender_touching_the_ball_is_blocked_by_it) {
  RawEvents raw = yellow_attacks_positive();
  raw.goalkeepers = {GoalkeeperChange{0.0, TeamColor::kBlue, 0}};
  // At the goal; the ball then leaves over the goal line beside the post, touched by nobody after the onset.
  const std::vector<Kick> kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.2), 5.0),
                                   kick_at(20.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.2), 5.0)};
  const std::vector<Contact> contacts = {
      Contact{9.6, 10.0, TeamColor::kBlue, 5, Vec2(2.6, 0.1), true, std::nullopt},    // lasted to the onset
      Contact{19.6, 19.9, TeamColor::kBlue, 5, Vec2(2.6, 0.1), true, std::nullopt}};  // ended a frame before
  raw.outs = {BallOut{10.5, Vec2(4.5, 0.6), 1, false}, BallOut{20.5, Vec2(4.5, 0.6), 1, false}};
  const KickClassification out = classify_kicks(kicks, contacts, {}, raw, kField, EventConfig{});
  const Zone at_center{Third::kAttacking, Lane::kCenter, false};
  const std::vector<Shot> shots = {
      Shot{0, TeamColor::kYellow, 1, 10.0, Vec2(2.5, 0), 5.0, ShotOutcome::kBlocked, at_center},
      Shot{1, TeamColor::kYellow, 1, 20.0, Vec2(2.5, 0), 5.0, ShotOutcome::kWide, at_center}};
  EXPECT_EQ(out.shots, shots);
}

TEST(stages_test, classify_kicks_a_kick_past_a_post_by_up_to_the_wide_margin_is_a_wide_shot_unless_a_teammate_gets_it) {
  RawEvents raw = yellow_attacks_positive();
  raw.goalkeepers = {GoalkeeperChange{0.0, TeamColor::kBlue, 0}};
  // From (2.5, 0) the goal line x = 4.5 is 2 m ahead; direction (1, 0.5) crosses it at y = 1.0, 0.5 m past the
  // post (beyond shot_goal_margin_m 0.3, within shot_wide_margin_m 1.5); (1, 1.2) at y = 2.4, 1.9 m past it.
  const std::vector<Kick> kicks = {
      kick_at(10.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.5), 5.0),   // wide, nobody touches it
      kick_at(20.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.5), 5.0),   // wide, the keeper touches it
      kick_at(30.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.5), 5.0),   // a teammate receives it: a pass
      kick_at(40.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 1.2), 5.0),   // beyond the wide margin: nothing
      kick_at(50.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.2), 5.0),   // at the goal, out beside the post
      kick_at(60.0, TeamColor::kYellow, 1, Vec2(2.5, 0), Vec2(1, 0.2), 5.0)};  // at the goal, play stopped
  const std::vector<Contact> contacts = {contact_at(20.4, TeamColor::kBlue, 0, Vec2(4.3, 0.9)),
                                         contact_at(30.4, TeamColor::kYellow, 2, Vec2(3.5, 0.5))};
  raw.outs = {BallOut{50.5, Vec2(4.5, 0.6), 1, false}};
  raw.commands = {command_at(0.0, Command::kForceStart), command_at(61.0, Command::kStop)};
  const KickClassification out = classify_kicks(kicks, contacts, {}, raw, kField, EventConfig{});

  const Zone at_center{Third::kAttacking, Lane::kCenter, false};
  const std::vector<Shot> shots = {
      Shot{0, TeamColor::kYellow, 1, 10.0, Vec2(2.5, 0), 5.0, ShotOutcome::kWide, at_center},
      Shot{1, TeamColor::kYellow, 1, 20.0, Vec2(2.5, 0), 5.0, ShotOutcome::kWide, at_center},
      Shot{4, TeamColor::kYellow, 1, 50.0, Vec2(2.5, 0), 5.0, ShotOutcome::kWide, at_center},
      Shot{5, TeamColor::kYellow, 1, 60.0, Vec2(2.5, 0), 5.0, ShotOutcome::kMissed, at_center}};
  EXPECT_EQ(out.shots, shots);
  const std::vector<Pass> passes = {Pass{2, TeamColor::kYellow, 1, PassOutcome::kCompleted, TeamColor::kYellow, 2,
                                         std::nullopt, 30.4, Vec2(3.5, 0.5), std::nullopt}};
  EXPECT_EQ(out.passes, passes);
  EXPECT_EQ(to_string(ShotOutcome::kWide), "wide");

  // A narrower wide margin (0.4 m past the post) leaves the kicks 0.5 m past it out.
  EventConfig narrow;
  narrow.shot_wide_margin_m = 0.4;
  const KickClassification narrowed = classify_kicks(kicks, contacts, {}, raw, kField, narrow);
  ASSERT_EQ(narrowed.shots.size(), 2u);
  EXPECT_EQ(narrowed.shots[0].kick, 4u);
}

TEST(stages_test, classify_kicks_a_slow_kick_towards_the_goal_is_no_shot) {
  RawEvents raw = yellow_attacks_positive();
  // 2 m/s from 2.5 m out: the ball stops before the goal line (or arrives below shot_min_arrival_mps).
  const std::vector<Kick> kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(2.0, 0), Vec2(1, 0), 2.0)};
  const KickClassification out = classify_kicks(kicks, {}, {}, raw, kField, EventConfig{});
  EXPECT_TRUE(out.shots.empty());
  EXPECT_TRUE(out.passes.empty());
}

TEST(stages_test, classify_kicks_a_fitted_chip_must_arrive_fast_as_a_kick_a_chip_seen_only_as_high_need_not) {
  RawEvents raw = yellow_attacks_positive();
  // 2 m/s along the ground from 2.5 m out arrives too slowly; a chip whose height alone was seen (tracker
  // packets) keeps only the direction check, a chip fitted to its camera views (its rise measured) is judged by its
  // measured horizontal speed as a flat kick is.
  std::vector<Kick> kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(2.0, 0), Vec2(1, 0), 2.0),
                             kick_at(20.0, TeamColor::kYellow, 1, Vec2(2.0, 0), Vec2(1, 0), 2.0)};
  kicks[0].chipped = true;
  kicks[1].chipped = true;
  kicks[1].chip_vz_mps = 2.0;
  const KickClassification out = classify_kicks(kicks, {}, {}, raw, kField, EventConfig{});
  ASSERT_EQ(out.shots.size(), 1u);
  EXPECT_EQ(out.shots.front().kick, 0u);
}

TEST(stages_test, decide_offside_a_receiver_beyond_the_second_last_defender_is_offside) {
  const std::vector<RobotSnapshot> robots = {
      {TeamColor::kYellow, 1, Vec2(0.5, 0), Vec2::Zero()},    {TeamColor::kYellow, 2, Vec2(3.0, 1.0), Vec2::Zero()},
      {TeamColor::kYellow, 3, Vec2(2.0, -1.0), Vec2::Zero()}, {TeamColor::kBlue, 0, Vec2(4.4, 0), Vec2::Zero()},
      {TeamColor::kBlue, 1, Vec2(2.5, -1.0), Vec2::Zero()},   {TeamColor::kBlue, 2, Vec2(1.0, 2.0), Vec2::Zero()}};
  std::vector<Kick> kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(0.5, 0), Vec2(1, 0.2), 4.0, robots),
                             kick_at(20.0, TeamColor::kYellow, 1, Vec2(0.5, 0), Vec2(1, -0.6), 4.0, robots)};
  Pass to_y2{0,    TeamColor::kYellow, 1,           PassOutcome::kCompleted, TeamColor::kYellow, 2, 2,
             11.0, Vec2(3, 1),         std::nullopt};
  Pass to_y3 = to_y2;
  to_y3.kick = 1;
  to_y3.receiver_id = to_y3.intended_receiver_id = 3;
  Pass intercepted = to_y2;
  intercepted.outcome = PassOutcome::kIntercepted;
  intercepted.receiver_team = TeamColor::kBlue;
  intercepted.receiver_id = 1;
  const std::vector<Pass> passes = {to_y2, to_y3, intercepted};

  const std::vector<Pass> decided = decide_offside(passes, kicks);
  ASSERT_EQ(decided.size(), 3u);
  // Defenders in yellow's attack frame: 4.4, 2.5, 1.0: the line is at 2.5.
  EXPECT_EQ(decided[0].offside, (OffsideDecision{2.5, 3.0, 0.5, Vec2(3.0, 1.0), true}));
  EXPECT_EQ(decided[1].offside, (OffsideDecision{2.5, 2.0, 0.5, Vec2(2.0, -1.0), false}));
  EXPECT_FALSE(decided[2].offside.has_value());
  EXPECT_FALSE(passes[0].offside.has_value());  // the input is not changed

  // Attacking -x, the same positions mirrored: the same decision.
  for (Kick& k : kicks) {
    k.attack_dir = -1;
    k.pos_m = -k.pos_m;
    for (RobotSnapshot& r : k.robots) r.pos_m = -r.pos_m;
  }
  const std::vector<Pass> mirrored = decide_offside(passes, kicks);
  EXPECT_EQ(mirrored[0].offside, (OffsideDecision{2.5, 3.0, 0.5, Vec2(-3.0, -1.0), true}));
  EXPECT_EQ(mirrored[1].offside, (OffsideDecision{2.5, 2.0, 0.5, Vec2(-2.0, 1.0), false}));
}

TEST(stages_test, decide_offside_needs_two_defenders_and_the_receiver_at_the_kick) {
  const std::vector<RobotSnapshot> robots = {{TeamColor::kYellow, 2, Vec2(3.0, 1.0), Vec2::Zero()},
                                             {TeamColor::kBlue, 0, Vec2(4.4, 0), Vec2::Zero()}};
  const std::vector<Kick> kicks = {kick_at(10.0, TeamColor::kYellow, 1, Vec2(0.5, 0), Vec2(1, 0.2), 4.0, robots)};
  const Pass p{0,    TeamColor::kYellow, 1,           PassOutcome::kCompleted, TeamColor::kYellow, 2, 2,
               11.0, Vec2(3, 1),         std::nullopt};
  EXPECT_FALSE(decide_offside({p}, kicks)[0].offside.has_value());
}

TEST(stages_test, detect_possessions_splits_at_a_change_of_team_and_ignores_a_brief_deflection) {
  RawEvents raw = yellow_attacks_positive();  // blue attacks -x
  raw.have_referee = true;
  raw.commands = {command_at(0.0, Command::kForceStart, TeamColor::kUnknown, Vec2(0.5, 0.5)),
                  command_at(50.0, Command::kStop)};
  raw.visits = {ThirdVisit{-1, 10.0, 12.0}};  // the third next to the goal at -x: blue's attacking third
  raw.t_last_s = 100.0;
  const std::vector<Contact> contacts = {
      contact_at(1.0, TeamColor::kYellow, 1, Vec2(0.6, 0.5)), contact_at(2.0, TeamColor::kBlue, 3, Vec2(1, 0), false),
      contact_at(3.0, TeamColor::kYellow, 2, Vec2(2, 0)), contact_at(5.0, TeamColor::kBlue, 3, Vec2(2.5, 0.5))};
  const std::vector<Shot> shots = {Shot{0, TeamColor::kYellow, 2, 4.0, Vec2(2, 0), 5.0, ShotOutcome::kMissed, Zone{}}};
  const std::vector<Possession> expected = {
      phase(TeamColor::kYellow, 1.0, 5.0, Vec2(0.5, 0.5), StartCause::kForceStart, EndCause::kLost, false, true),
      phase(TeamColor::kBlue, 5.0, 50.0, Vec2(2.5, 0.5), StartCause::kWon, EndCause::kStoppage, true, false)};
  EXPECT_EQ(detect_possessions(contacts, shots, raw), expected);
}

TEST(stages_test, detect_possessions_starts_kick_offs_penalties_and_free_kicks_at_the_ball) {
  RawEvents raw = yellow_attacks_positive();
  raw.have_referee = true;
  raw.commands = {command_at(0.0, Command::kPrepareKickoffBlue),
                  command_at(2.0, Command::kNormalStart, TeamColor::kUnknown, Vec2(0, 0)),
                  command_at(10.0, Command::kDirectFreeYellow, TeamColor::kYellow, Vec2(1, 1)),
                  command_at(20.0, Command::kStop),
                  command_at(21.0, Command::kPreparePenaltyYellow),
                  command_at(23.0, Command::kNormalStart, TeamColor::kUnknown, Vec2(3, 0))};
  raw.t_last_s = 30.0;
  const std::vector<Possession> expected = {
      phase(TeamColor::kBlue, 2.0, 10.0, Vec2(0, 0), StartCause::kKickOff, EndCause::kStoppage),
      phase(TeamColor::kYellow, 10.0, 20.0, Vec2(1, 1), StartCause::kFreeKick, EndCause::kStoppage),
      phase(TeamColor::kYellow, 23.0, 30.0, Vec2(3, 0), StartCause::kPenalty, EndCause::kMatchEnd)};
  EXPECT_EQ(detect_possessions({}, {}, raw), expected);
}

TEST(stages_test, find_attack_starts_keeps_the_phases_that_reached_the_attacking_third_or_ended_in_a_shot) {
  RawEvents raw = yellow_attacks_positive();
  const std::vector<Possession> possessions = {
      phase(TeamColor::kBlue, 1.0, 5.0, Vec2(-3.8, 1.5), StartCause::kWon, EndCause::kLost, true, false),
      phase(TeamColor::kYellow, 5.0, 9.0, Vec2(0, 0), StartCause::kWon, EndCause::kLost, false, false),
      phase(TeamColor::kYellow, 9.0, 12.0, Vec2(-1, 0.5), StartCause::kFreeKick, EndCause::kStoppage, false, true)};
  // Blue attacks -x: (-3.8, 1.5) is x 3.8 (near band from 3.5), y -1.5 (right of the defense area) for it.
  const std::vector<AttackStart> expected = {
      AttackStart{0, TeamColor::kBlue, 1.0, Vec2(-3.8, 1.5), StartCause::kWon,
                  Zone{Third::kAttacking, Lane::kRight, true}},
      AttackStart{2, TeamColor::kYellow, 9.0, Vec2(-1, 0.5), StartCause::kFreeKick,
                  Zone{Third::kMiddle, Lane::kCenter, false}}};
  EXPECT_EQ(find_attack_starts(possessions, raw, kField), expected);
}

TEST(stages_test, analyze_runs_the_stages_in_order_on_one_attack) {
  // Yellow (attacking -x by the referee's sides) wins the ball, passes to Y2 beyond the line, who scores.
  RawEvents raw;
  raw.have_referee = true;
  raw.sides = {{0.0, false}};
  raw.commands = {command_at(0.0, Command::kForceStart, TeamColor::kUnknown, Vec2(0, 0)),
                  command_at(20.0, Command::kStop)};
  const std::vector<RobotSnapshot> robots = {{TeamColor::kYellow, 1, Vec2(-0.5, 0), Vec2::Zero()},
                                             {TeamColor::kYellow, 2, Vec2(-3.0, 1.2), Vec2::Zero()},
                                             {TeamColor::kBlue, 0, Vec2(-4.4, 0), Vec2::Zero()},
                                             {TeamColor::kBlue, 1, Vec2(-2.5, 1.0), Vec2::Zero()}};
  raw.kicks = {kick_at(5.0, TeamColor::kYellow, 1, Vec2(-0.5, 0), Vec2(-2.5, 1.2), 4.0, robots),
               kick_at(7.0, TeamColor::kYellow, 2, Vec2(-3.0, 1.2), Vec2(-1.5, -1.2), 5.0)};
  raw.touches = {Touch{1.0, 4.9, TeamColor::kYellow, 1, Vec2(0, 0), true},
                 Touch{6.0, 6.9, TeamColor::kYellow, 2, Vec2(-2.9, 1.2), true}};
  raw.outs = {BallOut{7.3, Vec2(-4.5, 0.0), -1, true}};
  raw.visits = {ThirdVisit{-1, 5.5, 7.3}};
  raw.scores = {ScoreChange{8.0, TeamColor::kYellow, 1}};
  raw.t_last_s = 30.0;

  const MatchEvents ev = analyze(raw, AnalysisConfig{}, kField);
  ASSERT_EQ(ev.kicks.size(), 2u);
  EXPECT_EQ(ev.kicks[0].attack_dir, -1);
  EXPECT_EQ(ev.goals, (std::vector<Goal>{Goal{8.0, TeamColor::kYellow, 1, Vec2(-3.0, 1.2), false}}));
  ASSERT_EQ(ev.shots.size(), 1u);
  EXPECT_EQ(ev.shots[0].kick, 1u);
  EXPECT_EQ(ev.shots[0].outcome, ShotOutcome::kGoal);
  ASSERT_EQ(ev.passes.size(), 1u);
  EXPECT_EQ(ev.passes[0].outcome, PassOutcome::kCompleted);
  EXPECT_EQ(ev.passes[0].receiver_id, 2u);
  EXPECT_EQ(ev.passes[0].offside, (OffsideDecision{2.5, 3.0, 0.5, Vec2(-3.0, 1.2), true}));
  EXPECT_EQ(ev.possessions, (std::vector<Possession>{phase(TeamColor::kYellow, 1.0, 20.0, Vec2(0, 0),
                                                           StartCause::kForceStart, EndCause::kStoppage, true, true)}));
  EXPECT_EQ(ev.attack_starts,
            (std::vector<AttackStart>{AttackStart{0, TeamColor::kYellow, 1.0, Vec2(0, 0), StartCause::kForceStart,
                                                  Zone{Third::kMiddle, Lane::kCenter, false}}}));
}

}  // namespace
}  // namespace kickscope::analysis
