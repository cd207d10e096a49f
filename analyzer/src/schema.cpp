// The match database's DDL and the text of its enums (see schema.h).
#include "kickscope/analyzer/schema.h"

namespace kickscope::analysis {
namespace {

constexpr const char* kMatchTables = R"sql(
CREATE TABLE IF NOT EXISTS matches (
  id INTEGER PRIMARY KEY,
  file_name TEXT NOT NULL,
  sha256 TEXT NOT NULL UNIQUE,
  division TEXT NOT NULL,
  yellow_team TEXT NOT NULL,
  blue_team TEXT NOT NULL,
  yellow_score INTEGER NOT NULL,
  blue_score INTEGER NOT NULL,
  t_start_s REAL NOT NULL,
  duration_s REAL NOT NULL,
  kickscope_version TEXT NOT NULL,
  imported_at TEXT NOT NULL DEFAULT (datetime('now'))
);
CREATE TABLE IF NOT EXISTS kicks (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  kick_idx INTEGER NOT NULL, t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
  team TEXT NOT NULL, robot_id INTEGER, speed_mps REAL NOT NULL, dir_x REAL NOT NULL, dir_y REAL NOT NULL,
  chipped INTEGER NOT NULL, PRIMARY KEY (match_id, kick_idx));
CREATE TABLE IF NOT EXISTS touches (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_start_s REAL NOT NULL, t_end_s REAL NOT NULL, team TEXT NOT NULL, robot_id INTEGER NOT NULL,
  x_m REAL NOT NULL, y_m REAL NOT NULL, controlled INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS possessions (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  possession_idx INTEGER NOT NULL, team TEXT NOT NULL, t_start_s REAL NOT NULL, t_end_s REAL NOT NULL,
  start_x_m REAL NOT NULL, start_y_m REAL NOT NULL, start_cause TEXT NOT NULL, end_cause TEXT NOT NULL,
  reached_attacking_third INTEGER NOT NULL, ended_in_shot INTEGER NOT NULL,
  PRIMARY KEY (match_id, possession_idx));
CREATE TABLE IF NOT EXISTS passes (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  pass_idx INTEGER NOT NULL, kick_idx INTEGER NOT NULL, team TEXT NOT NULL, kicker_id INTEGER NOT NULL,
  outcome TEXT NOT NULL, receiver_team TEXT, receiver_id INTEGER, t_receive_s REAL,
  receive_x_m REAL, receive_y_m REAL, intended_receiver_id INTEGER, PRIMARY KEY (match_id, pass_idx));
CREATE TABLE IF NOT EXISTS offside (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  pass_idx INTEGER NOT NULL, team TEXT NOT NULL, line_x_m REAL NOT NULL, receiver_x_m REAL NOT NULL,
  ball_x_m REAL NOT NULL, receiver_field_x_m REAL NOT NULL, receiver_field_y_m REAL NOT NULL,
  offside INTEGER NOT NULL, PRIMARY KEY (match_id, pass_idx));
CREATE TABLE IF NOT EXISTS shots (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  shot_idx INTEGER NOT NULL, kick_idx INTEGER NOT NULL, team TEXT NOT NULL, robot_id INTEGER,
  t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL, speed_mps REAL NOT NULL, outcome TEXT NOT NULL,
  third TEXT NOT NULL, lane TEXT NOT NULL, near INTEGER NOT NULL, zone TEXT NOT NULL,
  PRIMARY KEY (match_id, shot_idx));
CREATE TABLE IF NOT EXISTS goals (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  goal_idx INTEGER NOT NULL, t_s REAL NOT NULL, team TEXT NOT NULL, kick_idx INTEGER,
  kick_x_m REAL, kick_y_m REAL, revoked INTEGER NOT NULL, PRIMARY KEY (match_id, goal_idx));
CREATE TABLE IF NOT EXISTS attack_starts (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  possession_idx INTEGER NOT NULL, team TEXT NOT NULL, t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
  cause TEXT NOT NULL, third TEXT NOT NULL, lane TEXT NOT NULL, near INTEGER NOT NULL, zone TEXT NOT NULL,
  PRIMARY KEY (match_id, possession_idx));
CREATE TABLE IF NOT EXISTS offside_samples (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_s REAL NOT NULL, defending_team TEXT NOT NULL, line_x_m REAL NOT NULL);
CREATE TABLE IF NOT EXISTS referee_commands (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_s REAL NOT NULL, command TEXT NOT NULL, team TEXT NOT NULL, stage TEXT NOT NULL,
  ball_x_m REAL, ball_y_m REAL, designated_x_m REAL, designated_y_m REAL);
CREATE TABLE IF NOT EXISTS game_events (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_s REAL NOT NULL, type TEXT NOT NULL, by_team TEXT NOT NULL, by_bot INTEGER,
  x_m REAL, y_m REAL, kick_x_m REAL, kick_y_m REAL, speed_mps REAL, message TEXT);
CREATE TABLE IF NOT EXISTS tracked_samples (
  match_id INTEGER NOT NULL,
  t_s REAL NOT NULL, object TEXT NOT NULL, robot_id INTEGER, x_m REAL NOT NULL, y_m REAL NOT NULL,
  vx_mps REAL NOT NULL, vy_mps REAL NOT NULL);
CREATE TRIGGER IF NOT EXISTS matches_delete_tracked_samples AFTER DELETE ON matches
BEGIN DELETE FROM tracked_samples WHERE match_id = old.id; END;
CREATE INDEX IF NOT EXISTS touches_match ON touches(match_id, t_start_s);
CREATE INDEX IF NOT EXISTS shots_team_zone ON shots(match_id, team, zone);
CREATE INDEX IF NOT EXISTS goals_team ON goals(match_id, team);
CREATE INDEX IF NOT EXISTS attack_starts_team_zone ON attack_starts(match_id, team, zone);
CREATE INDEX IF NOT EXISTS offside_samples_team ON offside_samples(match_id, defending_team);
CREATE INDEX IF NOT EXISTS referee_commands_match ON referee_commands(match_id, t_s);
CREATE INDEX IF NOT EXISTS game_events_match ON game_events(match_id, type);
CREATE INDEX IF NOT EXISTS tracked_samples_match ON tracked_samples(match_id, t_s);
)sql";

constexpr const char* kVelocityTables = R"sql(
CREATE TABLE IF NOT EXISTS velocity_tracking (
  match_id INTEGER NOT NULL, team TEXT NOT NULL, robot_id INTEGER NOT NULL,
  reference TEXT NOT NULL, signal TEXT NOT NULL, axis TEXT NOT NULL,
  samples INTEGER NOT NULL, rmse REAL, max_abs_error REAL, latency_s REAL, peak_correlation REAL,
  rmse_aligned REAL, latency_reason TEXT, dead_time_s REAL, dead_time_spread_s REAL, dead_time_events INTEGER,
  response_s REAL, rmse_dead_time REAL, dead_time_basis TEXT, dead_time_reason TEXT,
  PRIMARY KEY (match_id, team, robot_id, reference, signal, axis));
CREATE TABLE IF NOT EXISTS velocity_segments (
  match_id INTEGER NOT NULL, team TEXT NOT NULL, robot_id INTEGER NOT NULL, signal TEXT NOT NULL,
  axis TEXT NOT NULL, t_start_s REAL NOT NULL, t_end_s REAL NOT NULL, from_value REAL NOT NULL,
  to_value REAL NOT NULL, cmd_rise_time_s REAL, rise_time_s REAL, overshoot REAL, settling_time_s REAL);
CREATE INDEX IF NOT EXISTS velocity_segments_robot ON velocity_segments (match_id, team, robot_id, signal);
)sql";

constexpr const char* kVelocitySamples = R"sql(
CREATE TABLE IF NOT EXISTS velocity_samples (
  match_id INTEGER, team TEXT, robot_id INTEGER, t_s REAL,
  cmd_vx_mps REAL, vision_vx_mps REAL, firmware_vx_mps REAL,
  cmd_vy_mps REAL, vision_vy_mps REAL, firmware_vy_mps REAL,
  cmd_omega_radps REAL, vision_omega_radps REAL, firmware_omega_radps REAL);
CREATE INDEX IF NOT EXISTS velocity_samples_robot ON velocity_samples (match_id, team, robot_id, t_s);
)sql";

constexpr const char* kRobotCommands = R"sql(
CREATE TABLE IF NOT EXISTS robot_commands (
  match_id INTEGER, t_s REAL, team TEXT, robot_id INTEGER,
  vx_mps REAL, vy_mps REAL, omega_radps REAL, kick_speed_mps REAL, chip INTEGER, dribbler INTEGER);
CREATE INDEX IF NOT EXISTS robot_commands_robot ON robot_commands (match_id, team, robot_id, t_s);
)sql";

constexpr const char* kRefereeTables = R"sql(
CREATE TABLE IF NOT EXISTS referee_match (
  match_id INTEGER PRIMARY KEY, packets INTEGER, repeated_packets INTEGER, start_t_s REAL, duration_s REAL,
  playing_time_s REAL, starts_mid_match INTEGER, extra_time INTEGER, shootout INTEGER, stages TEXT);
CREATE TABLE IF NOT EXISTS referee_phases (
  match_id INTEGER, idx INTEGER, stage TEXT, command TEXT, for_team TEXT, start_t_s REAL, duration_s REAL,
  robot_substitution INTEGER, events TEXT, PRIMARY KEY (match_id, idx));
CREATE TABLE IF NOT EXISTS referee_team_stats (
  match_id INTEGER, team TEXT, name TEXT, goals INTEGER, goals_in_log INTEGER, goals_revoked INTEGER,
  conceded_goals INTEGER, fouls INTEGER, foul_counter INTEGER, yellow_cards INTEGER, red_cards INTEGER,
  max_active_yellow_cards INTEGER, timeouts_taken INTEGER, timeouts_left INTEGER, timeout_time_s REAL,
  penalty_shots INTEGER, penalty_goals INTEGER, ball_placements INTEGER, ball_placements_failed INTEGER,
  ball_placement_time_s REAL, PRIMARY KEY (match_id, team));
CREATE TABLE IF NOT EXISTS referee_fouls (
  match_id INTEGER, team TEXT, category TEXT, event_type TEXT, count INTEGER);
CREATE INDEX IF NOT EXISTS referee_fouls_match ON referee_fouls (match_id);
CREATE TABLE IF NOT EXISTS referee_time (
  match_id INTEGER, command_group TEXT, playing_s REAL, total_s REAL, PRIMARY KEY (match_id, command_group));
)sql";

constexpr const char* kRefereeTableNames[] = {"referee_match", "referee_phases", "referee_team_stats", "referee_fouls",
                                              "referee_time"};

/// The value of `all` whose to_string() is `text`.
template <class Enum, size_t N>
std::optional<Enum> find_text(std::string_view text, const std::array<Enum, N>& all) {
  for (Enum e : all) {
    if (to_string(e) == text) return e;
  }
  return std::nullopt;
}

}  // namespace

std::string_view match_tables_sql() {
  return kMatchTables;
}
std::string_view velocity_tables_sql() {
  return kVelocityTables;
}
std::string_view velocity_samples_sql() {
  return kVelocitySamples;
}
std::string_view robot_commands_sql() {
  return kRobotCommands;
}
std::string_view referee_tables_sql() {
  return kRefereeTables;
}
std::span<const char* const> referee_table_names() {
  return kRefereeTableNames;
}

template <>
std::optional<TeamColor> from_text<TeamColor>(std::string_view text) {
  return find_text(text, std::array{TeamColor::kYellow, TeamColor::kBlue, TeamColor::kUnknown});
}
template <>
std::optional<FieldKind> from_text<FieldKind>(std::string_view text) {
  return find_text(text, std::array{FieldKind::kSslDivisionA, FieldKind::kSslDivisionB, FieldKind::kRoboCupJunior,
                                    FieldKind::kFromLog});
}
template <>
std::optional<StartCause> from_text<StartCause>(std::string_view text) {
  return find_text(text, kStartCauses);
}
template <>
std::optional<EndCause> from_text<EndCause>(std::string_view text) {
  return find_text(text, kEndCauses);
}
template <>
std::optional<PassOutcome> from_text<PassOutcome>(std::string_view text) {
  return find_text(text, kPassOutcomes);
}
template <>
std::optional<ShotOutcome> from_text<ShotOutcome>(std::string_view text) {
  return find_text(text, kShotOutcomes);
}
template <>
std::optional<Axis> from_text<Axis>(std::string_view text) {
  return find_text(text, kAxes);
}
template <>
std::optional<Command> from_text<Command>(std::string_view text) {
  for (int32_t v = 0; is_known(static_cast<Command>(v)); ++v) {
    if (to_string(static_cast<Command>(v)) == text) return static_cast<Command>(v);
  }
  return std::nullopt;
}

}  // namespace kickscope::analysis
