// The rows of an SQL query as text, for tests that look into a database (through the analyzer's SQLite wrapper).
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "kickscope/analyzer/sqlite.h"

namespace kickscope::testing {

/// Every row of `sql` on `db`, columns as text joined by '|' (NULL as "NULL"); a failing statement is a test
/// failure and gives the rows read before it.
inline std::vector<std::string> sql_rows(const analysis::Connection& db, const std::string& sql) {
  std::vector<std::string> rows;
  auto st = db.prepare(sql);
  if (!st) {
    ADD_FAILURE() << sql << ": " << st.error().message;
    return rows;
  }
  while (st->next()) {
    std::string row;
    for (int c = 0; c < st->column_count(); ++c) {
      row += (c > 0 ? "|" : "") + (st->is_null(c) ? std::string("NULL") : st->text(c));
    }
    rows.push_back(row);
  }
  if (!st->status()) ADD_FAILURE() << sql << ": " << st->status().error().message;
  return rows;
}

/// The same on the database file at `path`, opened read-only for the query.
inline std::vector<std::string> sql_rows(const std::string& path, const std::string& sql) {
  auto db = analysis::Connection::open(path, analysis::OpenMode::kReadOnly);
  if (!db) {
    ADD_FAILURE() << path << ": " << db.error().message;
    return {};
  }
  return sql_rows(*db, sql);
}

}  // namespace kickscope::testing
