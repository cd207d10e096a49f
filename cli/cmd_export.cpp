// `kickscope export --db FILE --table T --format csv|json [--match ID] [--out FILE]`: one table of the database.
#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.h"
#include "kickscope/reports/export.h"
#include "options.h"

namespace kickscope::cli {

int cmd_export(const Args& args) {
  namespace po = boost::program_options;
  std::string db_path, table, format_text = "csv", out_path;
  int64_t match_id = 0;
  po::options_description opts("kickscope export --db FILE --table TABLE [options]");
  opts.add_options()("help,h", "show this help")("db", po::value<std::string>(&db_path), "match database")(
      "table", po::value<std::string>(&table), "shots, passes, possessions, attack_starts, offside or velocity")(
      "format", po::value<std::string>(&format_text)->default_value(format_text), "csv or json")(
      "match", po::value<int64_t>(&match_id), "one match (id from the matches table); default: all")(
      "out", po::value<std::string>(&out_path), "write to FILE instead of standard output");
  po::variables_map vm;
  if (auto rc = parse_options("export", args, opts, vm)) return *rc;
  if (db_path.empty() || table.empty()) {
    std::fprintf(stderr, "kickscope export: need --db FILE and --table TABLE (see --help)\n");
    return kExitUsage;
  }
  auto format = reports::parse_export_format(format_text);
  if (!format) {
    std::fprintf(stderr, "kickscope export: %s\n", format.error().message.c_str());
    return kExitUsage;
  }
  if (auto rc = check_database(db_path)) return *rc;
  auto text = reports::export_table(db_path, table, *format,
                                    vm.count("match") ? std::optional<int64_t>(match_id) : std::nullopt);
  if (!text) {
    const bool usage = text.error().message.rfind("table:", 0) == 0;
    std::fprintf(stderr, "%s%s\n", usage ? "kickscope export: " : "", text.error().message.c_str());
    return usage ? kExitUsage : kExitUnreadable;
  }
  if (out_path.empty()) {
    std::fwrite(text->data(), 1, text->size(), stdout);
    return kExitOk;
  }
  std::ofstream out(out_path, std::ios::binary);
  out << *text;
  out.close();
  if (!out) {
    std::fprintf(stderr, "%s: cannot write\n", out_path.c_str());
    return kExitFailure;
  }
  return kExitOk;
}

}  // namespace kickscope::cli
