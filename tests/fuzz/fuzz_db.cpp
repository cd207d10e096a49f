// Fuzz target: every reader of the match database on a damaged copy of one (the input is the database file).
// Contract: no crash, no hang; each reader gives its result or an error, and never writes to the file.
#include <stdlib.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats_db.h"
#include "kickscope/analyzer/summary.h"
#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/reports/export.h"

namespace {

/// The file for this process's inputs, removed at exit (its name kept in a plain array: a string would be
/// destroyed before the exit handler runs).
char g_folder[] = "/tmp/kickscope-fuzz-db-XXXXXX";

std::string db_file() {
  static const bool made = [] {
    if (mkdtemp(g_folder) == nullptr) std::abort();
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(g_folder, ec);
    });
    return true;
  }();
  (void)made;
  return std::string(g_folder) + "/match.db";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = db_file();
  std::filesystem::remove(path + "-journal");
  std::ofstream(path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  {
    auto db = kickscope::analysis::MatchDatabase::open(path, kickscope::analysis::DbAccess::kRead);
    if (db) {
      (void)db->matches();
      if (auto s = kickscope::analysis::summarize(*db, std::nullopt)) {
        (void)kickscope::analysis::to_json(*s);
        (void)kickscope::analysis::summary_text(*db, *s);
        for (const auto& m : s->matches) (void)kickscope::analysis::referee_stats_json(*db, m.id);
      }
      if (auto v = kickscope::analysis::load_velocity(*db, std::nullopt, std::nullopt)) {
        (void)kickscope::analysis::format_velocity_tables(*v);
      }
    }
  }
  for (std::string_view table : kickscope::reports::kExportTables) {
    (void)kickscope::reports::export_table(path, table, kickscope::reports::ExportFormat::kCsv);
  }
  // The readers never write: the file is as it was.
  std::ifstream in(path, std::ios::binary);
  std::string after((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (after.size() != size || (size > 0 && std::memcmp(after.data(), data, size) != 0)) std::abort();
  return 0;
}
