// The tracked and offside samples of a finished analysis, kept in temporary files until its match is stored.
#pragma once

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/analyzer/events.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/temp_file.h"
#include "kickscope/core/result.h"

namespace kickscope::pipeline {

/// The tracked and offside samples of a finished analysis that waits for its turn to be stored (parallel import),
/// in unnamed temporary files instead of memory: a 90-minute match has 1.2 million of them (about 60 MB), and
/// `import -j N` holds up to N + 1 analyses. Adding never fails; a failure of the files is reported by replay().
class SampleSpool {
 public:
  void add(const analysis::TrackedSample& s) {
    put(tracked_,
        TrackedRow{s.t_s, s.pos_m.x(), s.pos_m.y(), s.vel_mps.x(), s.vel_mps.y(), s.id, static_cast<int32_t>(s.team)});
  }
  void add(const analysis::OffsideSample& o) {
    put(offside_, OffsideRow{o.t_s, o.line_x_m, static_cast<int32_t>(o.defending)});
  }
  /// Feeds every sample to `writer`, each kind in the order added, and frees the files; the first error of the
  /// files or of the writer.
  Status replay(analysis::MatchWriter& writer) {
    if (failure_) return Error{"cannot keep the samples in a temporary file: " + *failure_};
    Status st = drain<TrackedRow>(tracked_, [&](const TrackedRow& r) {
      return writer.add_tracked(analysis::TrackedSample{r.t_s, static_cast<TeamColor>(r.team), r.id, Vec2(r.x_m, r.y_m),
                                                        Vec2(r.vx_mps, r.vy_mps)});
    });
    if (!st) return st;
    return drain<OffsideRow>(offside_, [&](const OffsideRow& r) {
      return writer.add_offside(analysis::OffsideSample{r.t_s, static_cast<TeamColor>(r.defending), r.line_x_m});
    });
  }

 private:
  // The samples as plain rows: every value as it was (the doubles bit for bit).
  struct TrackedRow {
    double t_s, x_m, y_m, vx_mps, vy_mps;
    uint32_t id;
    int32_t team;
  };
  struct OffsideRow {
    double t_s, line_x_m;
    int32_t defending;
  };
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  struct File {
    std::unique_ptr<std::FILE, Closer> file;
    uint64_t count = 0;
  };

  template <class Row>
  void put(File& f, const Row& row) {
    if (failure_) return;
    if (!f.file) {
      std::string error;
      f.file.reset(analysis::open_temporary(error));
      if (!f.file) {
        failure_ = error;
        return;
      }
    }
    if (std::fwrite(&row, sizeof row, 1, f.file.get()) != 1) {
      failure_ = std::strerror(errno);
      return;
    }
    ++f.count;
  }

  template <class Row, class Feed>
  static Status drain(File& f, Feed&& feed) {
    if (!f.file) return Ok{};
    if (std::fflush(f.file.get()) != 0 || std::fseek(f.file.get(), 0, SEEK_SET) != 0) {
      return Error{std::string("cannot read the samples back from a temporary file: ") + std::strerror(errno)};
    }
    std::vector<Row> chunk(4096);
    for (uint64_t left = f.count; left > 0;) {
      const size_t n = static_cast<size_t>(std::min<uint64_t>(left, chunk.size()));
      if (std::fread(chunk.data(), sizeof(Row), n, f.file.get()) != n) {
        return Error{"cannot read the samples back from a temporary file: it is shorter than written"};
      }
      for (size_t i = 0; i < n; ++i) {
        if (Status st = feed(chunk[i]); !st) return st;
      }
      left -= n;
    }
    f.file.reset();
    return Ok{};
  }

  File tracked_;
  File offside_;
  std::optional<std::string> failure_;
};

}  // namespace kickscope::pipeline
