// `kickscope localization LOG [--truth FILE] [--json]`: how well the robots' own pose estimates (telemetry)
// match the truth or the log's vision.
#include <boost/program_options.hpp>
#include <cstdio>
#include <optional>
#include <string>

#include "commands.h"
#include "kickscope/sim/rcj_localization.h"
#include "options.h"

namespace kickscope::cli {

int cmd_localization(const Args& args) {
  namespace po = boost::program_options;
  std::string log_path;
  std::string truth_path;
  double near_m = 0.3;
  bool json = false;
  po::options_description opts("kickscope localization LOG [--truth FILE.truth.jsonl] [--json]");
  opts.add_options()("help,h", "show this help")("log", po::value<std::string>(&log_path), "the SSL log")(
      "truth", po::value<std::string>(&truth_path),
      "the simulator's truth file (default: compare with the log's vision detections)")(
      "near", po::value<double>(&near_m)->default_value(near_m, "0.3"),
      "another robot within this distance (m) counts as near")("json", po::bool_switch(&json), "print JSON");
  po::positional_options_description pos;
  pos.add("log", 1);
  po::variables_map vm;
  if (auto rc = parse_options("localization", args, opts, vm, &pos)) return *rc;
  if (log_path.empty()) {
    std::fprintf(stderr, "kickscope localization: need a LOG (see --help)\n");
    return kExitUsage;
  }
  if (!(near_m > 0.0)) {
    std::fprintf(stderr, "kickscope localization: near: must be a positive distance in metres\n");
    return kExitUsage;
  }
  auto rep = sim::measure_localization(log_path, truth_path.empty() ? std::nullopt : std::optional(truth_path), near_m);
  if (!rep.ok()) {
    std::fprintf(stderr, "%s\n", rep.error().message.c_str());
    return kExitUnreadable;
  }
  for (const std::string& p : rep->problems) std::fprintf(stderr, "%s\n", p.c_str());
  std::fputs((json ? sim::localization_json(*rep) : sim::format_localization(*rep)).c_str(), stdout);
  return rep->problems.empty() ? kExitOk : kExitInputProblems;
}

}  // namespace kickscope::cli
