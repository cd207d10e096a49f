// Velocity tracking during `kickscope import`: commanded velocities and firmware estimates from a log's telemetry
// records (type 10100) against the robots' vision tracks, stored in the velocity tables of the match database.
#pragma once

#include <cstdint>
#include <string>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/core/result.h"

namespace kickscope::cli {

/// Reads `log_path` again, and for every robot with telemetry stores "command vs vision" (how the robot
/// followed its commands) and "vision vs firmware" (how good the firmware's own estimate was). Logs without
/// telemetry store nothing. Returns the number of robots analysed.
Result<int> import_velocity(const std::string& log_path, analysis::MatchDatabase& db, int64_t match_id);

}  // namespace kickscope::cli
