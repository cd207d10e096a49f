// Referee statistics on hand-built referee sequences with hand-computed figures, including repeated packets,
// counter wrap-around, a log that starts mid-match, revoked goals, substitution halts and penalties.
#include <gtest/gtest.h>

#include "kickscope/analyzer/referee_stats.h"

namespace kickscope::analysis {
namespace {

constexpr double kT0 = 1782900000.0;

// Emits referee packets like the game controller: every `dt` seconds, the current state.
struct Script {
  RefereeMessage m;
  RefereeStatsBuilder b;
  int64_t tick = 0;  // packets every 0.1 s; integer ticks keep the times exact
  double t = kT0;
  Script() {
    m.yellow.name = "Y";
    m.blue.name = "B";
    m.yellow.timeouts = m.blue.timeouts = 4;
    m.stage = Stage::kNormalFirstHalfPre;
    m.command = Command::kHalt;
    m.command_t_s = kT0;
  }
  void command(Command c) {
    ++m.command_counter;
    m.command = c;
    m.command_t_s = t;
    if (c == Command::kNormalStart || c == Command::kForceStart) m.game_events.clear();  // cleared on resume
  }
  // Packets every 0.1 s for `seconds`.
  void run(double seconds) {
    const int n = static_cast<int>(seconds * 10 + 0.5);
    for (int i = 0; i < n; ++i) {
      m.packet_t_s = t;
      b.add(m);
      t = kT0 + static_cast<double>(++tick) / 10.0;
    }
  }
  GameEvent event(GameEventType type, TeamColor team, const std::string& id) {
    GameEvent e;
    e.id = id;
    e.type = type;
    e.by_team = team;
    m.game_events.push_back(e);
    return e;
  }
};

TEST(referee_stats_test, phases_times_and_team_figures) {
  Script s;
  s.run(2.0);  // HALT 2 s (pre)
  s.command(Command::kStop);
  s.run(3.0);  // STOP 3 s (pre)
  s.command(Command::kPrepareKickoffYellow);
  s.run(5.0);  // kick-off 5 s (pre)
  s.m.stage = Stage::kNormalFirstHalf;
  s.command(Command::kNormalStart);
  s.run(60.0);  // running 60 s
  s.command(Command::kStop);
  s.event(GameEventType::kBallLeftFieldTouchLine, TeamColor::kBlue, "e1");
  s.run(4.0);  // STOP 4 s
  s.command(Command::kBallPlacementYellow);
  s.run(6.0);  // placement 6 s
  s.command(Command::kDirectFreeYellow);
  s.event(GameEventType::kPlacementSucceeded, TeamColor::kYellow, "e2");
  s.run(2.0);  // free kick 2 s
  s.command(Command::kNormalStart);
  s.run(30.0);  // running 30 s
  s.command(Command::kStop);
  s.event(GameEventType::kBotCrashUnique, TeamColor::kBlue, "e3");
  s.event(GameEventType::kBotTooFastInStop, TeamColor::kBlue, "e4");
  s.run(3.0);  // STOP 3 s
  s.command(Command::kTimeoutBlue);
  s.m.blue.timeouts = 3;
  s.run(20.0);  // timeout 20 s
  s.command(Command::kStop);
  s.event(GameEventType::kBotSubstitution, TeamColor::kYellow, "e5");
  s.run(1.0);  // STOP 1 s
  s.command(Command::kHalt);
  s.run(15.0);  // HALT for substitution 15 s
  s.command(Command::kStop);
  s.run(2.0);
  s.command(Command::kForceStart);
  s.run(10.0);           // running 10 s
  s.m.yellow.score = 1;  // goal
  s.command(Command::kStop);
  s.event(GameEventType::kGoal, TeamColor::kYellow, "e6");
  s.run(5.0);
  s.command(Command::kHalt);  // plain HALT: events since running include no substitution
  s.run(4.0);

  const RefereeStats r = s.b.finish();
  ASSERT_EQ(r.phases.size(), 16u);
  EXPECT_FALSE(r.starts_mid_match);
  EXPECT_EQ(r.repeated_packets, r.packets - 16);
  EXPECT_NEAR(r.duration_s, 172.0 - 0.1, 1e-6);
  using G = CommandGroup;
  auto total = [&](G g) { return r.time_total_s[static_cast<size_t>(g)]; };
  auto playing = [&](G g) { return r.time_playing_s[static_cast<size_t>(g)]; };
  EXPECT_NEAR(total(G::kHalt), 2.0 + 4.0 - 0.1, 1e-6);  // last phase ends at the last packet
  EXPECT_NEAR(playing(G::kHalt), 4.0 - 0.1, 1e-6);
  EXPECT_NEAR(total(G::kHaltSubstitution), 15.0, 1e-6);
  EXPECT_NEAR(total(G::kRunning), 100.0, 1e-6);
  EXPECT_NEAR(total(G::kStop), 3.0 + 4.0 + 3.0 + 1.0 + 2.0 + 5.0, 1e-6);
  EXPECT_NEAR(playing(G::kStop), 4.0 + 3.0 + 1.0 + 2.0 + 5.0, 1e-6);
  EXPECT_NEAR(total(G::kBallPlacement), 6.0, 1e-6);
  EXPECT_NEAR(total(G::kFreeKick), 2.0, 1e-6);
  EXPECT_NEAR(total(G::kKickoff), 5.0, 1e-6);
  EXPECT_NEAR(total(G::kTimeout), 20.0, 1e-6);
  EXPECT_NEAR(r.playing_time_s, 172.0 - 10.0 - 0.1, 1e-6);

  EXPECT_EQ(r.yellow.goals, 1u);
  EXPECT_EQ(r.yellow.goals_in_log, 1u);
  EXPECT_EQ(r.blue.conceded_goals, 1u);
  EXPECT_EQ(r.blue.fouls, 2u);  // crash (non-stopping) + too fast in stop (ball out of play)
  EXPECT_EQ(r.blue.fouls_by_type.at(GameEventType::kBotCrashUnique), 1u);
  EXPECT_EQ(r.blue.events_by_category[static_cast<size_t>(EventCategory::kBallOut)], 1u);
  EXPECT_EQ(r.yellow.fouls, 0u);
  EXPECT_EQ(r.blue.timeouts_taken, 1u);
  EXPECT_EQ(r.blue.timeouts_left, 3u);
  EXPECT_NEAR(r.blue.timeout_time_s, 20.0, 1e-6);
  EXPECT_EQ(r.yellow.ball_placements, 1u);
  EXPECT_NEAR(r.yellow.ball_placement_time_s, 6.0, 1e-6);
  // Events are attached to the phase in which they first appear, once.
  EXPECT_EQ(r.phases[4].command, Command::kStop);
  ASSERT_EQ(r.phases[4].events.size(), 1u);
  EXPECT_EQ(r.phases[4].events[0].type, GameEventType::kBallLeftFieldTouchLine);
  EXPECT_EQ(r.phases[11].command, Command::kHalt);
  EXPECT_TRUE(r.phases[11].robot_substitution);
  EXPECT_FALSE(r.phases[15].robot_substitution);
}

TEST(referee_stats_test, revoked_goal_and_counter_wrap_around) {
  Script s;
  s.m.command_counter = 0xfffffffeu;
  s.m.stage = Stage::kNormalSecondHalf;  // mid-match start
  s.m.yellow.score = 2;
  s.m.command = Command::kNormalStart;
  s.m.command_t_s = kT0 - 100.0;  // issued before the log started
  s.run(10.0);
  s.command(Command::kStop);  // counter 0xffffffff
  s.m.blue.score = 1;
  s.run(5.0);
  s.m.blue.score = 0;               // revoked after review
  s.command(Command::kForceStart);  // counter wraps to 0
  s.run(5.0);
  const RefereeStats r = s.b.finish();
  EXPECT_TRUE(r.starts_mid_match);
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_EQ(r.phases[2].command, Command::kForceStart);
  EXPECT_NEAR(r.phases[0].start_t_s, kT0, 1e-9);  // clamped to the log
  EXPECT_NEAR(r.time_total_s[static_cast<size_t>(CommandGroup::kRunning)], 10.0 + 5.0 - 0.1, 1e-6);
  EXPECT_EQ(r.yellow.goals, 2u);
  EXPECT_EQ(r.yellow.goals_in_log, 0u);
  EXPECT_EQ(r.blue.goals, 0u);
  EXPECT_EQ(r.blue.goals_revoked, 1u);
  EXPECT_EQ(r.blue.goals_in_log, 0u);
}

TEST(referee_stats_test, goal_commands_do_not_cut_phases_and_penalties_are_scored) {
  Script s;
  s.m.stage = Stage::kNormalFirstHalf;
  s.command(Command::kPreparePenaltyBlue);
  s.run(3.0);
  s.command(Command::kNormalStart);
  s.run(2.0);
  s.m.blue.score = 1;
  s.command(Command::kGoalBlue);  // deprecated GOAL command: no phase
  s.run(1.0);
  s.command(Command::kStop);
  s.run(1.0);
  s.command(Command::kPreparePenaltyYellow);
  s.run(3.0);
  s.command(Command::kNormalStart);
  s.run(2.0);
  s.event(GameEventType::kPenaltyKickFailed, TeamColor::kYellow, "p");
  s.command(Command::kStop);
  s.run(1.0);
  const RefereeStats r = s.b.finish();
  EXPECT_EQ(r.phases.size(), 6u);  // the initial HALT packet has no phase: the first packet is the penalty
  EXPECT_EQ(r.blue.penalty_shots, 1u);
  EXPECT_EQ(r.blue.penalty_goals, 1u);
  EXPECT_EQ(r.yellow.penalty_shots, 1u);
  EXPECT_EQ(r.yellow.penalty_goals, 0u);
}

TEST(referee_stats_test, stage_changes_and_cards) {
  Script s;
  s.m.stage = Stage::kNormalFirstHalf;
  s.command(Command::kNormalStart);
  s.run(10.0);
  s.command(Command::kStop);
  s.m.yellow.yellow_cards = 1;
  s.m.yellow.yellow_card_times_s = {120.0};
  s.run(2.0);
  s.m.yellow.yellow_cards = 2;
  s.m.yellow.yellow_card_times_s = {118.0, 120.0};
  s.run(2.0);
  s.m.stage = Stage::kNormalHalfTime;  // stage changes, command stays STOP
  s.run(5.0);
  s.m.stage = Stage::kExtraFirstHalf;
  s.run(1.0);
  const RefereeStats r = s.b.finish();
  ASSERT_EQ(r.phases.size(), 4u);
  EXPECT_EQ(r.phases[2].stage, Stage::kNormalHalfTime);
  EXPECT_NEAR(r.playing_time_s, 10.0 + 4.0 + 1.0 - 0.1, 1e-6);
  EXPECT_TRUE(r.extra_time);
  EXPECT_FALSE(r.shootout);
  EXPECT_EQ(r.yellow.yellow_cards, 2u);
  EXPECT_EQ(r.yellow.max_active_yellow_cards, 2u);
  EXPECT_EQ(r.stages.size(), 3u);
}

}  // namespace
}  // namespace kickscope::analysis
