// `kickscope report --db FILE [--match ID] --out DIR`: the figures and index.html of the match report.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "kickscope/reports/progress.h"
#include "kickscope/reports/report.h"
#include "options.h"

namespace kickscope::cli {

int cmd_report(const Args& args) {
  namespace po = boost::program_options;
  reports::ReportOptions options;
  int64_t match_id = 0;
  po::options_description opts("kickscope report --db FILE --out DIR [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&options.db_path), "match database")(
      "match", po::value<int64_t>(&match_id), "one match (id from the matches table); default: all")(
      "out", po::value<std::string>(&options.out_dir), "output folder for index.html and the PNG figures");
  po::variables_map vm;
  if (auto rc = parse_options("report", args, opts, vm)) return *rc;
  if (options.db_path.empty() || options.out_dir.empty()) {
    std::fprintf(stderr, "kickscope report: need --db FILE and --out DIR (see --help)\n");
    return kExitUsage;
  }
  if (vm.count("match")) options.match_id = match_id;
  if (auto rc = check_database(options.db_path)) return *rc;
  std::error_code ec;
  std::filesystem::create_directories(options.out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "%s: cannot create: %s\n", options.out_dir.c_str(), ec.message().c_str());
    return kExitFailure;
  }
  reports::ProgressBar bar("report");
  auto files = reports::write_report(options, [&](size_t done, size_t total) { bar.update(done, total); });
  bar.finish();
  if (!files) {
    std::fprintf(stderr, "%s\n", files.error().message.c_str());
    return database_failure(options.db_path, options.match_id ? kExitUsage : kExitUnreadable);
  }
  for (const auto& note : files->notes) std::printf("note: %s\n", note.c_str());
  std::printf("%s\n", files->index_html.c_str());
  return kExitOk;
}

}  // namespace kickscope::cli
