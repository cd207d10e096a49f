// `kickscope info FILE... [--json]`: per-file summary of SSL logs.
#include <boost/program_options.hpp>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "kickscope/importers/log_summary.h"
#include "options.h"

namespace kickscope::cli {

int cmd_info(const Args& args) {
  namespace po = boost::program_options;
  std::vector<std::string> files;
  bool json = false;
  int64_t max_record = ssl_log::kDefaultMaxRecordSize;
  po::options_description opts("kickscope info FILE... [options]");
  opts.add_options()("help,h", "show this help")("json", po::bool_switch(&json), "one JSON object per line")(
      "max-record-size", po::value<int64_t>(&max_record)->default_value(max_record),
      "records claiming more payload bytes are treated as corruption")(
      "file", po::value<std::vector<std::string>>(&files), "log files (.log or .log.gz)");
  po::positional_options_description pos;
  pos.add("file", -1);
  po::variables_map vm;
  if (auto rc = parse_options("info", args, opts, vm, &pos)) return *rc;
  if (files.empty()) {
    std::fprintf(stderr, "kickscope info: no input files (see --help)\n");
    return kExitUsage;
  }
  int rc = kExitOk;
  ssl_log::ReaderOptions reader_options;
  reader_options.max_record_size = max_record;
  for (const auto& f : files) {
    auto s = ssl_log::summarize_log(f, reader_options);
    if (!s) {
      std::fprintf(stderr, "%s\n", s.error().message.c_str());
      rc = std::max(rc, static_cast<int>(kExitUnreadable));
      continue;
    }
    for (const auto& p : s->problems) std::fprintf(stderr, "%s\n", p.c_str());
    if (!s->clean()) rc = std::max(rc, static_cast<int>(kExitInputProblems));
    std::fputs((json ? ssl_log::to_json(*s) + "\n" : ssl_log::to_text(*s)).c_str(), stdout);
  }
  return rc;
}

}  // namespace kickscope::cli
