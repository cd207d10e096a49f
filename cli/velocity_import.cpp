// Velocity tracking during import (see velocity_import.h).
#include "velocity_import.h"

#include <algorithm>
#include <map>
#include <vector>

#include "kickscope/analyzer/velocity.h"
#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"

namespace kickscope::cli {

namespace {

struct RobotSeries {
  std::vector<analysis::PoseSample> poses;
  std::vector<analysis::LocalVelocitySample> command;
  std::vector<analysis::LocalVelocitySample> firmware;
};

// Detections of one robot by two overlapping cameras at nearly the same time become one pose (their mean).
void add_pose(std::vector<analysis::PoseSample>& poses, const analysis::PoseSample& p) {
  constexpr double kSameFrame_s = 0.004;
  if (!poses.empty() && std::abs(poses.back().t_s - p.t_s) < kSameFrame_s) {
    auto& q = poses.back();
    q.pos_m = 0.5 * (q.pos_m + p.pos_m);
    return;
  }
  poses.push_back(p);
}

}  // namespace

Result<int> import_velocity(const std::string& log_path, analysis::MatchDatabase& db, int64_t match_id) {
  auto reader = ssl_log::LogReader::open(log_path);
  if (!reader) return reader.error();
  ssl_log::MessageDecoder decoder;
  VisionPacket vision;
  std::vector<RobotTelemetry> telemetry;
  std::map<std::pair<int, uint32_t>, RobotSeries> robots;  // (team, id)
  bool any_telemetry = false;
  ssl_log::Record rec;
  while (reader->next(rec)) {
    if (rec.type == ssl_log::kKickscopeTelemetry) {
      if (!decoder.decode_telemetry(rec.payload, telemetry)) continue;  // counted by the main import pass
      any_telemetry = true;
      for (const auto& s : telemetry) {
        auto& r = robots[{static_cast<int>(s.team), s.id}];
        r.command.push_back({s.t_s, s.cmd_local_vel});
        r.firmware.push_back({s.t_s, s.est_local_vel});
      }
    } else if (rec.type == ssl_log::kVision2014 || rec.type == ssl_log::kVision2010) {
      if (!decoder.decode_vision(rec.payload, rec.type == ssl_log::kVision2010, vision) || !vision.detection) continue;
      for (const auto& d : vision.detection->robots) {
        if (!d.id || !d.orientation_rad) continue;
        add_pose(robots[{static_cast<int>(d.team), *d.id}].poses,
                 analysis::PoseSample{vision.detection->t_capture_s, d.pos_m, *d.orientation_rad});
      }
    }
  }
  if (!any_telemetry) return 0;
  if (auto s = analysis::ensure_velocity_tables(db); !s) return s.error();
  // Results of matches that were replaced or removed have no match any more.
  for (const char* table : {"velocity_tracking", "velocity_segments"}) {
    if (auto s = db.exec(std::string("DELETE FROM ") + table + " WHERE match_id NOT IN (SELECT id FROM matches)"); !s) {
      return s.error();
    }
  }
  int analysed = 0;
  constexpr double kVelocityWindow_s = 0.1;  // least-squares slope over +-50 ms of 60 Hz vision (about 6 frames)
  for (auto& [key, r] : robots) {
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
