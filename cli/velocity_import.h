// Velocity tracking during `kickscope import`: commanded velocities and firmware estimates from a log's telemetry
// records (type 10100) against the robots' vision tracks, stored in the velocity tables of the match database.
#pragma once

#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/velocity.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"
#include "kickscope/core/world.h"

namespace kickscope::cli {

/// Collects, in log order, the telemetry samples and vision poses of every robot. Memory grows with the
/// telemetry in the log (simulated logs carry it at 100 Hz): about 100 bytes per robot and telemetry sample.
class VelocityCollector {
 public:
  void add_telemetry(std::span<const RobotTelemetry> samples);
  void add_detection(const DetectionFrame& frame);
  bool has_telemetry() const { return has_telemetry_; }
  /// For every robot with telemetry stores "command vs vision" (how the robot followed its commands) and
  /// "vision vs firmware" (how good the firmware's own estimate was). Returns the number of robots analysed.
  Result<int> store(analysis::MatchDatabase& db, int64_t match_id);

 private:
  struct RobotSeries {
    std::vector<analysis::PoseSample> poses;
    std::vector<analysis::LocalVelocitySample> command;
    std::vector<analysis::LocalVelocitySample> firmware;
  };
  Status store_samples(analysis::MatchDatabase& db, int64_t match_id, const std::string& team, int64_t robot_id,
                       const RobotSeries& r, const std::vector<analysis::LocalVelocitySample>& measured);

  std::map<std::pair<int, uint32_t>, RobotSeries> robots_;  // (team, id)
  bool has_telemetry_ = false;
};

}  // namespace kickscope::cli
