// The RoboCupJunior referee of the simulator (robocup-junior/soccer-rules rules.adoc, summarised in
// docs/fields.md): kick-offs, goals, lack of progress, out of bounds, two halves; it also
// produces the SSL-style Referee message state (stage, command, score) for the log.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/referee.h"
#include "kickscope/sim/game_controller.h"
#include "kickscope/sim/rcj_world.h"

namespace kickscope::sim {

struct RcjRefereeConfig {
  FieldGeometry field = rcj_2024::soccer_field();
  double start_t_s = 0.0;         ///< Unix seconds of the first update
  double half_duration_s = 60.0;  ///< playing time of each half (the clock runs through goals)
  double half_time_break_s = 5.0;
  double kickoff_setup_s = 1.0;  ///< robots stand at their kick-off positions this long before the start
  double goal_pause_s = 2.0;     ///< after a goal, before the robots are put back
  /// Lack of progress: the ball moved less than this from where it was ... within this time (rcj-soccersim's
  /// referee: 0.5 m in 10 s; the rules leave "a reasonable time" to the referee).
  double progress_distance_m = 0.5;
  double lack_of_progress_s = 10.0;
  /// A robot that touches a boundary wall is out of bounds (rules.adoc); it is put back inside the playing area
  /// and stands still this long (the rules' penalty is one minute; shorter here for short simulated matches).
  double out_of_bounds_penalty_s = 2.0;
  double robot_radius_m = 0.09;
  double ball_radius_m = 0.021;
  std::string yellow_name = "Yellow";
  std::string blue_name = "Blue";
};

/// Kick-off position of robot `slot` (0 attacker, 1 defender) of a team attacking towards `attack_sign` (+1:
/// the +x goal), in its own half; the kicking attacker stands right behind the ball at the centre, the other
/// team's attacker outside the centre circle, both defenders in front of their goals. Heading: towards the
/// attacked goal.
Vec2 rcj_kickoff_position(int attack_sign, bool kicking, uint32_t slot);

/// The neutral spot nearest to `ball_m` that no robot occupies (no robot centre within robot radius + ball
/// radius + 0.02 m of it); when all are occupied, the nearest spot.
Vec2 nearest_free_neutral_spot(const Vec2& ball_m, const std::vector<Vec2>& robot_pos_m, double robot_radius_m,
                               double ball_radius_m);

/// What the world must do now.
struct RcjRefereeAction {
  std::optional<TeamColor> kickoff_for;  ///< put every robot at its kick-off position and the ball at the centre
  std::optional<Vec2> ball_to_m;         ///< lack of progress: the ball to this neutral spot, at rest
  std::optional<Vec2> ball_from_m;
  struct Move {
    size_t robot;
    Vec2 from_m;
    Vec2 to_m;
  };
  std::vector<Move> out_of_bounds;  ///< robots put back inside
};

class RcjReferee {
 public:
  explicit RcjReferee(const RcjRefereeConfig& config);

  /// Advances to Unix time t_s (every physics step). `last_kick_team` credits goals.
  RcjRefereeAction update(double t_s, const BallState& ball, const std::vector<RcjRobot>& robots,
                          TeamColor last_touch_team);

  RefereeMessage packet(double t_s) const;
  Command command() const { return state_.command; }
  Stage stage() const { return state_.stage; }
  /// Whether robot `i` may move (play is on and it is not serving an out-of-bounds penalty).
  bool playing(size_t i) const;
  /// +1 when `team` attacks the goal at +x.
  int attack_sign(TeamColor team) const;
  bool live() const { return phase_ == Phase::kPlay; }
  bool finished() const { return phase_ == Phase::kPost && t_s_ >= phase_t_s_ + 1.0; }
  const TeamInfo& team(TeamColor c) const { return state_.team(c); }
  /// Commands, stage changes and game events since the last call.
  std::vector<GameNote> take_notes();

 private:
  enum class Phase : uint8_t { kSetup, kPlay, kGoalPause, kHalfTime, kPost };
  void enter(Phase p) {
    phase_ = p;
    phase_t_s_ = t_s_;
  }
  void set_command(Command c);
  void set_stage(Stage s);
  void start_kickoff(TeamColor team, RcjRefereeAction& action);
  bool end_of_half();
  void judge_play(const BallState& ball, const std::vector<RcjRobot>& robots, TeamColor last_touch_team,
                  RcjRefereeAction& action);
  bool judge_goal(const BallState& ball, TeamColor last_touch_team);
  void judge_progress(const BallState& ball, const std::vector<RcjRobot>& robots, RcjRefereeAction& action);
  void put_back_robots(const std::vector<RcjRobot>& robots, RcjRefereeAction& action);

  RcjRefereeConfig config_;
  RefereeMessage state_;
  Phase phase_ = Phase::kSetup;
  double t_s_ = 0.0;
  double phase_t_s_ = 0.0;
  double half_start_t_s_ = 0.0;
  bool half_started_ = false;
  int half_ = 1;
  bool started_ = false;
  bool yellow_attacks_positive_ = true;
  TeamColor kickoff_team_ = TeamColor::kYellow;
  Vec2 progress_anchor_m_ = Vec2::Zero();
  double progress_t_s_ = 0.0;
  std::vector<double> penalty_until_s_;
  std::vector<GameNote> notes_;
  int event_counter_ = 0;
};

}  // namespace kickscope::sim
