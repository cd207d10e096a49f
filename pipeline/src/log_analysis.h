// One log's pass through the analysis: the records fed in log order to the match analysis, the referee statistics
// and the velocity tracking; shared by import.cpp's sequential and parallel imports.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "command_spool.h"
#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"
#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats.h"
#include "kickscope/core/result.h"
#include "kickscope/importers/csv_dataset.h"
#include "sample_spool.h"
#include "velocity_collector.h"

namespace kickscope::pipeline {

/// What one pass over a log gathers besides the match events.
struct LogExtras {
  analysis::RefereeStatsBuilder referee;
  VelocityCollector velocity;
};

/// Where an analysis's tracked and offside samples go: kept in the MatchResult (monostate), streamed into the
/// match being written, or held in a spool until the match's turn to be stored.
using SampleTarget = std::variant<std::monostate, analysis::MatchWriter*, SampleSpool*>;

/// One log's (or CSV dataset's) import, from its analysis until its match is stored.
struct ImportJob {
  std::string path;                         ///< the log, or the dataset's folder or file
  std::optional<csv::DatasetSpec> dataset;  ///< a CSV dataset instead of a log
  std::vector<std::string> problems;        ///< "path:offset: message", in log order
  std::vector<std::string> notes;           ///< what was decided from the data (a dataset's command frame, ...)
  Result<analysis::MatchResult> result = Error{"not analysed"};
  Result<std::string> digest = Error{"no digest"};  ///< SHA-256 of the file, hex
  /// The referee statistics and velocity tracking; without them the pass feeds the match analysis alone.
  std::unique_ptr<LogExtras> extras;
  std::unique_ptr<SampleSpool> samples;    ///< a parallel import's samples, until the match is stored
  CommandSpool commands;                   ///< a dataset's robot commands, until the match is stored
  std::vector<std::string> dataset_files;  ///< a dataset's files, for its digest
};

/// Reads `job.path` and feeds its vision, referee and tracker records (and, with `job.extras`, its telemetry) to the
/// analysis in log order, on two threads for a plain log (see DecodingReader). Sets `job.result` (an error when
/// the log cannot be opened) and appends to `job.problems` every record skipped and every clock problem. With
/// `file_digest`, a plain log's bytes are fed to it as they are read (from byte 0; fewer than the file's if the
/// read stopped early). A failure of the database while samples stream into it is thrown (an environment failure).
void analyze(ImportJob& job, const analysis::AnalysisConfig& config, SampleTarget samples,
             analysis::Sha256* file_digest = nullptr);

/// The same for a CSV dataset (`job.dataset`): each stretch of time its windows cover without a gap is analysed
/// on its own (nothing is analysed across a gap) and the stretches are joined into one match; the referee
/// statistics leave the gaps out; the commands go to `job.commands` and, with `job.extras`, to the velocity
/// tracking. Sets `job.dataset_files`.
void analyze_dataset(ImportJob& job, const analysis::AnalysisConfig& config, SampleTarget samples);

/// Connects the analyzer's sample sinks to `target`; a database error is kept in `error` (the first one).
void connect_samples(analysis::MatchAnalyzer& analyzer, SampleTarget target, std::optional<Error>& error);

}  // namespace kickscope::pipeline
