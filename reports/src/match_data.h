// The rows a report draws, loaded from the match database by column name (schema: docs/analysis.md).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/analyzer/schema.h"
#include "kickscope/analyzer/sqlite.h"
#include "kickscope/core/field.h"
#include "kickscope/core/result.h"
#include "kickscope/core/world.h"

namespace kickscope::reports::detail {

/// A match as the report draws it: its row (t_start_s is the origin of figure times) and its field.
struct MatchMeta : analysis::MatchRow {
  FieldGeometry field;
  bool field_from_log = false;  ///< geometry read from columns of the matches table
};

struct ShotRow {
  TeamColor team = TeamColor::kUnknown;
  std::optional<int64_t> robot_id;
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  std::optional<Vec2> end_m;  ///< where the ball ended (stored column, else from the ball track)
  double speed_mps = 0.0;
  std::optional<analysis::ShotOutcome> outcome;  ///< nullopt for a text this kickscope does not write
  std::string zone;
};

struct PossessionRow {
  TeamColor team = TeamColor::kUnknown;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
};

struct AttackStartRow {
  TeamColor team = TeamColor::kUnknown;
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  std::optional<analysis::StartCause> cause;  ///< nullopt for a text this kickscope does not write
  std::string zone;
};

struct OffsideSampleRow {
  TeamColor defending = TeamColor::kUnknown;
  double line_x_m = 0.0;  ///< attackers' attack frame: x grows towards the defended goal
};

struct OffsideDecisionRow {
  TeamColor team = TeamColor::kUnknown;  ///< passing team
  double line_x_m = 0.0;
  double receiver_x_m = 0.0;
  bool offside = false;
};

struct GoalRow {
  TeamColor team = TeamColor::kUnknown;
  double t_s = 0.0;
  bool revoked = false;
};

struct BallSample {
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
};

/// One robot's velocity over time: a commanded series and the series it is compared with, same times.
struct VelocityAxis {
  std::string name;                         ///< column suffix, e.g. "vx_mps"
  std::string unit;                         ///< "m/s", "rad/s" or ""
  std::vector<std::string> series_names;    ///< "cmd", "meas", ... (column prefixes), cmd first
  std::vector<std::vector<double>> values;  ///< per series, per sample (NaN where NULL)
};
struct VelocityRobot {
  TeamColor team = TeamColor::kUnknown;
  int64_t robot_id = 0;
  std::vector<double> t_s;
  std::vector<VelocityAxis> axes;
};

/// One row of the velocity analysis' summary table (velocity_tracking): `signal` against `reference` on one axis.
struct VelocityMetricRow {
  TeamColor team = TeamColor::kUnknown;
  int64_t robot_id = 0;
  std::string reference;  ///< "command", "vision", ...
  std::string signal;     ///< "vision", "encoder", "fused", ...
  std::string axis;       ///< "forward", "left", "angular"
  int64_t samples = 0;
  double rmse = 0.0;           ///< m/s (rad/s for angular); NaN when NULL
  double max_abs_error = 0.0;  ///< same unit; NaN when NULL
  double latency_s = 0.0;      ///< NaN when NULL (reference too steady, or at the search bound)
  std::string latency_reason;  ///< why latency_s is NULL, when the analysis said ("at the search bound")
  /// Dead time, its spread (interquartile range), the onsets it rests on, the response (time constant) and the
  /// error with both removed; NaN / 0 where not identified (or the table predates them), then dead_time_reason.
  double dead_time_s = std::numeric_limits<double>::quiet_NaN();
  double dead_time_spread_s = std::numeric_limits<double>::quiet_NaN();
  int64_t dead_time_events = 0;
  double response_s = std::numeric_limits<double>::quiet_NaN();
  double rmse_dead_time = std::numeric_limits<double>::quiet_NaN();
  std::string dead_time_basis;   ///< which comparison, e.g. "limiter-shaped command"
  std::string dead_time_reason;  ///< "too little excitation", "commands saturated", "at the search bound"
};

/// One referee game phase (table referee_phases, written by the import's referee statistics).
struct PhaseRow {
  std::string stage;
  std::optional<Command> command;  ///< nullopt for a text this kickscope does not write
  double start_t_s = 0.0;
  double duration_s = 0.0;
  bool robot_substitution = false;
};

/// Per-team referee figures (table referee_team_stats).
struct RefereeTeamRow {
  TeamColor team = TeamColor::kUnknown;
  int64_t goals = 0, conceded = 0, fouls = 0, yellow_cards = 0, red_cards = 0, timeouts_taken = 0;
  double timeout_time_s = 0.0;
  int64_t penalty_shots = 0, penalty_goals = 0, ball_placements = 0;
  double ball_placement_time_s = 0.0;
};

struct MatchData {
  MatchMeta meta;
  std::vector<PhaseRow> phases;  ///< empty when the database has no referee statistics
  std::vector<RefereeTeamRow> referee_teams;
  std::vector<ShotRow> shots;
  std::vector<PossessionRow> possessions;
  std::vector<AttackStartRow> attack_starts;
  std::vector<OffsideSampleRow> offside_samples;
  std::vector<OffsideDecisionRow> offside_decisions;
  std::vector<GoalRow> goals;
  std::vector<BallSample> ball;
  std::vector<VelocityRobot> velocity;
  std::vector<VelocityMetricRow> velocity_metrics;  ///< from velocity_tracking, when present
  std::string velocity_table;                       ///< the table the velocity series came from; empty when none
  std::string velocity_note;                        ///< why there is no velocity figure, when there is none
  std::vector<std::string> notes;  ///< event tables absent from the database (their figures are drawn empty)
};

/// The text an enum read from the database is stored as ("" for a text this kickscope does not write).
template <class Enum>
std::string stored_text(const std::optional<Enum>& value) {
  return value ? std::string(to_string(*value)) : std::string();
}

/// The colour of a team column; kUnknown for any other text.
TeamColor team_from_text(const std::string& s);
/// Geometry for a division text of the matches table ("ssl-div-a", "ssl-div-b", "rcj"); Division B otherwise.
FieldGeometry field_for_division(const std::string& division);

/// The match database at `path` opened for reading (query-only): "path: no such database" when the file is
/// missing; "path: sqlite: ..." when it is not a database.
Result<analysis::Connection> open_database(const std::string& path);

/// The matches, in id order; only `only_id` when given ("path: no match N" when it is absent).
Result<std::vector<MatchMeta>> load_matches(const analysis::Connection& db, std::optional<int64_t> only_id);
Result<MatchData> load_match(const analysis::Connection& db, const MatchMeta& meta);

}  // namespace kickscope::reports::detail
