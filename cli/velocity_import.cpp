// Velocity tracking during import (see velocity_import.h).
#include "velocity_import.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <sqlite3.h>

#include "kickscope/analyzer/velocity_db.h"

namespace kickscope::cli {

namespace {

constexpr const char* kSamplesSchema = R"sql(
CREATE TABLE IF NOT EXISTS velocity_samples (
  match_id INTEGER, team TEXT, robot_id INTEGER, t_s REAL,
  cmd_vx_mps REAL, vision_vx_mps REAL, firmware_vx_mps REAL,
  cmd_vy_mps REAL, vision_vy_mps REAL, firmware_vy_mps REAL,
  cmd_omega_radps REAL, vision_omega_radps REAL, firmware_omega_radps REAL);
CREATE INDEX IF NOT EXISTS velocity_samples_robot ON velocity_samples (match_id, team, robot_id, t_s);
)sql";

// Linear interpolation of a time-sorted series at t; nullopt outside it or across a gap longer than max_gap_s.
std::optional<Vec3> at(const std::vector<analysis::LocalVelocitySample>& s, double t, double max_gap_s) {
  auto it = std::lower_bound(s.begin(), s.end(), t, [](const auto& a, double v) { return a.t_s < v; });
  if (it == s.end() || it == s.begin()) return std::nullopt;
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (b.t_s - a.t_s > max_gap_s) return std::nullopt;
  const double w = (t - a.t_s) / (b.t_s - a.t_s);
  return a.vel + w * (b.vel - a.vel);
}

}  // namespace

void VelocityCollector::add_telemetry(std::span<const RobotTelemetry> samples) {
  has_telemetry_ = has_telemetry_ || !samples.empty();
  for (const auto& s : samples) {
    auto& r = robots_[{static_cast<int>(s.team), s.id}];
    r.command.push_back({s.t_s, s.cmd_local_vel});
    if (s.est_local_vel) r.firmware.push_back({s.t_s, *s.est_local_vel});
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

// Time series for the report's plots: command, vision-measured and firmware velocities every kSampleDt_s.
Status VelocityCollector::store_samples(analysis::MatchDatabase& db, int64_t match_id, const std::string& team,
                                        int64_t robot_id, const RobotSeries& r,
                                        const std::vector<analysis::LocalVelocitySample>& measured) {
  constexpr double kSampleDt_s = 0.05;
  constexpr double kMaxGap_s = 0.1;
  auto st = db.prepare("INSERT INTO velocity_samples VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return st.error();
  if (auto s = db.exec("SAVEPOINT velocity_samples"); !s) return s;
  double next_t = r.command.front().t_s;
  // Firmware estimates are either in every telemetry sample (then index-aligned with the commands) or in none.
  const bool has_firmware = r.firmware.size() == r.command.size();
  for (size_t i = 0; i < r.command.size(); ++i) {
    const double t = r.command[i].t_s;
    if (t < next_t) continue;
    next_t = t + kSampleDt_s;
    sqlite3_stmt* q = st->get();
    sqlite3_bind_int64(q, 1, match_id);
    sqlite3_bind_text(q, 2, team.c_str(), static_cast<int>(team.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(q, 3, robot_id);
    sqlite3_bind_double(q, 4, t);
    const auto meas = at(measured, t, kMaxGap_s);
    for (int axis = 0; axis < 3; ++axis) {
      sqlite3_bind_double(q, 5 + 3 * axis, r.command[i].vel[axis]);
      if (meas) {
        sqlite3_bind_double(q, 6 + 3 * axis, (*meas)[axis]);
      } else {
        sqlite3_bind_null(q, 6 + 3 * axis);
      }
      if (has_firmware) {
        sqlite3_bind_double(q, 7 + 3 * axis, r.firmware[i].vel[axis]);
      } else {
        sqlite3_bind_null(q, 7 + 3 * axis);
      }
    }
    const int rc = sqlite3_step(q);
    sqlite3_reset(q);
    if (rc != SQLITE_DONE) {
      const std::string msg = sqlite3_errmsg(db.handle());
      (void)db.exec("ROLLBACK TO velocity_samples");
      (void)db.exec("RELEASE velocity_samples");
      return Error{"velocity samples: " + msg};
    }
  }
  return db.exec("RELEASE velocity_samples");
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
  if (auto s = db.exec(kSamplesSchema); !s) return s.error();
  if (auto s = db.exec("DELETE FROM velocity_samples WHERE match_id NOT IN (SELECT id FROM matches) OR match_id = " +
                       std::to_string(match_id));
      !s) {
    return s.error();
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
    // A firmware without a velocity estimate (no sample carries one) has nothing to compare.
    if (!r.firmware.empty()) {
      const auto estimate = analysis::track_velocity(measured, r.firmware);
      if (auto s = analysis::store_velocity(db, match_id, team, id, "vision", "firmware", estimate); !s) {
        return s.error();
      }
    }
    if (auto s = store_samples(db, match_id, team, id, r, measured); !s) return s.error();
    ++analysed;
  }
  return analysed;
}

}  // namespace kickscope::cli
