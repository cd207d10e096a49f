// `kickscope demo`: the main job on the embedded default: simulate a short match, read the log back, import
// and analyse it into a match database, and leave everything in out/demo/.
#include <malloc.h>

#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/summary.h"
#include "kickscope/importers/log_summary.h"
#include "kickscope/pipeline/import.h"
#include "kickscope/reports/progress.h"
#include "kickscope/reports/report.h"
#include "kickscope/sim/match.h"
#include "options.h"

namespace kickscope::cli {

int cmd_demo(const Args& args) {
  namespace po = boost::program_options;
  std::string out_dir = "out/demo";
  po::options_description opts("kickscope demo [options]");
  opts.add_options()("help,h", "show this help")("out", po::value<std::string>(&out_dir)->default_value(out_dir),
                                                 "output folder");
  po::variables_map vm;
  if (auto rc = parse_options("demo", args, opts, vm)) return *rc;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "kickscope demo: %s: cannot create: %s\n", out_dir.c_str(), ec.message().c_str());
    return kExitFailure;
  }

  // 1. Simulate.
  const std::string log_path = out_dir + "/demo.log.gz";
  std::printf("== simulate\n");
  auto sim = sim::run_match(sim::demo_config(log_path));
  if (!sim) {
    std::fprintf(stderr, "kickscope demo: %s\n", sim.error().message.c_str());
    return kExitFailure;
  }
  std::printf("%s %u - %u %s; ground truth in %s\n", "KS Yellow", sim->yellow_score, sim->blue_score, "KS Blue",
              sim->truth_path.c_str());

  // 2. Read it back.
  std::printf("\n== info\n");
  auto summary = ssl_log::summarize_log(log_path);
  if (!summary) {
    std::fprintf(stderr, "kickscope demo: %s\n", summary.error().message.c_str());
    return kExitFailure;
  }
  const std::string text = ssl_log::to_text(*summary);
  std::ofstream(out_dir + "/info.txt") << text;
  std::ofstream(out_dir + "/info.json") << ssl_log::to_json(*summary) << "\n";
  std::fputs(text.c_str(), stdout);

  // 3. Import and analyse into the match database (the heap as `kickscope import` sets it, see cmd_import.cpp).
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
  const std::string db_path = out_dir + "/demo.db";
  std::printf("\n== import and analyse\n");
  std::fflush(stdout);
  {
    auto db = analysis::MatchDatabase::open(db_path);
    if (!db) {
      std::fprintf(stderr, "%s\n", db.error().message.c_str());
      return database_failure(db_path, kExitFailure);
    }
    const std::vector<pipeline::ImportSource> logs{{log_path, std::nullopt}};
    auto imported = pipeline::import_logs(*db, logs, pipeline::ImportOptions{}, printed_import_progress());
    if (!imported) {
      std::fprintf(stderr, "%s\n", imported.error().message.c_str());
      return database_failure(db_path, kExitFailure);
    }
    if (const int rc = import_exit_code(*imported); rc != kExitOk) return rc;
    auto tables = analysis::summarize(*db, std::nullopt);
    auto printed = tables ? analysis::summary_text(*db, *tables) : Result<std::string>(tables.error());
    if (!printed) {
      std::fprintf(stderr, "%s\n", printed.error().message.c_str());
      return database_failure(db_path, kExitFailure);
    }
    std::fputs(printed->c_str(), stdout);
  }

  // 4. The report.
  std::printf("\n== report\n");
  std::fflush(stdout);
  reports::ReportOptions report;
  report.db_path = db_path;
  report.out_dir = out_dir;
  reports::ProgressBar bar("report");
  auto files = reports::write_report(report, [&](size_t done, size_t total) { bar.update(done, total); });
  bar.finish();
  if (!files) {
    std::fprintf(stderr, "%s\n", files.error().message.c_str());
    return database_failure(db_path, kExitUnreadable);
  }
  for (const auto& note : files->notes) std::printf("note: %s\n", note.c_str());
  std::printf("%s\n", files->index_html.c_str());
  std::printf("\nwrote %s (log), %s (truth), %s (match database), %s/info.txt\nreport: %s/index.html\n",
              log_path.c_str(), sim->truth_path.c_str(), db_path.c_str(), out_dir.c_str(), out_dir.c_str());
  return kExitOk;
}

}  // namespace kickscope::cli
