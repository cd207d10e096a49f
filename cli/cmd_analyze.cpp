// `kickscope analyze --db FILE [--match ID] [--json]`: summary tables over the match database.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>
#include "commands.h"
#include "kickscope/analyzer/referee_stats_db.h"
#include "kickscope/analyzer/summary.h"
#include "options.h"

namespace kickscope::cli {

int cmd_analyze(const Args& args) {
  namespace po = boost::program_options;
  std::string db_path;
  int64_t match_id = 0;
  bool json = false;
  po::options_description opts("kickscope analyze --db FILE [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&db_path), "match database")(
      "match", po::value<int64_t>(&match_id), "one match (id from the matches table); default: all")(
      "json", po::bool_switch(&json), "JSON instead of text tables");
  po::variables_map vm;
  if (auto rc = parse_options("analyze", args, opts, vm)) return *rc;
  if (db_path.empty()) {
    std::fprintf(stderr, "kickscope analyze: need --db FILE (see --help)\n");
    return kExitUsage;
  }
  auto db = open_database(db_path);
  if (!db) return kExitUnreadable;
  auto summary = analysis::summarize(*db, vm.count("match") ? std::optional<int64_t>(match_id) : std::nullopt);
  if (!summary) {
    std::fprintf(stderr, "%s\n", summary.error().message.c_str());
    return database_failure(db_path, kExitUsage);
  }
  // Referee-level statistics per match, after the event tables.
  if (json) {
    auto j = nlohmann::ordered_json::parse(analysis::to_json(*summary));
    auto& referee = j["referee"] = nlohmann::ordered_json::object();
    for (const auto& m : summary->matches) {
      auto r = analysis::referee_stats_json(*db, m.id);
      if (!r) {
        std::fprintf(stderr, "%s\n", r.error().message.c_str());
        return database_failure(db_path, kExitFailure);
      }
      referee[std::to_string(m.id)] = nlohmann::ordered_json::parse(*r);
    }
    std::fputs((j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n").c_str(), stdout);
    return kExitOk;
  }
  auto text = analysis::summary_text(*db, *summary);
  if (!text) {
    std::fprintf(stderr, "%s\n", text.error().message.c_str());
    return database_failure(db_path, kExitFailure);
  }
  std::fputs(text->c_str(), stdout);
  return kExitOk;
}

}  // namespace kickscope::cli
