// Velocity tracking during import (see velocity_collector.h).
#include "velocity_collector.h"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <new>
#include <string>
#include <thread>

#include "kickscope/analyzer/dead_time.h"
#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/analyzer/vision_delay.h"

namespace kickscope::pipeline {

namespace {}  // namespace

std::optional<uint64_t> VelocityCollector::SpoolFile::append(std::span<const Row> rows) {
  if (failure_) return std::nullopt;
  if (!file_) {
    auto file = analysis::TempFile::create();
    if (!file) {
      failure_ = file.error().message;
      return std::nullopt;
    }
    file_.emplace(std::move(file).value());
  }
  if (auto s = file_->write(size_, std::as_bytes(rows)); !s) {
    failure_ = s.error().message;
    return std::nullopt;
  }
  const uint64_t at = size_;
  size_ += rows.size_bytes();
  return at;
}

Status VelocityCollector::SpoolFile::read(uint64_t offset, std::span<Row> rows) const {
  if (!file_) return Error{"no temporary file"};
  return file_->read(offset, std::as_writable_bytes(rows));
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

/// A spooled series read back in time order: the rows in log order pass a sorted buffer of kReorderRows that gives
/// the earliest (equal times keep their log order). A row earlier than one already given cannot take its place and is
/// left out; a row with a far-off time ahead only waits in the buffer and comes last, beyond a gap.
class VelocityCollector::SortedReader {
 public:
  SortedReader(const Series& series, const SpoolFile& file, ReadStatus& status)
      : series_(series), file_(file), status_(status) {
    buffer_.reserve(kCompactRows + kReorderRows + 2);
  }
  SortedReader(const SortedReader&) = delete;
  SortedReader& operator=(const SortedReader&) = delete;
  ~SortedReader() { status_.left_out = std::max(status_.left_out, left_out_); }  // every full read counts the same

  bool next(Row& out) {
    Row row;
    while (buffer_.size() - head_ <= kReorderRows && raw(row)) {
      if (!(row.t_s >= last_t_)) {  // (or not a time at all)
        ++left_out_;
        continue;
      }
      // After the rows of equal time; nearly every row comes in order and goes to the back.
      if (buffer_.size() == head_ || buffer_.back().t_s <= row.t_s) {
        buffer_.push_back(row);
      } else {
        buffer_.insert(std::upper_bound(buffer_.begin() + static_cast<std::ptrdiff_t>(head_), buffer_.end(), row.t_s,
                                        [](double t, const Row& r) { return t < r.t_s; }),
                       row);
      }
    }
    if (buffer_.size() == head_) return false;
    out = buffer_[head_++];
    if (head_ >= kCompactRows) {  // the rows given go, a few thousand at a time
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
    last_t_ = out.t_s;
    return true;
  }

 private:
  /// The next row in log order: the chunks in the file, then the newest rows in memory.
  bool raw(Row& out) {
    while (pos_ == rows_.size()) {
      if (chunk_ < series_.offsets_.size()) {
        rows_.resize(kChunkRecords);
        if (auto s = file_.read(series_.offsets_[chunk_++], rows_); !s) {
          status_.error = s.error().message;
          rows_.clear();
          chunk_ = series_.offsets_.size();
          tail_read_ = true;  // the rest cannot be read in order
          return false;
        }
      } else if (!tail_read_) {
        rows_ = series_.chunk_;
        tail_read_ = true;
      } else {
        return false;
      }
      pos_ = 0;
    }
    out = rows_[pos_++];
    return true;
  }

  const Series& series_;
  const SpoolFile& file_;
  ReadStatus& status_;
  std::vector<Row> rows_;  // the chunk being read
  size_t chunk_ = 0, pos_ = 0;
  bool tail_read_ = false;
  /// The rows waiting: buffer_[head_, end), sorted by time, equal times in log order (those before head_ were given).
  static constexpr size_t kCompactRows = 2 * kReorderRows;  // (under 100 KiB with the rows waiting)
  std::vector<Row> buffer_;
  size_t head_ = 0;
  double last_t_ = -std::numeric_limits<double>::infinity();
  size_t left_out_ = 0;
};

template <class Sample, class FromRow>
std::function<std::function<bool(Sample&)>()> VelocityCollector::sorted_series(const Series& s, ReadStatus& status,
                                                                               FromRow from_row) const {
  return [this, &s, &status, from_row]() -> std::function<bool(Sample&)> {
    auto reader = std::make_shared<SortedReader>(s, *file_, status);  // (std::function copies: shared)
    return [reader, from_row](Sample& out) {
      Row w;
      if (!reader->next(w)) return false;
      out = from_row(w);
      return true;
    };
  };
}

analysis::VelocitySeries VelocityCollector::velocity_series(const Series& s, ReadStatus& status) const {
  return sorted_series<analysis::LocalVelocitySample>(s, status, [](const Row& w) {
    return analysis::LocalVelocitySample{w.t_s, Vec3(w.a, w.b, w.c)};
  });
}

analysis::PoseSeries VelocityCollector::pose_series(const Series& s, ReadStatus& status) const {
  return sorted_series<analysis::PoseSample>(s, status, [](const Row& w) {
    return analysis::PoseSample{w.t_s, Vec2(w.a, w.b), w.c};
  });
}

VelocityCollector::RobotSeries* VelocityCollector::robot(int team, uint32_t id, bool make) {
  const bool slotted = team >= 0 && static_cast<size_t>(team) < kTeams && id < kIds;
  if (slotted && slots_[static_cast<size_t>(team)][id] != nullptr) return slots_[static_cast<size_t>(team)][id];
  if (!make) {
    if (slotted) return nullptr;
    auto it = robots_.find({team, id});
    return it == robots_.end() ? nullptr : &it->second;
  }
  RobotSeries* r = &robots_[{team, id}];
  if (slotted) slots_[static_cast<size_t>(team)][id] = r;
  return r;
}

void VelocityCollector::add_telemetry(std::span<const RobotTelemetry> samples) {
  has_telemetry_ = has_telemetry_ || !samples.empty();
  for (const auto& s : samples) {
    auto& r = *robot(static_cast<int>(s.team), s.id, true);
    r.command.push_back({s.t_s, s.cmd_local_vel.x(), s.cmd_local_vel.y(), s.cmd_local_vel.z()}, *file_);
    if (s.est_local_vel) {
      r.firmware.push_back({s.t_s, s.est_local_vel->x(), s.est_local_vel->y(), s.est_local_vel->z()}, *file_);
      r.imu.push_back({s.t_s, s.accel_local_mps2.x(), s.accel_local_mps2.y(), s.gyro_z_radps}, *file_);
    }
  }
}

void VelocityCollector::add_detection(const DetectionFrame& frame) {
  // Only robots that have telemetry are analysed; logs without telemetry keep no poses at all.
  if (!has_telemetry_) return;
  constexpr double kSameFrame_s = 0.004;  // two overlapping cameras seeing one robot: one pose (their mean)
  for (const auto& d : frame.robots) {
    if (!d.id || !d.orientation_rad) continue;
    RobotSeries* r = robot(static_cast<int>(d.team), *d.id, false);
    if (r == nullptr) continue;
    auto& poses = r->poses;
    if (!poses.empty() && std::abs(poses.back().t_s - frame.t_capture_s) < kSameFrame_s) {
      Row& last = poses.back();
      last.a = 0.5 * (last.a + d.pos_m.x());
      last.b = 0.5 * (last.b + d.pos_m.y());
      continue;
    }
    poses.push_back({frame.t_capture_s, d.pos_m.x(), d.pos_m.y(), *d.orientation_rad}, *file_);
  }
}

namespace {

constexpr const char* kShapedCommand = "limiter-shaped command";
constexpr const char* kShapedCommandFirmware = "limiter-shaped command, firmware estimate";
constexpr const char* kVisionDelay = "vision positions behind the IMU";
constexpr const char* kVisionDelayAngular = "one vision delay per robot, in its forward and left rows";
constexpr double kVelocityWindow_s = 0.1;  // least-squares slope over +-50 ms of 60 Hz vision (about 6 frames)

/// A time-sorted series interpolated at increasing times: nullopt at or before its first sample, after its last,
/// or across a gap longer than max_gap_s.
class Interpolator {
 public:
  Interpolator(analysis::VelocityReader read, double max_gap_s) : read_(std::move(read)), max_gap_s_(max_gap_s) {
    have_b_ = read_(b_);
  }
  std::optional<Vec3> at(double t) {
    while (have_b_ && b_.t_s < t) {
      a_ = b_;
      have_a_ = true;
      have_b_ = read_(b_);
    }
    if (!have_a_ || !have_b_ || b_.t_s - a_.t_s > max_gap_s_) return std::nullopt;
    const double w = (t - a_.t_s) / (b_.t_s - a_.t_s);
    return a_.vel + w * (b_.vel - a_.vel);
  }

 private:
  analysis::VelocityReader read_;
  double max_gap_s_;
  analysis::LocalVelocitySample a_, b_;  // b_ the first sample at or after t, a_ the one before it
  bool have_a_ = false, have_b_ = false;
};

std::string read_error(const std::string& what) {
  return "reading back the samples: " + what;
}

}  // namespace

/// What the analysis made of one robot's series: both reports, and what there is to say of the series read.
struct VelocityCollector::Analysed {
  std::string team;
  int64_t id = 0;
  bool analysed = false;  // false: too few samples (nothing is stored)
  analysis::TrackingReport followed;
  std::optional<analysis::TrackingReport> estimate;
  std::vector<std::string> notes;
  /// The rows of velocity_samples, where the robot's series were held in memory (else they are read back from
  /// the file while they are stored).
  std::optional<std::vector<SampleRow>> rows;
};

template <class Sample, class FromRow>
void VelocityCollector::read_all(const Series& s, ReadStatus& status, FromRow from_row,
                                 std::vector<Sample>& out) const {
  out.clear();
  out.reserve(s.size());
  SortedReader reader(s, *file_, status);
  for (Row w; reader.next(w);) out.push_back(from_row(w));
}

namespace {

/// The series of a robot held in memory, kept by a worker from one robot to the next: fresh buffers of a
/// 30-minute robot cost a page fault per 4 KiB, as much as reading them.
struct HeldSeries {
  std::vector<analysis::PoseSample> poses;
  std::vector<analysis::LocalVelocitySample> measured, command, firmware;
};
HeldSeries& held_series() {
  thread_local HeldSeries h;
  return h;
}

}  // namespace

Result<VelocityCollector::Analysed> VelocityCollector::analyse(const std::pair<int, uint32_t>& key,
                                                               const RobotSeries& r,
                                                               std::vector<SampleRow> rows) const {
  Analysed a;
  a.team = std::string(to_string(static_cast<TeamColor>(key.first)));
  a.id = static_cast<int64_t>(key.second);
  if (r.command.empty() || r.poses.size() < 10) return a;
  ReadStatus poses, command, firmware, imu;
  // Held: the series read back once (poses too: the vision delay reads them again), the vision velocity computed
  // once (the IMU samples, read once, are not); else every pass reads the file.
  const bool held = r.poses.size() + r.command.size() + r.firmware.size() <= rows_held_;
  HeldSeries& h = held_series();
  analysis::VelocitySeries measured, commands, estimates;
  if (held) {
    const auto as_velocity = [](const Row& w) { return analysis::LocalVelocitySample{w.t_s, Vec3(w.a, w.b, w.c)}; };
    const auto as_pose = [](const Row& w) { return analysis::PoseSample{w.t_s, Vec2(w.a, w.b), w.c}; };
    read_all(r.poses, poses, as_pose, h.poses);
    h.measured.clear();  // (local_velocity_from_poses into a kept buffer)
    analysis::VelocityReader velocity =
        analysis::local_velocity_series(analysis::series_of(h.poses), kVelocityWindow_s)();
    for (analysis::LocalVelocitySample v; velocity(v);) h.measured.push_back(v);
    read_all(r.command, command, as_velocity, h.command);
    read_all(r.firmware, firmware, as_velocity, h.firmware);
    measured = analysis::series_of(h.measured);
    commands = analysis::series_of(h.command);
    estimates = analysis::series_of(h.firmware);
  } else {
    measured = analysis::local_velocity_series(pose_series(r.poses, poses), kVelocityWindow_s);
    commands = velocity_series(r.command, command);
    estimates = velocity_series(r.firmware, firmware);
  }
  const analysis::VelocitySeries imu_samples = velocity_series(r.imu, imu);
  analysis::LocalVelocitySample first;
  const bool any = measured()(first);
  if (poses.error) return Error{read_error(*poses.error)};
  if (!any) return a;
  a.followed = held ? analysis::track_velocity(h.command, h.measured) : analysis::track_velocity(commands, measured);
  // Dead time and response: on the command's onsets as the firmware's limiter shapes them, against the firmware's
  // own estimate where the telemetry carries it (no vision delay, no smoothing window), else against vision.
  analysis::DeadTimeOptions response;
  if (!r.firmware.empty()) response.measured_window_s = 0.0;
  const auto followed = r.firmware.empty() ? analysis::estimate_dead_time(commands, measured, response)
                                           : analysis::estimate_dead_time(commands, estimates, response);
  for (size_t axis = 0; axis < 3; ++axis) {
    a.followed.axes[axis].dead_time = followed[axis];
    a.followed.axes[axis].dead_time.basis = r.firmware.empty() ? kShapedCommand : kShapedCommandFirmware;
  }
  // A firmware without a velocity estimate (no sample carries one) has nothing to compare.
  // (Segments are of commands: store_velocity keeps none of this comparison.)
  analysis::VelocityOptions estimate;
  estimate.segments = false;
  if (!r.firmware.empty()) {
    a.estimate = held ? analysis::track_velocity(h.measured, h.firmware, estimate)
                      : analysis::track_velocity(measured, estimates, estimate);
    // The vision delay: vision's positions against the IMU's acceleration integrated in the field frame, one
    // figure per robot (in the forward and the left row; the angular row has none).
    analysis::DeadTime vision =
        analysis::estimate_vision_delay(held ? analysis::series_of(h.poses) : pose_series(r.poses, poses), imu_samples);
    vision.basis = kVisionDelay;
    a.estimate->axes[0].dead_time = vision;
    a.estimate->axes[1].dead_time = vision;
    a.estimate->axes[2].dead_time.reason = kVisionDelayAngular;
    a.estimate->axes[2].dead_time.basis = kVisionDelay;
  }
  for (const auto& [what, status] : {std::pair{"vision poses", &poses}, std::pair{"commands", &command},
                                     std::pair{"firmware estimates", &firmware}, std::pair{"IMU samples", &imu}}) {
    if (status->error) return Error{read_error(*status->error)};
    if (status->left_out > 0) {
      a.notes.push_back(a.team + " " + std::to_string(a.id) + ": " + what + ": " + std::to_string(status->left_out) +
                        (status->left_out == 1 ? " sample" : " samples") +
                        " left out: earlier than a sample more than " + std::to_string(kReorderRows) +
                        " samples before it in the log");
    }
  }
  if (held) {
    rows.clear();
    rows.reserve(r.command.size() / 4 + 16);  // (every 50 ms of 100 Hz commands, and some to spare)
    a.rows.emplace(std::move(rows));
    (void)sample_rows(measured(), commands(),
                      r.firmware.size() == r.command.size() ? estimates() : analysis::VelocityReader(),
                      [&](const SampleRow& row) -> Status {
                        a.rows->push_back(row);
                        return Ok{};
                      });
  }
  a.analysed = true;
  return a;
}

Status VelocityCollector::sample_rows(analysis::VelocityReader vision, analysis::VelocityReader commands,
                                      analysis::VelocityReader estimates,
                                      const std::function<Status(const SampleRow&)>& emit) {
  // The report's plots: command, vision-measured and firmware velocities every kSampleDt_s of the commands.
  // Firmware estimates are either in every telemetry sample (then in step with the commands) or not used.
  constexpr double kSampleDt_s = 0.05;
  constexpr double kMaxGap_s = 0.1;
  Interpolator seen(std::move(vision), kMaxGap_s);
  std::optional<double> next_t;
  for (analysis::LocalVelocitySample c, f; commands(c);) {
    const bool has_firmware = estimates && estimates(f);
    if (next_t && c.t_s < *next_t) continue;
    next_t = c.t_s + kSampleDt_s;
    if (Status st = emit(SampleRow{c.t_s, c.vel, seen.at(c.t_s), has_firmware ? std::optional(f.vel) : std::nullopt});
        !st) {
      return st;
    }
  }
  return Ok{};
}

Status VelocityCollector::store_samples(analysis::MatchDatabase& db, int64_t match_id, const Analysed& a,
                                        const RobotSeries& r) const {
  // The rows go kBatch at a time, as one statement (per row a fraction of a statement's own work), the last ones
  // one by one; in order, so they are the same rows with the same rowids.
  constexpr int kBatch = 64, kColumns = 13;
  const std::string one_row = "(?,?,?,?,?,?,?,?,?,?,?,?,?)";
  std::string rows_sql = one_row;
  for (int i = 1; i < kBatch; ++i) rows_sql += "," + one_row;
  auto batch = db.prepare("INSERT INTO velocity_samples VALUES " + rows_sql);
  if (!batch) return batch.error();
  auto single = db.prepare("INSERT INTO velocity_samples VALUES " + one_row);
  if (!single) return single.error();
  auto savepoint = analysis::Savepoint::begin(db.connection(), "velocity_samples");
  if (!savepoint) return savepoint.error();
  // Returning an error destroys the savepoint, which rolls back to where it began.
  const auto bind = [&](analysis::Statement& q, int first, const SampleRow& row) {
    q.bind_int(first, match_id);
    q.bind_static_text(first + 1, a.team);  // (a outlives the statements)
    q.bind_int(first + 2, a.id);
    q.bind_real(first + 3, row.t_s);
    for (int axis = 0; axis < 3; ++axis) {
      q.bind_real(first + 4 + 3 * axis, row.command[axis]);
      for (const auto& [column, value] : {std::pair{5, &row.vision}, std::pair{6, &row.firmware}}) {
        if (*value) {
          q.bind_real(first + column + 3 * axis, (**value)[axis]);
        } else {
          q.bind_null(first + column + 3 * axis);
        }
      }
    }
  };
  const auto run = [&](analysis::Statement& q) -> Status {
    const analysis::StepResult rc = q.step();
    q.reset();
    if (rc != analysis::StepResult::kDone) return Error{"velocity samples: " + db.connection().sqlite_message()};
    return Ok{};
  };
  /// Inserts rows[0, n): whole batches, then the rest one by one.
  const auto insert = [&](const SampleRow* rows, size_t n) -> Status {
    size_t i = 0;
    for (; i + kBatch <= n; i += kBatch) {
      for (int k = 0; k < kBatch; ++k) bind(*batch, 1 + k * kColumns, rows[i + static_cast<size_t>(k)]);
      if (Status s = run(*batch); !s) return s;
    }
    for (; i < n; ++i) {
      bind(*single, 1, rows[i]);
      if (Status s = run(*single); !s) return s;
    }
    return Ok{};
  };
  if (a.rows) {
    if (Status s = insert(a.rows->data(), a.rows->size()); !s) return s;
    return savepoint->release();
  }
  ReadStatus poses, command, firmware;
  std::vector<SampleRow> pending;
  pending.reserve(kBatch);
  if (Status s = sample_rows(
          analysis::local_velocity_series(pose_series(r.poses, poses), kVelocityWindow_s)(),
          velocity_series(r.command, command)(),
          r.firmware.size() == r.command.size() ? velocity_series(r.firmware, firmware)() : analysis::VelocityReader(),
          [&](const SampleRow& row) -> Status {
            pending.push_back(row);
            if (pending.size() < kBatch) return Ok{};
            Status st = insert(pending.data(), pending.size());
            pending.clear();
            return st;
          });
      !s) {
    return s;
  }
  if (Status s = insert(pending.data(), pending.size()); !s) return s;
  for (const ReadStatus* s : {&poses, &command, &firmware}) {
    if (s->error) return Error{read_error(*s->error)};
  }
  return savepoint->release();
}

Result<VelocityCollector::Stored> VelocityCollector::store(analysis::MatchDatabase& db, int64_t match_id) {
  if (!has_telemetry_) return Stored{};
  if (file_->failure()) return Error{"keeping the samples: " + *file_->failure()};
  if (auto s = analysis::ensure_velocity_tables(db); !s) return s.error();
  // Results of matches that were replaced or removed have no match any more.
  for (const char* table : {"velocity_tracking", "velocity_segments"}) {
    if (auto s = db.exec(std::string("DELETE FROM ") + table + " WHERE match_id NOT IN (SELECT id FROM matches)"); !s) {
      return s.error();
    }
  }
  if (auto s = analysis::ensure_velocity_samples_table(db); !s) return s.error();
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
  // Row buffers stored, for the workers to fill again (fresh ones cost a page fault per 4 KiB).
  std::vector<std::vector<SampleRow>> spare_rows;
  size_t next = 0, storing = 0;
  bool stop = false;
  const auto work = [&] {
    for (;;) {
      size_t i = 0;
      std::vector<SampleRow> rows;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || next >= robots.size() || next < storing + ahead; });
        if (stop || next >= robots.size()) return;
        i = next++;
        if (!spare_rows.empty()) {
          rows = std::move(spare_rows.back());
          spare_rows.pop_back();
        }
      }
      // An exception cannot leave the worker: it becomes this robot's error (an environment failure).
      Result<Analysed> a = Error{"velocity analysis failed"};
      try {
        a = analyse(robots[i]->first, robots[i]->second, std::move(rows));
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

  Stored stored;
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
    if (st) st = store_samples(db, match_id, *a, robots[i]->second);
    if (!st) return st.error();
    if (a->rows) {
      std::lock_guard lock(mutex);
      spare_rows.push_back(std::move(*a->rows));
    }
    ++stored.robots;
    stored.notes.insert(stored.notes.end(), a->notes.begin(), a->notes.end());
  }
  return stored;
}

}  // namespace kickscope::pipeline
