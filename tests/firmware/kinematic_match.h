// A kinematic test harness for the team AI: robots move exactly as commanded, the ball rolls, is dribbled,
// kicked and bounced off robots by a few simple rules; counts passes, shots, goals, steals and outs.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "kickscope/firmware/team_ai.h"

namespace kickscope::firmware::testing {

struct MatchStats {
  int passes = 0;
  int shots = 0;
  int clears = 0;
  int goals_yellow = 0;  ///< yellow attacks +x
  int goals_blue = 0;
  int steals = 0;  ///< the last team touching the ball changed without the ball leaving play
  int outs = 0;
};

class KinematicMatch {
 public:
  static constexpr float kRobotRadius = 0.09f;
  static constexpr float kBallRadius = 0.0215f;
  static constexpr float kFront = 0.093f;
  static constexpr float kBallDecel = 0.4f;

  KinematicMatch(int robots_per_team, uint32_t seed_yellow, uint32_t seed_blue)
      : n_(robots_per_team), yellow_(config(seed_yellow)), blue_(config(seed_blue)) {
    for (int i = 0; i < n_; ++i) {
      const float y = -2.0f + 4.0f * static_cast<float>(i) / static_cast<float>(std::max(1, n_ - 1));
      team_[0][i] = {i, {-0.6f - 0.5f * static_cast<float>(i % 3), y}, 0.0f, Vec2f::Zero(), 0.0f};
      team_[1][i] = {i, {0.6f + 0.5f * static_cast<float>(i % 3), -y}, control::kPiF, Vec2f::Zero(), 0.0f};
    }
    team_[0][0].pos_m = {-4.3f, 0.0f};
    team_[1][0].pos_m = {4.3f, 0.0f};
  }

  static TeamAiConfig config(uint32_t seed) {
    TeamAiConfig c;
    c.seed = seed;
    return c;
  }

  /// The world as team `t` (0 yellow attacking +x, 1 blue attacking -x) sees it.
  WorldView view(int t) const {
    WorldView w;
    w.t_s = t_s_;
    w.num_own = n_;
    w.num_opponents = n_;
    for (int i = 0; i < n_; ++i) {
      w.own[i] = team_[t][i];
      w.opponents[i] = team_[1 - t][i];
    }
    w.ball_pos_m = ball_;
    w.ball_vel_mps = ball_vel_;
    w.attack_sign = t == 0 ? 1 : -1;
    w.situation = situation_[t];
    w.normal_start = normal_start_;
    w.placement_pos_m = placement_;
    w.goalkeeper_id = 0;
    return w;
  }

  void step(float dt) {
    const TeamCommands* cmds[2] = {&yellow_.tick(view(0)), &blue_.tick(view(1))};
    last_[0] = *cmds[0];
    last_[1] = *cmds[1];
    for (int t = 0; t < 2; ++t) {
      for (int i = 0; i < n_; ++i) {
        RobotView& r = team_[t][i];
        const RobotIntent& it = cmds[t]->intents[i];
        const Vec2f v = control::local_to_global({it.command.vx_mps, it.command.vy_mps}, r.orientation_rad);
        r.vel_mps = v;
        r.omega_radps = it.command.omega_radps;
        r.pos_m += v * dt;
        r.orientation_rad = control::wrap_angle_f(r.orientation_rad + it.command.omega_radps * dt);
        max_speed_[t] = std::max(max_speed_[t], v.norm());
      }
    }
    ball_step(cmds, dt);
    t_s_ += dt;
  }

  void run(float seconds, float dt = 1.0f / 60.0f) {
    const int n = static_cast<int>(seconds / dt);
    for (int k = 0; k < n; ++k) step(dt);
  }

  void set_situation(GameSituation yellow, GameSituation blue, bool normal_start = false) {
    situation_[0] = yellow;
    situation_[1] = blue;
    normal_start_ = normal_start;
  }
  void place_ball(const Vec2f& p) {
    ball_ = p;
    ball_vel_ = Vec2f::Zero();
  }
  void set_placement(const Vec2f& p) { placement_ = p; }

  const MatchStats& stats() const { return stats_; }
  const Vec2f& ball() const { return ball_; }
  const RobotView& robot(int team, int i) const { return team_[team][i]; }
  RobotView& robot(int team, int i) { return team_[team][i]; }
  const TeamCommands& last(int team) const { return last_[team]; }
  float max_speed(int team) const { return max_speed_[team]; }
  void reset_max_speed() { max_speed_ = {0.0f, 0.0f}; }
  int robots_per_team() const { return n_; }
  float t_s() const { return t_s_; }
  bool freeze_ball = false;  ///< keep the ball where it is (positioning tests)

 private:
  void touch(int team) {
    if (last_touch_ >= 0 && last_touch_ != team) ++stats_.steals;
    last_touch_ = team;
  }

  void ball_step(const TeamCommands* const cmds[2], float dt) {
    if (freeze_ball) return;
    // The robot whose dribbler is nearest to the ball gets it (no team is favoured in a duel).
    int bt = -1, bi = -1;
    float best = 1e9f;
    for (int t = 0; t < 2; ++t) {
      for (int i = 0; i < n_; ++i) {
        const RobotView& r = team_[t][i];
        if (!ball_at_dribbler(r.pos_m, r.orientation_rad, ball_, kFront + kBallRadius, 0.045f, 0.04f)) continue;
        const Vec2f dir(std::cos(r.orientation_rad), std::sin(r.orientation_rad));
        const float d = (r.pos_m + dir * (kFront + kBallRadius) - ball_).norm();
        if (d < best) {
          best = d;
          bt = t;
          bi = i;
        }
      }
    }
    bool held = false;
    if (bt >= 0) {
      const RobotView& r = team_[bt][bi];
      const RobotIntent& it = cmds[bt]->intents[bi];
      const Vec2f dir(std::cos(r.orientation_rad), std::sin(r.orientation_rad));
      if (it.command.kick_speed_mps > 0.0f) {
        ball_vel_ = dir * it.command.kick_speed_mps;
        ball_ = r.pos_m + dir * (kFront + kBallRadius + 0.01f);
        if (it.action == Action::kPass) ++stats_.passes;
        if (it.action == Action::kShoot) ++stats_.shots;
        if (it.action == Action::kClear) ++stats_.clears;
        touch(bt);
        held = true;
      } else if (it.command.dribbler_rpm > 0.0f) {
        ball_ = r.pos_m + dir * (kFront + kBallRadius);
        ball_vel_ = r.vel_mps;
        touch(bt);
        held = true;
      }
    }
    if (!held) {
      // Bounce off robot bodies.
      for (int t = 0; t < 2; ++t) {
        for (int i = 0; i < n_; ++i) {
          const RobotView& r = team_[t][i];
          const Vec2f d = ball_ - r.pos_m;
          const float dist = d.norm();
          if (dist >= kRobotRadius + kBallRadius || dist < 1e-6f) continue;
          const Vec2f nrm = d / dist;
          ball_ = r.pos_m + nrm * (kRobotRadius + kBallRadius);
          const Vec2f rel = ball_vel_ - r.vel_mps;
          const float vn = rel.dot(nrm);
          if (vn < 0.0f) ball_vel_ = r.vel_mps + rel - 1.5f * vn * nrm;
          touch(t);
        }
      }
      const float v = ball_vel_.norm();
      if (v > 0.0f) ball_vel_ *= std::max(0.0f, v - kBallDecel * dt) / v;
    }
    ball_ += ball_vel_ * dt;

    const float hl = 4.5f, hw = 3.0f;
    if (std::abs(ball_.x()) > hl && std::abs(ball_.y()) < 0.5f) {
      if (ball_.x() > 0.0f) {
        ++stats_.goals_yellow;
      } else {
        ++stats_.goals_blue;
      }
      place_ball(Vec2f::Zero());
      last_touch_ = -1;
    } else if (std::abs(ball_.x()) > hl || std::abs(ball_.y()) > hw) {
      ++stats_.outs;
      place_ball({std::clamp(ball_.x(), -hl + 0.2f, hl - 0.2f), std::clamp(ball_.y(), -hw + 0.2f, hw - 0.2f)});
      last_touch_ = -1;
    }
  }

  int n_;
  TeamAi yellow_, blue_;
  std::array<std::array<RobotView, kMaxTeamRobots>, 2> team_{};
  std::array<TeamCommands, 2> last_{};
  Vec2f ball_ = Vec2f::Zero();
  Vec2f ball_vel_ = Vec2f::Zero();
  Vec2f placement_ = Vec2f::Zero();
  std::array<GameSituation, 2> situation_{GameSituation::kRunning, GameSituation::kRunning};
  bool normal_start_ = false;
  float t_s_ = 0.0f;
  int last_touch_ = -1;
  std::array<float, 2> max_speed_{0.0f, 0.0f};
  MatchStats stats_;
};

}  // namespace kickscope::firmware::testing
