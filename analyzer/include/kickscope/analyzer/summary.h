// Summary tables over the match database: goals per team, shots per zone with success rates, attack
// starts per team and zone, offside passes and the average offside line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/analyzer/match_db.h"

namespace kickscope::analysis {

struct TeamCount {
  std::string team;  ///< team name (the colour when the log names none)
  int64_t count = 0;
};

struct ShotZoneRow {
  std::string team;
  std::string zone;
  int64_t shots = 0;
  double percent = 0.0;  ///< of the team's shots
  int64_t goals = 0;
  int64_t wide = 0;           ///< shots with outcome wide (their path missed the goal)
  double success_rate = 0.0;  ///< goals / shots: every shot not scored, wide ones included, is unsuccessful
};

struct AttackZoneRow {
  std::string team;
  std::string zone;
  int64_t starts = 0;
  double percent = 0.0;  ///< of the team's attack starts
};

struct OffsideRow {
  std::string team;    ///< the passing team
  int64_t passes = 0;  ///< completed passes with a decision
  int64_t offside = 0;
  std::optional<double> average_line_x_m;  ///< the line the team faced, from the running-play samples
};

struct MatchSummary {
  std::vector<MatchRow> matches;
  std::vector<TeamCount> goals;
  std::vector<ShotZoneRow> shots;
  std::vector<AttackZoneRow> attack_starts;
  std::vector<OffsideRow> offside;
};

/// One match (`match_id`) or all of them.
Result<MatchSummary> summarize(MatchDatabase& db, std::optional<int64_t> match_id);
std::string to_text(const MatchSummary& summary);
std::string to_json(const MatchSummary& summary);
/// What `kickscope analyze` prints: the summary tables (to_text), then each match's referee statistics.
Result<std::string> summary_text(MatchDatabase& db, const MatchSummary& summary);

}  // namespace kickscope::analysis
