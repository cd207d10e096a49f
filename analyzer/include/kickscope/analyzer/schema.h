// The match database's schema: every table's DDL, the schema version, the match row and the text of the enums
// stored in its columns (schema: docs/analysis.md). Text of enum values appears only here and in SQL.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "kickscope/analyzer/events.h"
#include "kickscope/analyzer/velocity.h"
#include "kickscope/core/field.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis {

/// The version of the match database schema this code writes, kept in the file as `PRAGMA user_version`. A
/// database written before versions were kept has 0 and kickscope's tables; it is read as it is and a writer
/// sets its version. A higher version is refused (written by a newer kickscope).
inline constexpr int kSchemaVersion = 1;

/// A row of the matches table. The analyzer reads every column; the reports read the ones a figure shows and
/// leave sha256 and kickscope_version empty.
struct MatchRow {
  int64_t id = 0;
  std::string file_name;
  std::string sha256;
  std::string division;  ///< to_string(FieldKind): "ssl-div-a", "ssl-div-b", "rcj"
  std::string yellow_team;
  std::string blue_team;
  int64_t yellow_score = 0;
  int64_t blue_score = 0;
  double t_start_s = 0.0;  ///< match clock origin (log time of its first frame)
  double duration_s = 0.0;
  std::string kickscope_version;
};

/// DDL of the analyzer's tables: matches, its events (kicks, touches, possessions, passes, offside, shots, goals,
/// attack_starts, referee_commands, game_events), offside_samples and tracked_samples, with their indexes and
/// the trigger that deletes a match's tracked samples. Every statement is IF NOT EXISTS.
std::string_view match_tables_sql();
/// DDL of velocity_tracking and velocity_segments (results of the velocity analysis).
std::string_view velocity_tables_sql();
/// DDL of velocity_samples (the commanded, vision and firmware velocities the report plots).
std::string_view velocity_samples_sql();
/// DDL of robot_commands (the commands of a CSV dataset's commanding team).
std::string_view robot_commands_sql();
/// DDL of the referee statistics tables, named by referee_table_names().
std::string_view referee_tables_sql();
std::span<const char* const> referee_table_names();

/// The value whose to_string() is `text`; nullopt for any other text (a database of another kickscope).
template <class Enum>
std::optional<Enum> from_text(std::string_view text);
template <>
std::optional<TeamColor> from_text<TeamColor>(std::string_view text);
template <>
std::optional<FieldKind> from_text<FieldKind>(std::string_view text);
template <>
std::optional<StartCause> from_text<StartCause>(std::string_view text);
template <>
std::optional<EndCause> from_text<EndCause>(std::string_view text);
template <>
std::optional<PassOutcome> from_text<PassOutcome>(std::string_view text);
template <>
std::optional<ShotOutcome> from_text<ShotOutcome>(std::string_view text);
template <>
std::optional<Axis> from_text<Axis>(std::string_view text);
template <>
std::optional<Command> from_text<Command>(std::string_view text);

/// Every value of the enums above, in declaration order (legends list them in this order).
inline constexpr std::array<ShotOutcome, 5> kShotOutcomes = {
    ShotOutcome::kGoal, ShotOutcome::kSaved, ShotOutcome::kBlocked, ShotOutcome::kMissed, ShotOutcome::kWide};
inline constexpr std::array<StartCause, 5> kStartCauses = {
    StartCause::kWon, StartCause::kKickOff, StartCause::kFreeKick, StartCause::kPenalty, StartCause::kForceStart};
inline constexpr std::array<EndCause, 3> kEndCauses = {EndCause::kLost, EndCause::kStoppage, EndCause::kMatchEnd};
inline constexpr std::array<PassOutcome, 4> kPassOutcomes = {PassOutcome::kCompleted, PassOutcome::kIntercepted,
                                                             PassOutcome::kUnreceived, PassOutcome::kRetouched};

}  // namespace kickscope::analysis
