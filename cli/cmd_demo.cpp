// `kickscope demo`: the main job on the embedded default: make a short match log, read it back, and write
// the results into out/demo/.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "kickscope/importers/log_summary.h"
#include "kickscope/importers/synthetic_log.h"

namespace kickscope::cli {

int cmd_demo(const Args& args) {
  namespace po = boost::program_options;
  std::string out_dir = "out/demo";
  po::options_description opts("kickscope demo [options]");
  opts.add_options()("help,h", "show this help")("out", po::value<std::string>(&out_dir)->default_value(out_dir),
                                                  "output folder");
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(opts).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::fprintf(stderr, "kickscope demo: %s\n", e.what());
    return kExitUsage;
  }
  if (vm.count("help")) {
    std::cout << opts << "\n";
    return kExitOk;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::fprintf(stderr, "kickscope demo: %s: cannot create: %s\n", out_dir.c_str(), ec.message().c_str());
    return kExitFailure;
  }
  const std::string log_path = out_dir + "/demo.log.gz";
  ssl_log::SyntheticLogOptions o;
  o.duration_s = 60;
  o.cameras = 2;
  o.robots_per_team = 6;
  o.writer.gzip = true;
  auto written = ssl_log::write_synthetic_log(log_path, o);
  if (!written) {
    std::fprintf(stderr, "kickscope demo: %s\n", written.error().message.c_str());
    return kExitFailure;
  }
  auto summary = ssl_log::summarize_log(log_path);
  if (!summary) {
    std::fprintf(stderr, "kickscope demo: %s\n", summary.error().message.c_str());
    return kExitFailure;
  }
  const std::string text = ssl_log::to_text(*summary);
  std::ofstream(out_dir + "/info.txt") << text;
  std::ofstream(out_dir + "/info.json") << ssl_log::to_json(*summary) << "\n";
  std::fputs(text.c_str(), stdout);
  std::printf("\nwrote %s, %s/info.txt and %s/info.json\n", log_path.c_str(), out_dir.c_str(), out_dir.c_str());
  return summary->clean() ? kExitOk : kExitInputProblems;
}

}  // namespace kickscope::cli
