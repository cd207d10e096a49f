// The simulator's referee: a simplified SSL game controller (kick-offs, goals, ball out, ball placement, free
// kicks, no progress, two halves) that produces the Referee message state.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/referee.h"

namespace kickscope::sim {

struct GameControllerConfig {
  FieldGeometry field;
  double start_t_s = 0.0;        ///< Unix seconds of the first packet
  double half_duration_s = 300;  ///< playing time of each half
  double half_time_break_s = 10;
  std::string yellow_name = "Yellow";
  std::string blue_name = "Blue";
  uint32_t yellow_goalkeeper = 0;
  uint32_t blue_goalkeeper = 0;
  bool yellow_can_place_ball = true;
  bool blue_can_place_ball = true;
  double placement_timeout_s = 15.0;    ///< then the ball is teleported (PLACEMENT_FAILED)
  double free_kick_timeout_s = 10.0;    ///< Division B: free kick not taken -> FORCE_START
  double no_progress_timeout_s = 10.0;  ///< ball moved less than 0.1 m -> STOP, then FORCE_START
  double ball_radius_m = 0.0215;
};

/// What the game controller sees of the world at each step.
struct GameInput {
  Vec2 ball_pos_m = Vec2::Zero();
  Vec2 ball_vel_mps = Vec2::Zero();
  double ball_z_m = 0.0;
  bool ball_held = false;  ///< a robot's dribbler holds the ball
  TeamColor last_touch_team = TeamColor::kUnknown;
  std::optional<uint32_t> last_touch_bot;
  TeamColor last_kick_team = TeamColor::kUnknown;
  std::optional<uint32_t> last_kick_bot;
  std::optional<Vec2> last_kick_pos_m;
};

/// Something the world must do now (the controller cannot move the ball itself).
struct GameAction {
  std::optional<Vec2> teleport_ball_m;  ///< put the ball here at rest
};

/// A command change or game event, for the ground truth.
struct GameNote {
  double t_s = 0.0;
  std::optional<Command> command;
  std::optional<Stage> stage;
  std::optional<GameEvent> event;
};

class GameController {
 public:
  explicit GameController(const GameControllerConfig& config);

  /// Advances the game to Unix time t_s (called every physics step with increasing t_s).
  GameAction update(double t_s, const GameInput& input);

  /// The Referee packet for time t_s.
  RefereeMessage packet(double t_s) const;

  Command command() const { return state_.command; }
  Stage stage() const { return state_.stage; }
  bool finished() const { return state_.stage == Stage::kPostGame && t_s_ >= post_game_end_t_s_; }
  bool blue_on_positive_half() const { return blue_positive_; }
  /// +1 when `team` defends the goal at +x.
  int defended_side(TeamColor team) const;
  /// True while the ball is in play (after NORMAL_START / FORCE_START, or a free kick once the ball moved).
  bool ball_in_play() const { return in_play_; }
  const std::optional<Vec2>& designated_position() const { return state_.designated_position_m; }
  const TeamInfo& team(TeamColor c) const { return state_.team(c); }

  /// Notes since the last call (commands, stage changes, events), cleared by the call.
  std::vector<GameNote> take_notes();

 private:
  enum class Phase : uint8_t {
    kPreGame,
    kKickoffPrepare,
    kRunning,
    kStopBeforeKickoff,
    kStopBeforePlacement,
    kPlacing,
    kStopBeforeFreeKick,
    kFreeKick,
    kStopBeforeForceStart,
    kHalfTime,
    kPostGame,
  };

  void set_command(Command c, std::optional<Command> next = std::nullopt);
  void set_stage(Stage s);
  void add_event(GameEvent e);
  void enter(Phase p) {
    phase_ = p;
    phase_t_s_ = t_s_;
  }
  double in_phase_s() const { return t_s_ - phase_t_s_; }
  void start_play(Command start_command);
  void schedule_free_kick(TeamColor team, const Vec2& position_m);
  bool end_of_half();
  void advance_phase(const GameInput& in, GameAction& action);
  void start_placement_or_free_kick(GameAction& action);
  void judge_placement(const GameInput& in, GameAction& action);
  bool judge_goal(const GameInput& in);
  bool judge_ball_out(const GameInput& in);
  void judge_progress(const Vec2& ball_pos_m);

  GameControllerConfig config_;
  RefereeMessage state_;
  Phase phase_ = Phase::kPreGame;
  double t_s_ = 0.0;
  double phase_t_s_ = 0.0;
  double stage_start_t_s_ = 0.0;
  double stage_length_s_ = 0.0;
  double post_game_end_t_s_ = 0.0;
  bool blue_positive_ = true;
  bool in_play_ = false;
  TeamColor kickoff_team_ = TeamColor::kBlue;
  TeamColor free_kick_team_ = TeamColor::kUnknown;
  Vec2 free_kick_pos_m_ = Vec2::Zero();
  Vec2 progress_anchor_m_ = Vec2::Zero();
  double progress_t_s_ = 0.0;
  double placement_ok_since_s_ = -1.0;
  int event_counter_ = 0;
  std::vector<GameNote> notes_;
};

}  // namespace kickscope::sim
