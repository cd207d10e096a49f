// The kickscope subcommands; each takes the arguments after its name and returns the process exit code.
#pragma once

#include <string>
#include <vector>

#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats.h"
#include "velocity_import.h"

namespace kickscope::cli {

/// Exit codes, documented in the README.
enum ExitCode : int {
  kExitOk = 0,             ///< everything read and done
  kExitInputProblems = 1,  ///< some input was bad (records skipped, file truncated); results cover the rest
  kExitUsage = 2,          ///< bad command line
  kExitUnreadable = 3,     ///< an input could not be read at all (missing, not a log, unsupported version)
  kExitFailure = 4,        ///< environment failure (disk full, out of memory, ...)
};

using Args = std::vector<std::string>;

/// What one pass over a log gathers besides the match events.
struct LogExtras {
  analysis::RefereeStatsBuilder referee;
  VelocityCollector velocity;
};

class SampleSpool;

/// Reads one log and feeds every record to the analysis (see cmd_import.cpp). With `file_digest`, a plain log's
/// bytes are fed to it as they are read (from byte 0; fewer than the file's if the read stopped early). With
/// `spool` (and no writer), the tracked and offside samples go there instead of into the result.
Result<analysis::MatchResult> analyze_log(const std::string& path, const analysis::AnalysisConfig& config,
                                          std::vector<std::string>& problems, analysis::MatchWriter* writer,
                                          LogExtras* extras, analysis::Sha256* file_digest = nullptr,
                                          SampleSpool* spool = nullptr);

/// The subcommands, one per cmd_<name>.cpp; main.cpp's table lists them with their summaries.
int cmd_analyze(const Args& args);
int cmd_camera(const Args& args);
int cmd_demo(const Args& args);
int cmd_export(const Args& args);
int cmd_import(const Args& args);
int cmd_info(const Args& args);
int cmd_localization(const Args& args);
int cmd_mcl(const Args& args);
int cmd_rcj_sim(const Args& args);
int cmd_regress(const Args& args);
int cmd_report(const Args& args);
int cmd_sim(const Args& args);
int cmd_velocity(const Args& args);
int cmd_vision(const Args& args);

}  // namespace kickscope::cli
