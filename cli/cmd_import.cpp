// `kickscope import LOG|DIR... --db FILE [--dataset FILE] [--config FILE] [-j N]`: decode, analyse and store
// matches (SSL logs and CSV datasets) in the database.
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
#include "kickscope/platform/trace.h"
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
  progress.note = [](const std::string& message) { std::printf("note: %s\n", message.c_str()); };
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
  std::vector<std::string> files, dataset_files;
  std::string db_path, config_path, yellow_name, blue_name;
  pipeline::ImportOptions options;
  po::options_description opts("kickscope import LOG|DIR... --db FILE [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&db_path), "match database (created)")(
      "config", po::value<std::string>(&config_path), "analysis thresholds (JSON, see data/analysis/)")(
      "jobs,j", po::value<int>(&options.jobs)->default_value(1),
      "analyse this many logs at once (0: one per CPU); matches are stored one by one, in the order given")(
      "dataset", po::value<std::vector<std::string>>(&dataset_files),
      "a CSV dataset described by this file (JSON, see docs/datasets.md); repeatable")(
      "yellow-name", po::value<std::string>(&yellow_name), "the yellow team's name in CSV datasets")(
      "blue-name", po::value<std::string>(&blue_name), "the blue team's name in CSV datasets")(
      "log", po::value<std::vector<std::string>>(&files),
      "log files (.log or .log.gz), or folders of CSV datasets in a built-in layout (RobôCIn)");
  po::positional_options_description pos;
  pos.add("log", -1);
  po::variables_map vm;
  if (auto rc = parse_options("import", args, opts, vm, &pos)) return *rc;
  if ((files.empty() && dataset_files.empty()) || db_path.empty()) {
    std::fprintf(stderr, "kickscope import: need LOG|DIR... (or --dataset FILE) and --db FILE (see --help)\n");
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
  // Sources in the order given: logs and dataset folders, then dataset files. A folder of no known layout is
  // reported like a log that cannot be read.
  std::vector<pipeline::ImportSource> sources;
  int rc = kExitOk;
  for (const auto& f : files) {
    auto source = pipeline::source_of(f);
    if (!source) {
      std::fprintf(stderr, "%s\n", source.error().message.c_str());
      rc = kExitUnreadable;
      continue;
    }
    sources.push_back(std::move(*source));
  }
  for (const auto& f : dataset_files) {
    auto spec = csv::load_dataset_spec(f);
    if (!spec) {
      std::fprintf(stderr, "%s\n", spec.error().message.c_str());
      return kExitUsage;
    }
    sources.push_back({f, std::move(*spec)});
  }
  for (auto& s : sources) {
    if (!s.dataset) continue;
    if (!yellow_name.empty()) s.dataset->yellow_name = yellow_name;
    if (!blue_name.empty()) s.dataset->blue_name = blue_name;
  }
  if (sources.empty()) return rc;
  // A file that is not an empty or a kickscope database is refused before anything is written to it.
  trace("database opening");
  auto db = analysis::MatchDatabase::open(db_path);
  trace("database open");
  if (!db) {
    std::fprintf(stderr, "%s\n", db.error().message.c_str());
    return database_failure(db_path, kExitFailure);
  }
  auto logs = pipeline::import_logs(*db, sources, options, printed_import_progress());
  if (!logs) {
    std::fprintf(stderr, "%s\n", logs.error().message.c_str());
    return database_failure(db_path, kExitFailure);
  }
  return std::max(rc, import_exit_code(*logs));
}

}  // namespace kickscope::cli
