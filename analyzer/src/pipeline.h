// Private hand-offs between the streaming detectors and the classification stage of the match analysis.
#pragma once

#include <optional>
#include <vector>

#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"

namespace kickscope::analysis::detail {

/// The ball leaving the playing area (crossing point on the line, interpolated).
struct BallOut {
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  int side = 0;  ///< +1 / -1: over the goal line at +x / -x; 0: over a touch line
  bool between_posts = false;
};

/// The ball inside the third next to the goal on `side` (+1: x > length/6) from t_enter_s to t_exit_s.
struct ThirdVisit {
  int side = 0;
  double t_enter_s = 0.0;
  double t_exit_s = 0.0;
};

struct ScoreChange {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  int delta = 0;  ///< +1 per goal, -1 per revoked goal
};

struct SidesChange {
  double t_s = 0.0;
  bool blue_on_positive_half = false;
};

struct GoalkeeperChange {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
};

/// Everything the streaming stage hands to the classification stage; all lists are small (per event).
struct RawEvents {
  std::vector<Kick> kicks;
  std::vector<Touch> touches;
  std::vector<BallOut> outs;
  std::vector<ThirdVisit> visits;
  std::vector<ScoreChange> scores;
  std::vector<SidesChange> sides;
  std::vector<GoalkeeperChange> goalkeepers;
  std::vector<RefereeCommandEvent> commands;
  std::vector<GameEventRecord> game_events;
  /// Sides inferred from where the teams' robots were when the referee never said (true: blue at +x).
  bool inferred_blue_on_positive_half = false;
  bool have_referee = false;
};

/// Attack direction of `team` at t_s (+1: attacks the goal at +x).
int attack_dir(const RawEvents& raw, TeamColor team, double t_s);

/// True for commands after which the ball is in play.
bool is_running_command(Command command);

/// The classification stage: possessions, passes, shots, goals, attack starts, offside decisions.
void classify(const AnalysisConfig& config, const FieldGeometry& field, RawEvents& raw, MatchResult& out);

}  // namespace kickscope::analysis::detail
