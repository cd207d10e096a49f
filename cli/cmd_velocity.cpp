// `kickscope velocity --db FILE [--match ID] [--robot ID]`: prints the stored velocity-tracking tables.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "kickscope/analyzer/velocity_db.h"
#include "options.h"

namespace kickscope::cli {

int cmd_velocity(const Args& args) {
  namespace po = boost::program_options;
  std::string db_path;
  int64_t match_id = 0;
  int64_t robot_id = 0;
  po::options_description opts("kickscope velocity --db FILE [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&db_path), "match database")(
      "match", po::value<int64_t>(&match_id), "one match (id from the matches table); default: all")(
      "robot", po::value<int64_t>(&robot_id), "one robot id; default: all");
  po::variables_map vm;
  if (auto rc = parse_options("velocity", args, opts, vm)) return *rc;
  if (db_path.empty()) {
    std::fprintf(stderr, "kickscope velocity: need --db FILE (see --help)\n");
    return kExitUsage;
  }
  auto db = open_database(db_path);
  if (!db) return kExitUnreadable;
  auto tables = analysis::load_velocity(*db, vm.count("match") ? std::optional<int64_t>(match_id) : std::nullopt,
                                        vm.count("robot") ? std::optional<int64_t>(robot_id) : std::nullopt);
  if (!tables) {
    std::fprintf(stderr, "%s\n", tables.error().message.c_str());
    return kExitUnreadable;
  }
  std::fputs(analysis::format_velocity_tables(*tables).c_str(), stdout);
  return kExitOk;
}

}  // namespace kickscope::cli
