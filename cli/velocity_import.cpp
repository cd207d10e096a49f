// Velocity tracking during import (see velocity_import.h).
#include "velocity_import.h"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <mutex>
#include <new>
#include <string>
#include <thread>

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

/// Command, vision-measured and firmware velocity at one time (vision and firmware where known).
struct PlotRow {
  double t_s = 0.0;
  Vec3 command = Vec3::Zero();
  std::optional<Vec3> vision, firmware;
};

// Time series for the report's plots: command, vision-measured and firmware velocities every kSampleDt_s.
std::vector<PlotRow> plot_samples(const std::vector<analysis::LocalVelocitySample>& command,
                                  const std::vector<analysis::LocalVelocitySample>& firmware,
                                  const std::vector<analysis::LocalVelocitySample>& measured) {
  constexpr double kSampleDt_s = 0.05;
  constexpr double kMaxGap_s = 0.1;
  std::vector<PlotRow> out;
  double next_t = command.front().t_s;
  // Firmware estimates are either in every telemetry sample (then index-aligned with the commands) or in none.
  const bool has_firmware = firmware.size() == command.size();
  for (size_t i = 0; i < command.size(); ++i) {
    const double t = command[i].t_s;
    if (t < next_t) continue;
    next_t = t + kSampleDt_s;
    PlotRow row;
    row.t_s = t;
    row.command = command[i].vel;
    row.vision = at(measured, t, kMaxGap_s);
    if (has_firmware) row.firmware = firmware[i].vel;
    out.push_back(row);
  }
  return out;
}

}  // namespace

std::optional<uint64_t> VelocityCollector::SpoolFile::append(std::span<const Row> rows) {
  if (failure_) return std::nullopt;
  if (!file_) file_.reset(std::tmpfile());
  const size_t bytes = rows.size_bytes();
  if (!file_ ||
      ::pwrite(::fileno(file_.get()), rows.data(), bytes, static_cast<off_t>(size_)) != static_cast<ssize_t>(bytes)) {
    failure_ = errno != 0 ? std::strerror(errno) : "short write";
    return std::nullopt;
  }
  const uint64_t at = size_;
  size_ += bytes;
  return at;
}

bool VelocityCollector::SpoolFile::read(uint64_t offset, std::span<Row> rows) const {
  const size_t bytes = rows.size_bytes();
  return file_ &&
         ::pread(::fileno(file_.get()), rows.data(), bytes, static_cast<off_t>(offset)) == static_cast<ssize_t>(bytes);
}

void VelocityCollector::Series::push_back(const Row& row, SpoolFile& file) {
  // A full chunk goes to the file before the next row, so the last row stays in memory for back().
  if (chunk_.size() == kChunkRecords) {
    if (auto at = file.append(chunk_)) offsets_.push_back(*at);
    chunk_.clear();
  }
  if (chunk_.capacity() == 0) chunk_.reserve(kChunkRecords);
  chunk_.push_back(row);
}

bool VelocityCollector::Series::for_each(const SpoolFile& file, const std::function<void(const Row&)>& f) const {
  std::vector<Row> chunk(kChunkRecords);
  for (uint64_t offset : offsets_) {
    if (!file.read(offset, chunk)) return false;
    for (const Row& row : chunk) f(row);
  }
  for (const Row& row : chunk_) f(row);
  return true;
}

void VelocityCollector::add_telemetry(std::span<const RobotTelemetry> samples) {
  has_telemetry_ = has_telemetry_ || !samples.empty();
  for (const auto& s : samples) {
    auto& r = robots_[{static_cast<int>(s.team), s.id}];
    r.command.push_back({s.t_s, s.cmd_local_vel.x(), s.cmd_local_vel.y(), s.cmd_local_vel.z()}, *file_);
    if (s.est_local_vel) {
      r.firmware.push_back({s.t_s, s.est_local_vel->x(), s.est_local_vel->y(), s.est_local_vel->z()}, *file_);
    }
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
      Row& last = poses.back();
      last.a = 0.5 * (last.a + d.pos_m.x());
      last.b = 0.5 * (last.b + d.pos_m.y());
      continue;
    }
    poses.push_back({frame.t_capture_s, d.pos_m.x(), d.pos_m.y(), *d.orientation_rad}, *file_);
  }
}

/// What the analysis made of one robot's series: both reports and the rows of velocity_samples.
struct VelocityCollector::Analysed {
  std::string team;
  int64_t id = 0;
  bool analysed = false;  // false: too few samples (nothing is stored)
  analysis::TrackingReport followed;
  std::optional<analysis::TrackingReport> estimate;
  std::vector<PlotRow> samples;  // velocity_samples
};

Result<VelocityCollector::Analysed> VelocityCollector::analyse(const std::pair<int, uint32_t>& key,
                                                               const RobotSeries& r) const {
  constexpr double kVelocityWindow_s = 0.1;  // least-squares slope over +-50 ms of 60 Hz vision (about 6 frames)
  Analysed a;
  a.team = std::string(to_string(static_cast<TeamColor>(key.first)));
  a.id = static_cast<int64_t>(key.second);
  if (r.command.empty() || r.poses.size() < 10) return a;
  const auto read = [&](const Series& series, auto&& add) -> Status {
    if (!series.for_each(*file_, add))
      return Error{std::string("cannot read back the samples: ") + std::strerror(errno)};
    return Ok{};
  };
  std::vector<analysis::PoseSample> poses;
  poses.reserve(r.poses.size());
  if (auto s = read(r.poses, [&](const Row& w) { poses.push_back({w.t_s, Vec2(w.a, w.b), w.c}); }); !s) {
    return s.error();
  }
  std::sort(poses.begin(), poses.end(), [](const auto& x, const auto& y) { return x.t_s < y.t_s; });
  const auto measured = analysis::local_velocity_from_poses(poses, kVelocityWindow_s);
  if (measured.empty()) return a;
  poses = {};
  std::vector<analysis::LocalVelocitySample> command, firmware;
  for (auto [series, out] : {std::pair{&r.command, &command}, std::pair{&r.firmware, &firmware}}) {
    out->reserve(series->size());
    if (auto s = read(*series, [&](const Row& w) { out->push_back({w.t_s, Vec3(w.a, w.b, w.c)}); }); !s) {
      return s.error();
    }
    // In time order, as the analysis needs them: a sample with a bad (far-off) time then sits at an end, beyond a
    // gap, instead of cutting the series. Stable, so commands and firmware estimates (same times) stay aligned.
    std::stable_sort(out->begin(), out->end(), [](const auto& x, const auto& y) { return x.t_s < y.t_s; });
  }
  a.followed = analysis::track_velocity(command, measured);
  // A firmware without a velocity estimate (no sample carries one) has nothing to compare.
  if (!firmware.empty()) a.estimate = analysis::track_velocity(measured, firmware);
  a.samples = plot_samples(command, firmware, measured);
  a.analysed = true;
  return a;
}

Status VelocityCollector::store_samples(analysis::MatchDatabase& db, int64_t match_id, const Analysed& a) {
  auto st = db.prepare("INSERT INTO velocity_samples VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return st.error();
  if (auto s = db.exec("SAVEPOINT velocity_samples"); !s) return s;
  for (const auto& row : a.samples) {
    sqlite3_stmt* q = st->get();
    sqlite3_bind_int64(q, 1, match_id);
    sqlite3_bind_text(q, 2, a.team.c_str(), static_cast<int>(a.team.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(q, 3, a.id);
    sqlite3_bind_double(q, 4, row.t_s);
    for (int axis = 0; axis < 3; ++axis) {
      sqlite3_bind_double(q, 5 + 3 * axis, row.command[axis]);
      for (const auto& [column, value] : {std::pair{6, &row.vision}, std::pair{7, &row.firmware}}) {
        if (*value) {
          sqlite3_bind_double(q, column + 3 * axis, (**value)[axis]);
        } else {
          sqlite3_bind_null(q, column + 3 * axis);
        }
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
  if (file_->failure()) return Error{"cannot keep the samples in a temporary file: " + *file_->failure()};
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

  // Workers analyse the robots in order, never more than `ahead` beyond the one being stored; this thread stores
  // them.
  std::vector<const std::pair<const std::pair<int, uint32_t>, RobotSeries>*> robots;
  for (const auto& entry : robots_) robots.push_back(&entry);
  const size_t workers = std::clamp<size_t>(std::thread::hardware_concurrency(), 1, 4);
  const size_t ahead = workers;
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<std::optional<Result<Analysed>>> done(robots.size());
  size_t next = 0, storing = 0;
  bool stop = false;
  const auto work = [&] {
    for (;;) {
      size_t i = 0;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || next >= robots.size() || next < storing + ahead; });
        if (stop || next >= robots.size()) return;
        i = next++;
      }
      // An exception cannot leave the worker: it becomes this robot's error (an environment failure).
      Result<Analysed> a = Error{"velocity analysis failed"};
      try {
        a = analyse(robots[i]->first, robots[i]->second);
      } catch (const std::exception& e) {
        a = Error{std::string("velocity analysis failed: ") + e.what()};
      }
      {
        std::lock_guard lock(mutex);
        done[i] = std::move(a);
      }
      changed.notify_all();
    }
  };
  // However this function is left (an error, an exception), the workers are told to stop and joined; a worker
  // waiting for room would otherwise wait for ever.
  struct Pool {
    std::mutex& mutex;
    std::condition_variable& changed;
    bool& stop;
    std::vector<std::jthread> threads;
    ~Pool() {
      {
        std::lock_guard lock(mutex);
        stop = true;
      }
      changed.notify_all();
    }  // then the threads join
  } pool{mutex, changed, stop, {}};
  for (size_t w = 0; w < std::min(workers, robots.size()); ++w) pool.threads.emplace_back(work);

  int analysed = 0;
  for (size_t i = 0; i < robots.size(); ++i) {
    Result<Analysed> a = Error{""};
    {
      std::unique_lock lock(mutex);
      changed.wait(lock, [&] { return done[i].has_value(); });
      a = std::move(*done[i]);
      done[i].reset();
      storing = i + 1;
    }
    changed.notify_all();
    if (!a) return a.error();
    if (!a->analysed) continue;
    Status st = analysis::store_velocity(db, match_id, a->team, a->id, "command", "vision", a->followed);
    if (st && a->estimate)
      st = analysis::store_velocity(db, match_id, a->team, a->id, "vision", "firmware", *a->estimate);
    if (st) st = store_samples(db, match_id, *a);
    if (!st) return st.error();
    ++analysed;
  }
  return analysed;
}

}  // namespace kickscope::cli
