// The SQLite match database: one row per imported match and its events (schema: docs/analysis.md).
//
// A match is stored in one transaction; storing content whose SHA-256 is already present replaces that
// match (never a duplicate), and a failed store leaves the database as it was.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "kickscope/analyzer/events.h"
#include "kickscope/core/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace kickscope::analysis {

/// Where a match came from.
struct MatchSource {
  std::string file_name;
  std::string sha256;  ///< hex digest of the file content
  std::string kickscope_version;
};

/// A row of the matches table.
struct MatchRow {
  int64_t id = 0;
  std::string file_name;
  std::string sha256;
  std::string division;
  std::string yellow_team;
  std::string blue_team;
  int64_t yellow_score = 0;
  int64_t blue_score = 0;
  double duration_s = 0.0;
  std::string kickscope_version;
};

/// Move-only owner of a prepared statement.
class Statement {
 public:
  Statement() = default;
  explicit Statement(sqlite3_stmt* stmt) : stmt_(stmt) {}
  Statement(Statement&& o) noexcept : stmt_(std::exchange(o.stmt_, nullptr)) {}
  Statement& operator=(Statement&& o) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

class MatchDatabase {
 public:
  /// Opens (creating if needed) the database at `path`, in WAL mode, with the schema.
  static Result<MatchDatabase> open(const std::string& path);

  MatchDatabase(MatchDatabase&&) noexcept = default;
  MatchDatabase& operator=(MatchDatabase&&) noexcept = default;
  ~MatchDatabase();

  /// Stores a match in one transaction, replacing any match with the same SHA-256; returns its id.
  Result<int64_t> store(const MatchSource& source, const MatchResult& result);
  Result<std::vector<MatchRow>> matches();
  /// Runs SQL that returns nothing (tests, maintenance).
  Status exec(const std::string& sql);
  /// Prepares a statement; errors as "path: sqlite: message".
  Result<Statement> prepare(const std::string& sql);
  /// The first column of the first row of a query, as an integer (counts in tests and summaries).
  Result<int64_t> query_int(const std::string& sql);

  const std::string& path() const { return path_; }
  sqlite3* handle() const { return db_.get(); }

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  MatchDatabase() = default;
  Error sqlite_error(const std::string& what) const;

  std::string path_;
  std::unique_ptr<sqlite3, Closer> db_;
};

/// Hex SHA-256 of a file's bytes; "path: message" when it cannot be read.
Result<std::string> sha256_file(const std::string& path);

}  // namespace kickscope::analysis
