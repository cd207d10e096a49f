// A tiny scripted world for analyzer tests: robots, a ball with the two-phase model, kicks, receptions,
// two overlapping cameras with noise, missed detections and false ball candidates, and referee messages.
#pragma once

#include <cmath>
#include <functional>
#include <optional>
#include <random>
#include <vector>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis::scenario {

struct ScriptRobot {
  TeamColor team = TeamColor::kYellow;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
};

/// Everything a test may want to vary.
struct ScenarioOptions {
  double noise_m = 0.003;
  double miss_probability = 0.0;
  double false_ball_probability = 0.0;
  double camera_offset_m = 0.0;  ///< calibration disagreement of camera 1 (x shift)
  bool mirror = false;           ///< rotate everything by 180 degrees (and flip the referee's sides)
  bool swap_colors = false;      ///< yellow <-> blue everywhere
  uint32_t seed = 1;
};

/// Simulates at 60 Hz and feeds a MatchAnalyzer; the ball stops when it reaches a robot (reception).
class Scenario {
 public:
  explicit Scenario(ScenarioOptions options = {}) : o_(options), rng_(options.seed) {}

  std::vector<ScriptRobot> robots;
  /// The geometry sent before the first frame.
  FieldGeometry field = ssl_2024::division_b();
  /// Orientation of robots[i], sent with its detections when set (none: detections without orientation).
  std::vector<std::optional<double>> headings_rad;
  Vec2 ball_m = Vec2::Zero();
  double t_s = 1000.0;
  bool blue_on_positive_half = true;
  uint32_t yellow_score = 0, blue_score = 0;
  uint32_t yellow_keeper = 0, blue_keeper = 0;
  std::vector<Vec2> truth_ball;  ///< true ball position per step (scenario frame, before mirroring)
  std::vector<Vec2> raw_ball;    ///< the detection sent per step (camera 0), mirrored as sent
  std::vector<double> times;

  /// Kicks the ball from where it is towards `target` at `speed_mps`; robots do not stop it for `free_s`.
  void kick(const Vec2& target, double speed_mps, double free_s = 0.15) {
    vel_ = (target - ball_m).normalized() * speed_mps;
    v0_ = speed_mps;
    ignore_robot_until_s_ = t_s + free_s;
  }
  /// Places the ball in front of robot `index` (towards `facing`).
  void give_ball(size_t index, const Vec2& facing) {
    const Vec2 p = robots[index].pos_m;
    ball_m = p + (facing - p).normalized() * 0.11;
    vel_.setZero();
  }
  void referee(Command command, Stage stage = Stage::kNormalFirstHalf) {
    command_ = command;
    ++counter_;
    stage_ = stage;
    send_referee();
  }
  void score(TeamColor team) {
    (team == TeamColor::kYellow ? yellow_score : blue_score)++;
    send_referee();
  }

  /// Runs for `duration_s`, feeding `analyzer` (one frame per camera per step).
  void run(MatchAnalyzer& analyzer, double duration_s) {
    analyzer_ = &analyzer;
    if (!geometry_sent_) {
      GeometryPacket g;
      g.field = field;
      analyzer.add_geometry(g);
      geometry_sent_ = true;
      send_referee();
    }
    const int steps = static_cast<int>(std::lround(duration_s * 60.0));
    for (int i = 0; i < steps; ++i) step(analyzer);
  }

  Vec2 out_pos(const Vec2& p) const { return o_.mirror ? Vec2(-p) : p; }
  TeamColor out_team(TeamColor t) const { return o_.swap_colors ? other(t) : t; }

 private:
  void step(MatchAnalyzer& analyzer) {
    const double dt = 1.0 / 60.0;
    // Ball: sliding then rolling deceleration (BallModel defaults), stop at a robot.
    const double speed = vel_.norm();
    if (speed > 0) {
      const double acc = speed > 0.7 * v0_ ? 3.0 : 0.26;
      const double new_speed = std::max(0.0, speed - acc * dt);
      ball_m += vel_ * dt;
      vel_ *= new_speed / speed;
      if (t_s >= ignore_robot_until_s_) {
        for (const auto& r : robots) {
          if ((ball_m - r.pos_m).norm() < 0.105) {
            vel_.setZero();
            ball_m = r.pos_m + (ball_m - r.pos_m).normalized() * 0.105;
          }
        }
      }
      // The goal's back wall.
      if (std::abs(ball_m.x()) > 4.5 + 0.15) vel_.setZero();
    }
    t_s += dt;
    times.push_back(t_s);
    truth_ball.push_back(ball_m);
    std::normal_distribution<double> noise(0.0, o_.noise_m);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (uint32_t cam = 0; cam < 2; ++cam) {
      DetectionFrame f;
      f.camera_id = cam;
      f.t_capture_s = t_s + cam * 0.001;
      f.t_sent_s = f.t_capture_s + 0.005;
      // Camera 0 sees x < 0.5, camera 1 sees x > -0.5 (overlap around the centre line).
      auto sees = [&](const Vec2& p) { return cam == 0 ? p.x() < 0.5 : p.x() > -0.5; };
      if (sees(ball_m) && u(rng_) >= o_.miss_probability) {
        BallDetection b;
        b.confidence = 0.9;
        Vec2 p = ball_m + Vec2(noise(rng_), noise(rng_));
        if (cam == 1) p.x() += o_.camera_offset_m;
        b.pos_m = out_pos(p);
        f.balls.push_back(b);
        if (cam == 0 || !sees_cam0(ball_m)) raw_.push_back(b.pos_m);
      }
      if (u(rng_) < o_.false_ball_probability) {
        BallDetection b;
        b.confidence = 0.5;
        b.pos_m = Vec2(u(rng_) * 9.0 - 4.5, u(rng_) * 6.0 - 3.0);
        f.balls.push_back(b);
      }
      for (size_t i = 0; i < robots.size(); ++i) {
        const ScriptRobot& r = robots[i];
        if (!sees(r.pos_m)) continue;
        RobotDetection d;
        d.team = out_team(r.team);
        d.id = r.id;
        d.confidence = 0.95;
        d.pos_m = out_pos(r.pos_m + Vec2(noise(rng_), noise(rng_)));
        if (i < headings_rad.size() && headings_rad[i]) {
          d.orientation_rad = *headings_rad[i] + (o_.mirror ? std::acos(-1.0) : 0.0);
        }
        f.robots.push_back(d);
      }
      analyzer.add_detection(f);
    }
    raw_ball = raw_;
  }
  static bool sees_cam0(const Vec2& p) { return p.x() < 0.5; }

  void send_referee() {
    if (analyzer_ == nullptr) return;
    RefereeMessage m;
    m.packet_t_s = t_s;
    m.command = command_;
    m.command_counter = counter_;
    m.stage = stage_;
    TeamInfo y, b;
    y.name = "Yellows";
    y.score = yellow_score;
    y.goalkeeper = yellow_keeper;
    b.name = "Blues";
    b.score = blue_score;
    b.goalkeeper = blue_keeper;
    m.yellow = o_.swap_colors ? b : y;
    m.blue = o_.swap_colors ? y : b;
    bool blue_pos = blue_on_positive_half;
    if (o_.swap_colors) blue_pos = !blue_pos;
    if (o_.mirror) blue_pos = !blue_pos;
    m.blue_team_on_positive_half = blue_pos;
    Command c = command_;
    if (o_.swap_colors && command_team(c) != TeamColor::kUnknown) {
      // Team commands come in yellow/blue pairs with yellow first (even value for most, see referee.h).
      const int v = static_cast<int>(c);
      c = static_cast<Command>(command_team(c) == TeamColor::kYellow ? v + 1 : v - 1);
    }
    m.command = c;
    analyzer_->add_referee(m);
  }

  ScenarioOptions o_;
  std::mt19937 rng_;
  Vec2 vel_ = Vec2::Zero();
  double v0_ = 0.0;
  double ignore_robot_until_s_ = 0.0;
  MatchAnalyzer* analyzer_ = nullptr;
  bool geometry_sent_ = false;
  Command command_ = Command::kStop;
  uint32_t counter_ = 0;
  Stage stage_ = Stage::kNormalFirstHalf;
  std::vector<Vec2> raw_;
};

/// A short match: a completed yellow pass, a yellow goal from the near band, a blue shot saved by the keeper,
/// with a STOP and two force starts in between.
inline MatchResult short_match(ScenarioOptions options = {}) {
  AnalysisConfig cfg;
  MatchAnalyzer a(cfg);
  Scenario s(options);
  s.robots = {{TeamColor::kYellow, 1, Vec2(1.0, 0.5)},  {TeamColor::kYellow, 2, Vec2(3.7, -1.1)},
              {TeamColor::kYellow, 0, Vec2(-4.4, 0.0)}, {TeamColor::kBlue, 0, Vec2(4.4, 1.5)},
              {TeamColor::kBlue, 1, Vec2(3.0, 1.5)},    {TeamColor::kBlue, 2, Vec2(-2.5, 0.3)}};
  s.blue_keeper = 0;
  s.yellow_keeper = 0;
  s.give_ball(0, s.robots[1].pos_m);
  s.referee(Command::kForceStart);
  s.run(a, 0.5);
  s.kick(s.robots[1].pos_m, 4.0);
  s.run(a, 1.5);
  s.kick(Vec2(4.5, 0.2), 5.0);
  s.run(a, 1.0);
  s.referee(Command::kStop);
  s.score(TeamColor::kYellow);
  s.give_ball(5, Vec2(-4.5, 0.0));
  s.run(a, 0.5);
  s.referee(Command::kForceStart);
  s.run(a, 0.3);
  s.kick(Vec2(-4.5, 0.0), 5.0);  // at the yellow keeper
  s.run(a, 1.5);
  return a.finish();
}

}  // namespace kickscope::analysis::scenario
