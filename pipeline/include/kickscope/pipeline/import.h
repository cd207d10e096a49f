// The import as a library: read SSL logs, analyse them and store each as a match (what `kickscope import` runs).
//
// A log goes through three steps, each in its own file of pipeline/src/:
//   decoding_reader.h  records read and decoded (container, protobuf, SI units) on a thread of their own;
//   log_analysis.cpp   the records fed in log order to analysis::MatchAnalyzer, the referee statistics and the
//                      velocity tracking (velocity_collector.h); problems kept as "path:offset: message";
//   import.cpp         the match, its samples, referee statistics and velocity tracking stored in one
//                      transaction (analysis::MatchDatabase), logs analysed in parallel and stored in input order.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/core/result.h"
#include "kickscope/importers/csv_dataset.h"

namespace kickscope::pipeline {

/// One log read and analysed.
struct LogAnalysis {
  /// The match; an error when the log could not be read at all (missing, not a log, unsupported version).
  Result<analysis::MatchResult> result = Error{"not analysed"};
  /// What was skipped: undecodable records ("path:offset: message") in log order, then the clock's problems.
  std::vector<std::string> problems;
};

/// Reads the log at `path` and analyses it the way import_logs() does, without a database: the tracked and
/// offside samples stay in the result.
LogAnalysis analyze_log(const std::string& path, const analysis::AnalysisConfig& config);

/// What to import: an SSL log file, or a CSV dataset (tracking, referee and command files; see csv_dataset.h).
struct ImportSource {
  std::string path;  ///< the log; for a dataset its folder or dataset file (named in messages and the matches table)
  std::optional<csv::DatasetSpec> dataset;
};

/// `path` as a source: a folder is a CSV dataset of a built-in layout (csv::detect_preset), anything else a log.
/// An error (naming the folder) for a folder of no known layout.
Result<ImportSource> source_of(const std::string& path);

/// How the import of one log ended.
enum class LogOutcome {
  kStored,              ///< stored, nothing skipped
  kStoredWithProblems,  ///< stored; some records were skipped or the file was truncated (see the problems)
  kUnreadable,          ///< not stored: the log could not be read at all
};

struct ImportedLog {
  std::string path;
  LogOutcome outcome = LogOutcome::kUnreadable;
  int64_t match_id = 0;  ///< the stored match's id (matches.id); 0 when not stored
};

struct ImportOptions {
  analysis::AnalysisConfig config;
  /// Logs analysed at once (>= 1). With 1 (or one log) the samples stream into the database as they are taken;
  /// with more, up to `jobs` logs are analysed at once while the finished ones are stored one by one in the order
  /// given, their samples waiting in temporary files.
  int jobs = 1;
  /// Velocity tracking: a robot with at most this many rows of telemetry and poses is read back into memory once
  /// and analysed there, a longer one is read back from the temporary file in every pass (the same results;
  /// nullopt: about 40 minutes of 11 v 11, 20 MB per worker).
  std::optional<size_t> velocity_rows_held;
};

/// What the import says as it goes, in input order. Either may be empty.
struct ImportProgress {
  /// Every problem of a log (skipped records, clock notes, velocity notes) and why an unreadable log was not
  /// stored, one message each.
  std::function<void(const std::string& message)> problem;
  /// What the import decided from the data, e.g. a dataset's command frame and team, with the evidence.
  std::function<void(const std::string& message)> note;
  /// A log stored as a match.
  std::function<void(const ImportedLog& log, const analysis::MatchResult& match)> stored;
};

/// Imports `sources` into `db`: each log or dataset becomes one match, stored in one transaction with its referee
/// statistics and velocity tracking (commands and firmware estimates of its telemetry records against vision). Returns
/// how each log's import ended, in input order. An error is an environment failure (the database or a temporary file
/// could not be written): the logs stored before it stay stored, nothing of the failing one is.
Result<std::vector<ImportedLog>> import_logs(analysis::MatchDatabase& db, std::span<const ImportSource> sources,
                                             const ImportOptions& options, const ImportProgress& progress = {});

/// The line `kickscope import` prints for a stored match: "path: match ID: yellow 2:1 blue, N kicks, ...".
std::string stored_match_line(const ImportedLog& log, const analysis::MatchResult& match);

}  // namespace kickscope::pipeline
