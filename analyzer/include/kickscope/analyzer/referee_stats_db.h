// Referee statistics in the match database: tables referee_match, referee_phases, referee_team_stats,
// referee_fouls and referee_time, keyed by matches.id and created on demand beside the analyzer's tables.
#pragma once

#include <cstdint>
#include <string>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats.h"
#include "kickscope/core/result.h"

namespace kickscope::analysis {

Status ensure_referee_stats_tables(MatchDatabase& db);
/// Replaces the stored statistics of `match_id` (inside a savepoint, so it can join an open transaction).
Status store_referee_stats(MatchDatabase& db, int64_t match_id, const RefereeStats& stats);
/// Removes statistics whose match no longer exists (replaced or deleted matches).
Status prune_referee_stats(MatchDatabase& db);

/// Text tables (what `kickscope analyze` prints) and a JSON object, from the stored figures of one match.
Result<std::string> format_referee_stats(MatchDatabase& db, int64_t match_id);
Result<std::string> referee_stats_json(MatchDatabase& db, int64_t match_id);

}  // namespace kickscope::analysis
