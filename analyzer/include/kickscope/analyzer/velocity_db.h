// Velocity-tracking results in the match database: tables velocity_tracking and velocity_segments, keyed by the
// match id the analyzer assigns (matches.id), created on demand next to the analyzer's own tables.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/velocity.h"
#include "kickscope/core/result.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis {

/// One row of velocity_tracking: `signal` compared with `reference` on one axis, e.g. reference "command",
/// signal "vision" (how the robot followed its command) or reference "vision", signal "encoder" / "fused" /
/// "firmware" (how good a velocity estimate was).
struct VelocityRow {
  int64_t match_id = 0;
  std::string team;  ///< "yellow", "blue" or a source's own label
  int64_t robot_id = 0;
  std::string reference;
  std::string signal;
  Axis axis = Axis::kForward;
  AxisMetrics metrics;
};

struct VelocitySegmentRow {
  int64_t match_id = 0;
  std::string team;
  int64_t robot_id = 0;
  std::string signal;  ///< compared with the command
  StepSegment segment;
};

struct VelocityTables {
  std::vector<VelocityRow> rows;
  std::vector<VelocitySegmentRow> segments;
};

/// Creates velocity_tracking and velocity_segments if they do not exist.
Status ensure_velocity_tables(MatchDatabase& db);
/// Creates velocity_samples (the time series the report plots, written by the import) if it does not exist.
Status ensure_velocity_samples_table(MatchDatabase& db);

/// Replaces the results of (match, team, robot, reference, signal) by `report` in one transaction. Segments are
/// stored only when the reference is "command".
Status store_velocity(MatchDatabase& db, int64_t match_id, std::string_view team, int64_t robot_id,
                      std::string_view reference, std::string_view signal, const TrackingReport& report);

/// The stored results, optionally of one match and/or one robot, ordered by match, team, robot.
Result<VelocityTables> load_velocity(MatchDatabase& db, std::optional<int64_t> match_id,
                                     std::optional<int64_t> robot_id);

/// Fixed-width text tables (what `kickscope velocity` prints). Speeds in m/s (rad/s for angular), times in ms.
std::string format_velocity_tables(const VelocityTables& tables);

}  // namespace kickscope::analysis
