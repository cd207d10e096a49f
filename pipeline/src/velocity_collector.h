// Velocity tracking during `kickscope import`: commanded velocities and firmware estimates from a log's telemetry
// records (type 10100) against the robots' vision tracks, stored in the velocity tables of the match database.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/temp_file.h"
#include "kickscope/analyzer/velocity.h"
#include "kickscope/core/result.h"
#include "kickscope/core/telemetry.h"
#include "kickscope/core/world.h"

namespace kickscope::pipeline {

/// Collects, in log order, the telemetry samples and vision poses of every robot. They wait in one temporary file,
/// in chunks of kChunkRecords per robot and series (about 2 MB of memory for 11 v 11, whatever the length of the
/// log: a 30-minute simulated match carries 330 MB of them), and are read back in time order, a pass at a time.
class VelocityCollector {
 public:
  void add_telemetry(std::span<const RobotTelemetry> samples);
  void add_detection(const DetectionFrame& frame);
  bool has_telemetry() const { return has_telemetry_; }
  /// A robot with at most this many rows (poses, commands and firmware estimates together, 32 bytes each) is read
  /// back once into memory and analysed there; a longer one is read back from the file in every pass (the same
  /// results, more work).
  void set_rows_held(size_t rows) { rows_held_ = rows; }
  struct Stored {
    int robots = 0;                  ///< robots analysed
    std::vector<std::string> notes;  ///< samples left out, per robot and series
  };
  /// For every robot with telemetry stores "command vs vision" (how the robot followed its commands) and
  /// "vision vs firmware" (how good the firmware's own estimate was). The robots are analysed by one worker per core
  /// (at most 4), never more robots ahead of the one being stored than there are workers, and stored in (team, id)
  /// order. The series are read back from the file in passes (analysis::track_velocity over series), so a robot
  /// being analysed holds a few MB whatever the length of the log.
  Result<Stored> store(analysis::MatchDatabase& db, int64_t match_id);

 private:
  /// A sample as plain doubles (time and three values), every value as it was.
  struct Row {
    double t_s, a, b, c;
  };
  static constexpr size_t kChunkRecords = 1024;  // 32 KiB
  /// How far out of time order a row of one series may be (in rows of that series) and still take its place:
  /// about 10 s of telemetry, 17 s of vision. A row later than that is left out.
  static constexpr size_t kReorderRows = 1024;
  /// The default of set_rows_held: about 40 minutes of an 11 v 11 robot's rows (100 Hz telemetry with the
  /// firmware's estimate, 60 Hz vision), 20 MB per worker (and its velocity_samples rows): a 40-minute import stays
  /// well below 200 MB (30 minutes: 144 MB), a longer one is read from the file.
  static constexpr size_t kRowsHeld = size_t{640} * 1024;

  /// The collector's temporary file, written and read by offset (several threads read it at once).
  class SpoolFile {
   public:
    /// Appends the rows and returns their offset; nullopt after a failure (then failure() says what it was).
    std::optional<uint64_t> append(std::span<const Row> rows);
    Status read(uint64_t offset, std::span<Row> rows) const;
    const std::optional<std::string>& failure() const { return failure_; }

   private:
    std::optional<analysis::TempFile> file_;  // made with the first rows
    uint64_t size_ = 0;
    std::optional<std::string> failure_;
  };

  class SortedReader;

  /// One series: full chunks in the file, the newest rows (at least the last one) in memory.
  class Series {
   public:
    void push_back(const Row& row, SpoolFile& file);
    Row& back() { return chunk_.back(); }
    bool empty() const { return size() == 0; }
    size_t size() const { return offsets_.size() * kChunkRecords + chunk_.size(); }

   private:
    friend class SortedReader;
    std::vector<Row> chunk_;
    std::vector<uint64_t> offsets_;  // of the full chunks in the file
  };

  struct RobotSeries {
    Series poses;     // t, x, y, theta
    Series command;   // t, vx, vy, omega
    Series firmware;  // t, vx, vy, omega
    Series imu;       // t, local acceleration x, y, gyro z (with every firmware row)
  };
  /// How reading one series back went: what failed, the rows left out of time order.
  struct ReadStatus {
    std::optional<std::string> error;
    size_t left_out = 0;
  };
  /// A series as the analysis reads it: rows in time order (SortedReader), as samples.
  template <class Sample, class FromRow>
  std::function<std::function<bool(Sample&)>()> sorted_series(const Series& s, ReadStatus& status,
                                                              FromRow from_row) const;
  analysis::VelocitySeries velocity_series(const Series& s, ReadStatus& status) const;
  analysis::PoseSeries pose_series(const Series& s, ReadStatus& status) const;
  /// A series read back in time order into `out` (SortedReader), as samples.
  template <class Sample, class FromRow>
  void read_all(const Series& s, ReadStatus& status, FromRow from_row, std::vector<Sample>& out) const;
  /// One row of velocity_samples: a command and what vision and the firmware saw at its time.
  struct SampleRow {
    double t_s;
    Vec3 command;
    std::optional<Vec3> vision, firmware;
  };
  /// The rows of velocity_samples from the series read in step (`estimates` may be empty), each given to `emit`
  /// until it returns an error.
  static Status sample_rows(analysis::VelocityReader vision, analysis::VelocityReader commands,
                            analysis::VelocityReader estimates, const std::function<Status(const SampleRow&)>& emit);
  struct Analysed;
  /// `rows`: a buffer for the robot's velocity_samples rows (what it holds is dropped).
  Result<Analysed> analyse(const std::pair<int, uint32_t>& key, const RobotSeries& r,
                           std::vector<SampleRow> rows) const;
  Status store_samples(analysis::MatchDatabase& db, int64_t match_id, const Analysed& a, const RobotSeries& r) const;

  std::unique_ptr<SpoolFile> file_ = std::make_unique<SpoolFile>();  // (a pointer: the collector moves)
  std::map<std::pair<int, uint32_t>, RobotSeries> robots_;           // (team, id)
  /// The robots_ entries of teams below kTeams and ids below kIds, for add_telemetry and add_detection without a
  /// search of the map per sample: every entry of such a robot is here (map nodes stay where they are).
  static constexpr size_t kTeams = 3, kIds = 32;
  std::array<std::array<RobotSeries*, kIds>, kTeams> slots_{};
  /// The robot's entry (made if `make`, else nullptr where there is none).
  RobotSeries* robot(int team, uint32_t id, bool make);
  bool has_telemetry_ = false;
  size_t rows_held_ = kRowsHeld;
};

}  // namespace kickscope::pipeline
