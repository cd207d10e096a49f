// `kickscope info`: one pass over an SSL log that counts records and summarises cameras, teams, score,
// stages and game events.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/referee.h"
#include "kickscope/importers/ssl_log.h"

namespace kickscope::ssl_log {

struct CameraSummary {
  uint32_t camera_id = 0;
  uint64_t frames = 0;
  double first_capture_s = 0.0;
  double last_capture_s = 0.0;
  uint64_t frame_number_gaps = 0;  ///< frames missing according to the camera's frame numbers
  /// Frames per second over the camera's capture-time span (0 with fewer than two frames).
  double rate_hz() const;
};

struct LogSummary {
  std::string path;
  std::string format = "SSL_LOG_FILE";
  int32_t version = 0;
  bool compressed = false;
  bool indexed = false;  ///< an index record (type 6) was present
  uint64_t file_bytes = 0;
  uint64_t log_bytes = 0;  ///< uncompressed bytes read
  uint64_t records = 0;
  std::optional<int64_t> first_receiver_ns;
  std::optional<int64_t> last_receiver_ns;
  std::map<int32_t, uint64_t> records_per_type;
  uint64_t unknown_type_records = 0;
  uint64_t bad_records = 0;            ///< records whose payload did not parse (counted and skipped)
  std::vector<CameraSummary> cameras;  ///< by camera id
  std::optional<FieldGeometry> field;  ///< from the last geometry packet
  std::string yellow_name;
  std::string blue_name;
  std::optional<uint32_t> yellow_score;  ///< TeamInfo.score of the last referee packet
  std::optional<uint32_t> blue_score;
  std::vector<Stage> stages;                      ///< in the order first seen
  std::map<GameEventType, uint64_t> game_events;  ///< distinct events (deduplicated) per type
  ReadEnd end = ReadEnd::kNotYet;
  std::vector<std::string> problems;  ///< "path:offset: what", the first kMaxProblems
  uint64_t problem_count = 0;

  static constexpr size_t kMaxProblems = 50;
  double duration_s() const;
  bool clean() const { return problem_count == 0 && end == ReadEnd::kEndOfFile; }
};

/// Reads the whole log. Unreadable files (missing, not a log, unsupported version) are an Error; faults inside
/// the log end up in `problems` and `end`, with everything read before them summarised.
Result<LogSummary> summarize_log(const std::string& path, const ReaderOptions& options = {});
/// The same over an opened reader (read to its end).
LogSummary summarize_log(LogReader& reader);

/// Human-readable text (several lines) and JSON (one object) renderings.
std::string to_text(const LogSummary& summary);
std::string to_json(const LogSummary& summary);

}  // namespace kickscope::ssl_log
