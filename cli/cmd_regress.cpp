// `kickscope regress RUN... [--junit FILE] [--update]`: replays stored controller runs through the current
// firmware in the simulator and compares the metrics with their baselines (docs/regress.md).
#include <algorithm>
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "kickscope/evaluation/regress_run.h"
#include "options.h"

namespace kickscope::cli {

int cmd_regress(const Args& args) {
  namespace po = boost::program_options;
  std::vector<std::string> runs;
  std::string junit_path;
  po::options_description opts("kickscope regress RUN... [options] (RUN: a run manifest, or a folder of *.json)");
  opts.add_options()("help,h", "show this help")("junit", po::value<std::string>(&junit_path),
                                                 "also write the results as JUnit XML to FILE")(
      "update", "rewrite the baselines of the given runs with the values measured now (on purpose only)");
  po::options_description hidden;
  hidden.add_options()("run", po::value<std::vector<std::string>>(&runs));
  po::options_description all;
  all.add(opts).add(hidden);
  po::positional_options_description positional;
  positional.add("run", -1);
  po::variables_map vm;
  if (auto rc = parse_options("regress", args, all, vm, &positional, &opts)) return *rc;
  if (runs.empty()) {
    std::fprintf(stderr, "kickscope regress: need at least one RUN (see --help)\n");
    return kExitUsage;
  }
  // A folder stands for its *.json files in name order; an empty folder is an error, not a pass.
  std::vector<std::string> files;
  for (const std::string& run : runs) {
    std::error_code ec;
    if (std::filesystem::is_directory(run, ec)) {
      std::vector<std::string> found;
      for (const auto& entry : std::filesystem::directory_iterator(run, ec)) {
        if (entry.path().extension() == ".json") found.push_back(entry.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) {
        std::fprintf(stderr, "%s: no run files (*.json) in this folder\n", run.c_str());
        return kExitUnreadable;
      }
      files.insert(files.end(), found.begin(), found.end());
    } else {
      files.push_back(run);
    }
  }
  const bool update = vm.count("update") > 0;
  std::vector<sim::RunResult> results;
  bool unreadable = false, regressed = false;
  for (const std::string& file : files) {
    results.push_back(evaluation::regress_run(file, update));
    if (!results.back().error.empty()) {
      std::fprintf(stderr, "%s\n", results.back().error.c_str());
      unreadable = true;
    }
    regressed = regressed || results.back().regressed();
  }
  std::fputs(sim::format_table(results).c_str(), stdout);
  if (!junit_path.empty()) {
    std::ofstream out(junit_path, std::ios::binary | std::ios::trunc);
    out << sim::junit_xml(results);
    if (!out.flush()) {
      std::fprintf(stderr, "%s: cannot write JUnit XML\n", junit_path.c_str());
      return kExitFailure;
    }
  }
  if (unreadable) return kExitUnreadable;
  if (regressed && !update) {
    std::fprintf(stderr, "kickscope regress: regression (metrics marked WORSE)\n");
    return kExitInputProblems;
  }
  return kExitOk;
}

}  // namespace kickscope::cli
