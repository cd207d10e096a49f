// Helpers the simulated matches (SSL and RoboCupJunior) share to write their logs: records queued by receiver
// time, and the small text helpers of their file names and summaries. Internal to sim/.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <queue>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/core/text.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/sim/truth.h"
#include "kickscope/sim/vision.h"

namespace kickscope::sim::detail {

struct QueuedRecord {
  int64_t receiver_ns;
  uint64_t seq;
  int32_t type;
  std::string payload;
  bool operator>(const QueuedRecord& o) const {
    return receiver_ns != o.receiver_ns ? receiver_ns > o.receiver_ns : seq > o.seq;
  }
};

/// Orders records by receiver time (sources produce them with different delays: vision arrives later than it
/// was captured); records with the same time keep the order they were pushed in.
class RecordQueue {
 public:
  void push(int64_t ns, int32_t type, std::string payload) {
    q_.push(QueuedRecord{ns, seq_++, type, std::move(payload)});
  }
  /// Writes every record received at or before `ns`.
  Status flush_until(int64_t ns, ssl_log::LogWriter& w) {
    while (!q_.empty() && q_.top().receiver_ns <= ns) {
      const QueuedRecord& r = q_.top();
      if (Status s = w.write(r.receiver_ns, r.type, std::string_view(r.payload)); !s.ok()) return s;
      q_.pop();
    }
    return Ok{};
  }

 private:
  std::priority_queue<QueuedRecord, std::vector<QueuedRecord>, std::greater<>> q_;
  uint64_t seq_ = 0;
};

inline bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// Opens a match's log for writing: gzip when the name ends in .gz (at `gzip_level`), written to a temporary file
/// that becomes `out_path` only when finished.
inline Result<ssl_log::LogWriter> create_match_log(const std::string& out_path, int gzip_level) {
  ssl_log::WriterOptions options;
  options.gzip = ends_with(out_path, ".gz");
  options.gzip_level = gzip_level;
  return ssl_log::LogWriter::create(out_path, options);
}

/// Writes the truth file, then completes the log; when the log cannot be completed the truth file is removed
/// again, so a match's two files appear together or not at all.
inline Status finish_log_and_truth(ssl_log::LogWriter& writer, const std::string& truth_path,
                                   const std::string& truth_jsonl) {
  if (Status s = write_file_atomically(truth_path, truth_jsonl); !s.ok()) return s;
  if (Status s = writer.finish(); !s.ok()) {
    std::error_code ec;
    std::filesystem::remove(truth_path, ec);
    return s;
  }
  return Ok{};
}

/// The checks every simulated match makes of its length, output file and vision noise; errors read
/// "<option>: <what>" with the command-line option's name.
inline Status validate_match_output(double duration_s, const std::string& out_path, const VisionNoise& noise) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    return Error{"duration: must be a positive number of seconds, got " + format_text("%g", duration_s)};
  }
  if (out_path.empty()) return Error{"out: an output file is required"};
  if (!ends_with(out_path, ".log") && !ends_with(out_path, ".log.gz")) {
    return Error{"out: must end in .log or .log.gz, got '" + out_path + "'"};
  }
  if (!(noise.position_sigma_m >= 0.0) || !(noise.orientation_sigma_rad >= 0.0)) {
    return Error{"noise-mm: must not be negative"};
  }
  if (!(noise.miss_rate >= 0.0 && noise.miss_rate < 1.0)) {
    return Error{"miss-rate: must be in [0, 1), got " + format_text("%g", noise.miss_rate)};
  }
  return Ok{};
}

}  // namespace kickscope::sim::detail
