// Read-only access to the match database: RAII owners of sqlite3* and sqlite3_stmt*, columns read by name.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace kickscope::reports::detail {

/// One prepared statement being stepped. Errors are "path: sqlite: message".
class Query {
 public:
  /// Advances to the next row; false at the end or on error (then `status()` is not ok).
  bool step();
  Status status() const;

  int column_count() const;
  std::string column_name(int i) const;
  /// Index of a result column by name, or -1.
  int index(const std::string& name) const;
  bool is_null(int i) const;
  double real(int i) const;
  int64_t integer(int i) const;
  std::string text(int i) const;
  /// SQLite's storage class of the value in column i (SQLITE_INTEGER, SQLITE_FLOAT, SQLITE_TEXT, SQLITE_NULL, ...).
  int type(int i) const;

  void bind(int i, int64_t v);
  void bind(int i, const std::string& v);

 private:
  friend class Db;
  struct Finalizer {
    void operator()(sqlite3_stmt* stmt) const;
  };
  Query(std::unique_ptr<sqlite3_stmt, Finalizer> stmt, std::string path)
      : stmt_(std::move(stmt)), path_(std::move(path)) {}

  std::unique_ptr<sqlite3_stmt, Finalizer> stmt_;
  std::string path_;
  std::string error_;
};

/// A database opened read-only.
class Db {
 public:
  /// "path: no such database" when the file is missing; "path: sqlite: ..." when it is not a database.
  static Result<Db> open(const std::string& path);

  Result<Query> query(const std::string& sql) const;
  bool has_table(const std::string& name) const;
  /// Column names of a table in their declared order (empty when the table is absent).
  std::vector<std::string> columns(const std::string& table) const;
  /// Names of the tables whose name starts with `prefix`, sorted.
  std::vector<std::string> tables_with_prefix(const std::string& prefix) const;
  const std::string& path() const { return path_; }

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  Db() = default;

  std::string path_;
  std::unique_ptr<sqlite3, Closer> db_;
};

}  // namespace kickscope::reports::detail
