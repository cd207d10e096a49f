// Command-line parsing shared by the subcommands (see options.h).
#include "options.h"

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

namespace kickscope::cli {

std::optional<int> parse_options(std::string_view command, const Args& args,
                                 const boost::program_options::options_description& options,
                                 boost::program_options::variables_map& vm,
                                 const boost::program_options::positional_options_description* positional,
                                 const boost::program_options::options_description* visible) {
  namespace po = boost::program_options;
  try {
    po::command_line_parser parser(args);
    parser.options(options);
    if (positional != nullptr) parser.positional(*positional);
    po::store(parser.run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::fprintf(stderr, "kickscope %s: %s\n", std::string(command).c_str(), e.what());
    return kExitUsage;
  }
  if (vm.count("help")) {
    std::cout << (visible != nullptr ? *visible : options) << "\n";
    return kExitOk;
  }
  return std::nullopt;
}

std::optional<int> require_database(const std::string& path) {
  if (std::filesystem::is_regular_file(path)) return std::nullopt;
  std::fprintf(stderr, "%s: no such database\n", path.c_str());
  return kExitUnreadable;
}

std::optional<analysis::MatchDatabase> open_database(const std::string& path) {
  if (require_database(path)) return std::nullopt;
  auto db = analysis::MatchDatabase::open(path, analysis::DbAccess::kRead);
  if (!db) {
    std::fprintf(stderr, "%s\n", db.error().message.c_str());
    return std::nullopt;
  }
  return std::move(db).value();
}

std::optional<int> check_database(const std::string& path) {
  if (!open_database(path)) return kExitUnreadable;
  return std::nullopt;
}

int database_failure(const std::string& path, int otherwise) {
  std::error_code ec;
  const bool damaged = std::filesystem::is_regular_file(path, ec) && analysis::MatchDatabase::damaged(path);
  return damaged ? kExitUnreadable : otherwise;
}

}  // namespace kickscope::cli
