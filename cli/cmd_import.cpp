// `kickscope import LOG... --db FILE [--config FILE] [-j N]`: decode, analyse and store matches in the database.
#include <malloc.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "commands.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/pipeline/import.h"
#include "options.h"

namespace kickscope::cli {

int import_exit_code(const std::vector<pipeline::ImportedLog>& logs) {
  int rc = kExitOk;
  for (const auto& log : logs) {
    switch (log.outcome) {
      case pipeline::LogOutcome::kStored:
        break;
      case pipeline::LogOutcome::kStoredWithProblems:
        rc = std::max<int>(rc, kExitInputProblems);
        break;
      case pipeline::LogOutcome::kUnreadable:
        rc = std::max<int>(rc, kExitUnreadable);
        break;
    }
  }
  return rc;
}

pipeline::ImportProgress printed_import_progress() {
  pipeline::ImportProgress progress;
  progress.problem = [](const std::string& message) { std::fprintf(stderr, "%s\n", message.c_str()); };
  progress.stored = [](const pipeline::ImportedLog& log, const analysis::MatchResult& match) {
    std::printf("%s\n", pipeline::stored_match_line(log, match).c_str());
    std::fflush(stdout);
  };
  return progress;
}

int cmd_import(const Args& args) {
  namespace po = boost::program_options;
  // Blocks of 1 MiB and more come from mmap and go back to the system when freed. glibc raises this threshold to
  // the size of the first such block freed, after which the velocity analysis's grids (several MB per robot)
  // stayed in the heap and fragmented it: peak RSS of a 30-minute match with telemetry 186 -> 161 MB; the same
  // time, also for logs without telemetry.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  std::vector<std::string> files;
  std::string db_path, config_path;
  pipeline::ImportOptions options;
  po::options_description opts("kickscope import LOG... --db FILE [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&db_path), "match database (created)")(
      "config", po::value<std::string>(&config_path), "analysis thresholds (JSON, see data/analysis/)")(
      "jobs,j", po::value<int>(&options.jobs)->default_value(1),
      "analyse this many logs at once (0: one per CPU); matches are stored one by one, in the order given")(
      "log", po::value<std::vector<std::string>>(&files), "log files (.log or .log.gz)");
  po::positional_options_description pos;
  pos.add("log", -1);
  po::variables_map vm;
  if (auto rc = parse_options("import", args, opts, vm, &pos)) return *rc;
  if (files.empty() || db_path.empty()) {
    std::fprintf(stderr, "kickscope import: need LOG... and --db FILE (see --help)\n");
    return kExitUsage;
  }
  if (options.jobs < 0) {
    std::fprintf(stderr, "kickscope import: --jobs must be 0 or more, not %d\n", options.jobs);
    return kExitUsage;
  }
  if (options.jobs == 0) options.jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!config_path.empty()) {
    auto c = analysis::load_config(config_path);
    if (!c) {
      std::fprintf(stderr, "%s\n", c.error().message.c_str());
      return kExitUsage;
    }
    options.config = *c;
  }
  // A file that is not an empty or a kickscope database is refused before anything is written to it.
  auto db = analysis::MatchDatabase::open(db_path);
  if (!db) {
    std::fprintf(stderr, "%s\n", db.error().message.c_str());
    return database_failure(db_path, kExitFailure);
  }
  auto logs = pipeline::import_logs(*db, files, options, printed_import_progress());
  if (!logs) {
    std::fprintf(stderr, "%s\n", logs.error().message.c_str());
    return database_failure(db_path, kExitFailure);
  }
  return import_exit_code(*logs);
}

}  // namespace kickscope::cli
