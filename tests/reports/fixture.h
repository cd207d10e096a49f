// A small match written through the analyzer's own database writer, with shots and events at known positions.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "kickscope/analyzer/match_db.h"

namespace kickscope::reports::fixture {

inline constexpr double kT0_s = 1000.0;

/// Shots: 0 blue goal from (3.5, 0.5); 1 yellow saved from (-3.0, -1.0); 2 blue missed from (2.0, 2.2);
/// 3 yellow blocked from (-1.0, 1.5) by a blue robot at (-1.2, 1.425) (the ball flies on to (-1.8, 1.2)). Attack
/// starts: blue at (-1.0, -2.0) won, yellow at (1.0, 2.0) free kick. Offside samples: blue defends with its line at 2.0
/// m, yellow at 1.0 m (attackers' frame). The ball rests at (-2.0, -2.0) for 20 s; nothing ever visits (0.0, 2.5).
inline analysis::MatchResult sample_match() {
  using namespace analysis;
  MatchResult r;
  r.info.field_kind = FieldKind::kSslDivisionB;
  r.info.yellow_name = "Alpha";
  r.info.blue_name = "Beta";
  r.info.yellow_score = 0;
  r.info.blue_score = 1;
  r.info.t_first_s = kT0_s;
  r.info.t_last_s = kT0_s + 120.0;
  struct S {
    TeamColor team;
    Vec2 pos;
    ShotOutcome outcome;
    double t;
    Vec2 end;
  };
  const S shots[] = {{TeamColor::kBlue, {3.5, 0.5}, ShotOutcome::kGoal, 10.0, {4.6, 0.2}},
                     {TeamColor::kYellow, {-3.0, -1.0}, ShotOutcome::kSaved, 30.0, {-4.3, -0.2}},
                     {TeamColor::kBlue, {2.0, 2.2}, ShotOutcome::kMissed, 50.0, {4.6, 1.4}},
                     {TeamColor::kYellow, {-1.0, 1.5}, ShotOutcome::kBlocked, 70.0, {-1.8, 1.2}}};
  FieldGeometry field = ssl_2024::division_b();
  for (const S& s : shots) {
    Kick k;
    k.t_s = kT0_s + s.t;
    k.pos_m = s.pos;
    k.team = s.team;
    k.robot_id = 3;
    k.speed_mps = 5.0;
    k.dir = (s.end - s.pos).normalized();
    k.attack_dir = s.team == TeamColor::kBlue ? 1 : -1;
    r.kicks.push_back(k);
    Shot sh;
    sh.kick = r.kicks.size() - 1;
    sh.team = s.team;
    sh.robot_id = 3;
    sh.t_s = k.t_s;
    sh.pos_m = s.pos;
    sh.speed_mps = 5.0;
    sh.outcome = s.outcome;
    sh.zone = zone_of(field, s.pos, k.attack_dir);
    r.shots.push_back(sh);
    // The ball's flight at 10 Hz, 0.5 s, then it stops at `end`.
    for (int i = 0; i <= 5; ++i) {
      TrackedSample b;
      b.t_s = k.t_s + 0.1 * i;
      b.pos_m = s.pos + (s.end - s.pos) * (i / 5.0);
      r.tracked.push_back(b);
    }
    for (int i = 1; i <= 3; ++i) {
      TrackedSample b;
      b.t_s = k.t_s + 0.5 + 0.1 * i;
      b.pos_m = s.end;
      r.tracked.push_back(b);
    }
  }
  // The blocked shot (yellow, from (-1.0, 1.5)) hits a blue robot at (-1.2, 1.425), 0.05 s after the kick.
  Touch block;
  block.t_start_s = kT0_s + 70.05;
  block.t_end_s = kT0_s + 70.1;
  block.team = TeamColor::kBlue;
  block.robot_id = 1;
  block.pos_m = Vec2(-1.2, 1.425);
  r.touches.push_back(block);
  Goal g;
  g.t_s = kT0_s + 11.0;
  g.team = TeamColor::kBlue;
  g.kick = 0;
  g.kick_pos_m = Vec2(3.5, 0.5);
  r.goals.push_back(g);
  // The ball rests at (-2, -2) from 80 s to 100 s.
  for (int i = 0; i <= 200; ++i) {
    TrackedSample b;
    b.t_s = kT0_s + 80.0 + 0.1 * i;
    b.pos_m = Vec2(-2.0, -2.0);
    r.tracked.push_back(b);
  }
  Possession p;
  p.team = TeamColor::kBlue;
  p.t_start_s = kT0_s + 5.0;
  p.t_end_s = kT0_s + 25.0;
  p.start_pos_m = Vec2(-1.0, -2.0);
  p.reached_attacking_third = true;
  p.ended_in_shot = true;
  r.possessions.push_back(p);
  p.team = TeamColor::kYellow;
  p.t_start_s = kT0_s + 25.0;
  p.t_end_s = kT0_s + 75.0;
  p.start_pos_m = Vec2(1.0, 2.0);
  p.cause = StartCause::kFreeKick;
  r.possessions.push_back(p);
  AttackStart a;
  a.possession = 0;
  a.team = TeamColor::kBlue;
  a.t_s = kT0_s + 5.0;
  a.pos_m = Vec2(-1.0, -2.0);
  a.cause = StartCause::kWon;
  a.zone = zone_of(field, a.pos_m, 1);
  r.attack_starts.push_back(a);
  a.possession = 1;
  a.team = TeamColor::kYellow;
  a.t_s = kT0_s + 25.0;
  a.pos_m = Vec2(1.0, 2.0);
  a.cause = StartCause::kFreeKick;
  a.zone = zone_of(field, a.pos_m, -1);
  r.attack_starts.push_back(a);
  for (int i = 0; i < 50; ++i) {
    r.offside_samples.push_back({kT0_s + 0.1 * i, TeamColor::kBlue, 2.0});
    r.offside_samples.push_back({kT0_s + 0.1 * i, TeamColor::kYellow, 1.0});
  }
  return r;
}

/// A RoboCupJunior match for the replay: yellow robots 0 and 1, blue robot 0 and the ball, sampled at 60 Hz from 0
/// to 10 s and from 20 to 30 s (nothing in between). Yellow 0 moves along y = 0.3 from x = -0.5 at 0.05 m/s, yellow
/// 1 stands at (-0.6, 0.2), blue 0 at (0.4, -0.1 - 0.01 t) but unseen between 2 and 3 s, the ball along y = 0.1 from x
/// = -0.3 at 0.02 m/s. Yellow attacks -x: a yellow kick at 5 s from (-0.2, 0.1), a pass completed to yellow 1 at 5.5 s
/// at (-0.6, 0.2), judged offside (receiver 0.6 m, line 0.5 m, ball 0.2 m, in yellow's attack frame).
inline analysis::MatchResult replay_match() {
  using namespace analysis;
  MatchResult r;
  r.info.field_kind = FieldKind::kRoboCupJunior;
  r.info.yellow_name = "Gamma";
  r.info.blue_name = "Delta";
  r.info.t_first_s = kT0_s;
  r.info.t_last_s = kT0_s + 30.0;
  for (int k = 0; k <= 1800; ++k) {
    if (k > 600 && k < 1200) continue;
    const double t = k / 60.0;
    auto add = [&](TeamColor team, uint32_t id, Vec2 pos) {
      TrackedSample s;
      s.t_s = kT0_s + t;
      s.team = team;
      s.id = id;
      s.pos_m = pos;
      r.tracked.push_back(s);
    };
    add(TeamColor::kUnknown, 0, Vec2(-0.3 + 0.02 * t, 0.1));
    add(TeamColor::kYellow, 0, Vec2(-0.5 + 0.05 * t, 0.3));
    add(TeamColor::kYellow, 1, Vec2(-0.6, 0.2));
    if (t <= 2.0 || t >= 3.0) add(TeamColor::kBlue, 0, Vec2(0.4, -0.1 - 0.01 * t));
  }
  Kick k;
  k.t_s = kT0_s + 5.0;
  k.pos_m = Vec2(-0.2, 0.1);
  k.team = TeamColor::kYellow;
  k.robot_id = 0;
  k.speed_mps = 2.0;
  k.dir = Vec2(-1.0, 0.0);
  k.attack_dir = -1;
  r.kicks.push_back(k);
  Pass p;
  p.kick = 0;
  p.team = TeamColor::kYellow;
  p.kicker_id = 0;
  p.outcome = PassOutcome::kCompleted;
  p.receiver_team = TeamColor::kYellow;
  p.receiver_id = 1;
  p.t_receive_s = kT0_s + 5.5;
  p.receive_pos_m = Vec2(-0.6, 0.2);
  OffsideDecision od;
  od.line_x_m = 0.5;
  od.receiver_x_m = 0.6;
  od.ball_x_m = 0.2;
  od.receiver_pos_m = Vec2(-0.6, 0.2);
  od.offside = true;
  p.offside = od;
  r.passes.push_back(p);
  return r;
}

/// Writes sample_match() into a fresh database at `path` (match id 1).
inline void write_sample_db(const std::string& path) {
  std::filesystem::remove(path);
  std::filesystem::remove(path + "-wal");
  std::filesystem::remove(path + "-shm");
  auto db = analysis::MatchDatabase::open(path);
  ASSERT_TRUE(db.ok()) << db.error().message;
  auto id = db->store(analysis::MatchSource{"sample.log.gz", "0123abcd", "test"}, sample_match());
  ASSERT_TRUE(id.ok()) << id.error().message;
  ASSERT_EQ(*id, 1);
}

/// Writes sample_match() (match 1) and replay_match() (match 2) into a fresh database at `path`.
inline void write_replay_db(const std::string& path) {
  write_sample_db(path);
  auto db = analysis::MatchDatabase::open(path);
  ASSERT_TRUE(db.ok()) << db.error().message;
  auto id = db->store(analysis::MatchSource{"replay.log", "4567cdef", "test"}, replay_match());
  ASSERT_TRUE(id.ok()) << id.error().message;
  ASSERT_EQ(*id, 2);
}

}  // namespace kickscope::reports::fixture
