// The robot_commands table of the match database: every command a dataset recorded for its team's robots.
#pragma once

#include <cstdint>
#include <functional>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"

namespace kickscope::analysis {

/// Replaces the match's rows of robot_commands (created on demand) with the commands `next` yields, in its
/// order: match_id, t_s, team, robot_id, vx_mps, vy_mps, omega_radps (robot frame: x forward, y left),
/// kick_speed_mps (0: none), chip, dribbler (0/1). Call inside the match's transaction.
Status store_robot_commands(MatchDatabase& db, int64_t match_id, const std::function<bool(RobotCommand&)>& next);

}  // namespace kickscope::analysis
