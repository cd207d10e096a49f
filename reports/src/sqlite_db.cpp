// Read-only SQLite access for the reports (see sqlite_db.h).
#include "sqlite_db.h"

#include <sqlite3.h>

#include <algorithm>
#include <filesystem>

namespace kickscope::reports::detail {

void Query::Finalizer::operator()(sqlite3_stmt* stmt) const {
  sqlite3_finalize(stmt);
}
void Db::Closer::operator()(sqlite3* db) const {
  sqlite3_close(db);
}

bool Query::step() {
  const int rc = sqlite3_step(stmt_.get());
  if (rc == SQLITE_ROW) return true;
  if (rc != SQLITE_DONE) error_ = path_ + ": sqlite: " + sqlite3_errmsg(sqlite3_db_handle(stmt_.get()));
  return false;
}

Status Query::status() const {
  if (!error_.empty()) return Error{error_};
  return Ok{};
}

int Query::column_count() const {
  return sqlite3_column_count(stmt_.get());
}
std::string Query::column_name(int i) const {
  return sqlite3_column_name(stmt_.get(), i);
}

int Query::index(const std::string& name) const {
  for (int i = 0; i < column_count(); ++i) {
    if (column_name(i) == name) return i;
  }
  return -1;
}

bool Query::is_null(int i) const {
  return sqlite3_column_type(stmt_.get(), i) == SQLITE_NULL;
}
double Query::real(int i) const {
  return sqlite3_column_double(stmt_.get(), i);
}
int64_t Query::integer(int i) const {
  return sqlite3_column_int64(stmt_.get(), i);
}
int Query::type(int i) const {
  return sqlite3_column_type(stmt_.get(), i);
}

std::string Query::text(int i) const {
  const unsigned char* s = sqlite3_column_text(stmt_.get(), i);
  if (s == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(s), static_cast<size_t>(sqlite3_column_bytes(stmt_.get(), i)));
}

void Query::bind(int i, int64_t v) {
  sqlite3_bind_int64(stmt_.get(), i, v);
}
void Query::bind(int i, const std::string& v) {
  sqlite3_bind_text(stmt_.get(), i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}

Result<Db> Db::open(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Error{path + ": no such database"};
  Db db;
  db.path_ = path;
  sqlite3* raw = nullptr;
  // Read-write but query-only where the file allows it: the last connection to a WAL database then removes the
  // -wal and -shm files when it closes (a read-only one cannot), and nothing here can write.
  int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_close(raw);
    raw = nullptr;
    rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY, nullptr);
  }
  db.db_.reset(raw);
  if (rc != SQLITE_OK) return Error{path + ": sqlite: " + (raw ? sqlite3_errmsg(raw) : "cannot open")};
  sqlite3_busy_timeout(raw, 5000);
  if (sqlite3_exec(raw, "PRAGMA query_only = 1", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return Error{path + ": sqlite: " + sqlite3_errmsg(raw)};
  }
  // A file that is not a database fails on its first read, not at open: read the schema now.
  if (sqlite3_exec(raw, "SELECT count(*) FROM sqlite_master", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return Error{path + ": sqlite: " + sqlite3_errmsg(raw)};
  }
  return db;
}

Result<Query> Db::query(const std::string& sql) const {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &raw, nullptr) != SQLITE_OK) {
    sqlite3_finalize(raw);
    return Error{path_ + ": sqlite: " + sqlite3_errmsg(db_.get())};
  }
  return Query(std::unique_ptr<sqlite3_stmt, Query::Finalizer>(raw), path_);
}

bool Db::has_table(const std::string& name) const {
  auto q = query("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  if (!q) return false;
  q->bind(1, name);
  return q->step();
}

std::vector<std::string> Db::columns(const std::string& table) const {
  std::vector<std::string> names;
  auto q = query("SELECT name FROM pragma_table_info(?) ORDER BY cid");
  if (!q) return names;
  q->bind(1, table);
  while (q->step()) names.push_back(q->text(0));
  return names;
}

std::vector<std::string> Db::tables_with_prefix(const std::string& prefix) const {
  std::vector<std::string> names;
  auto q = query("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name");
  if (!q) return names;
  while (q->step()) {
    std::string n = q->text(0);
    if (n.rfind(prefix, 0) == 0) names.push_back(std::move(n));
  }
  return names;
}

}  // namespace kickscope::reports::detail
