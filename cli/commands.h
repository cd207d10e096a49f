// The kickscope subcommands; each takes the arguments after its name and returns the process exit code.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/pipeline/import.h"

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

/// The exit code of an import: the worst of its logs (kExitInputProblems for records skipped, kExitUnreadable
/// for a log not stored).
int import_exit_code(const std::vector<pipeline::ImportedLog>& logs);
/// The import's problems to stderr and a line per stored match to stdout, as `kickscope import` prints them.
pipeline::ImportProgress printed_import_progress();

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

/// The RoboCupJunior simulator behind `rcj-sim` and `sim --field rcj`; `command` names it in help and errors.
int run_rcj_sim(std::string_view command, const Args& args);

}  // namespace kickscope::cli
