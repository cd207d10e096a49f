// Velocity tracking during import (see velocity_import.h).
#include "velocity_import.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kickscope/analyzer/velocity_db.h"

namespace kickscope::cli {

void VelocityCollector::add_telemetry(std::span<const RobotTelemetry> samples) {
  has_telemetry_ = has_telemetry_ || !samples.empty();
  for (const auto& s : samples) {
    auto& r = robots_[{static_cast<int>(s.team), s.id}];
    r.command.push_back({s.t_s, s.cmd_local_vel});
    r.firmware.push_back({s.t_s, s.est_local_vel});
  }
}

void VelocityCollector::add_detection(const DetectionFrame& frame) {
  // Only robots that have telemetry are analysed; logs without telemetry keep no poses at all.
  if (!has_telemetry_) return;
  constexpr double kSameFrame_s = 0.004;  // two overlapping cameras seeing one robot: one pose (their mean)
  for (const auto& d : frame.robots) {
    if (!d.id || !d.orientation_rad) continue;
    auto it = robots_.find({static_cast<int>(d.team), *d.id});
    if (it == robots_.end()) continue;
    auto& poses = it->second.poses;
    if (!poses.empty() && std::abs(poses.back().t_s - frame.t_capture_s) < kSameFrame_s) {
      poses.back().pos_m = 0.5 * (poses.back().pos_m + d.pos_m);
      continue;
    }
    poses.push_back(analysis::PoseSample{frame.t_capture_s, d.pos_m, *d.orientation_rad});
  }
}

Result<int> VelocityCollector::store(analysis::MatchDatabase& db, int64_t match_id) {
  if (!has_telemetry_) return 0;
  if (auto s = analysis::ensure_velocity_tables(db); !s) return s.error();
  // Results of matches that were replaced or removed have no match any more.
  for (const char* table : {"velocity_tracking", "velocity_segments"}) {
    if (auto s = db.exec(std::string("DELETE FROM ") + table + " WHERE match_id NOT IN (SELECT id FROM matches)"); !s) {
      return s.error();
    }
  }
  int analysed = 0;
  constexpr double kVelocityWindow_s = 0.1;  // least-squares slope over +-50 ms of 60 Hz vision (about 6 frames)
  for (auto& [key, r] : robots_) {
    if (r.command.empty() || r.poses.size() < 10) continue;
    std::sort(r.poses.begin(), r.poses.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
    const auto measured = analysis::local_velocity_from_poses(r.poses, kVelocityWindow_s);
    if (measured.empty()) continue;
    const std::string team(to_string(static_cast<TeamColor>(key.first)));
    const auto id = static_cast<int64_t>(key.second);
    const auto followed = analysis::track_velocity(r.command, measured);
    if (auto s = analysis::store_velocity(db, match_id, team, id, "command", "vision", followed); !s) return s.error();
    const auto estimate = analysis::track_velocity(measured, r.firmware);
    if (auto s = analysis::store_velocity(db, match_id, team, id, "vision", "firmware", estimate); !s) {
      return s.error();
    }
    ++analysed;
  }
  return analysed;
}

}  // namespace kickscope::cli
