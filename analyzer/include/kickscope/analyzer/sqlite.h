// The project's one SQLite wrapper: move-only owners of a connection and a prepared statement, RAII transactions
// and savepoints, and the error texts every user of the match database reports ("path: what: SQLite's message").
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/result.h"

struct sqlite3;
struct sqlite3_stmt;

namespace kickscope::analysis {

/// How a connection opens its file.
enum class OpenMode {
  kReadOnly,
  kReadWrite,        ///< the file must exist
  kReadWriteCreate,  ///< a missing file becomes an empty database
};

/// Whether SQLite guards the connection with its own mutexes. kHandOver (SQLITE_OPEN_NOMUTEX) saves a lock pair
/// per bind, step and reset; the connection must then be used by one thread at a time.
enum class Threading { kSerialized, kHandOver };

/// What kind of failure the last call on a connection reported (SQLite's primary result code).
enum class SqlFailure { kNone, kBusy, kNotADatabase, kCorrupt, kOther };

/// The storage class of a result column's value.
enum class ColumnType { kInteger, kReal, kText, kBlob, kNull };

/// Result of one step of a statement.
enum class StepResult { kRow, kDone, kError };

/// One prepared statement. Parameters are numbered from 1, result columns from 0. Errors read as
/// "path: sqlite: message", path being the connection's.
class Statement {
 public:
  Statement() = default;
  Statement(Statement&& o) noexcept;
  Statement& operator=(Statement&& o) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  explicit operator bool() const { return stmt_ != nullptr; }

  void bind_int(int param, int64_t v);
  void bind_real(int param, double v);
  /// Copies the text (SQLITE_TRANSIENT).
  void bind_text(int param, std::string_view v);
  /// The text must outlive the statement's next step (SQLITE_STATIC), e.g. a string literal.
  void bind_static_text(int param, std::string_view v);
  void bind_null(int param);

  StepResult step();
  /// Steps to the next row: false at the end or on an error, which status() then returns.
  bool next();
  /// The error of the last failed next(), if any.
  Status status() const;
  /// Steps a statement that returns no row, then resets it and clears its bindings for the next use.
  Status run();
  void reset();
  void clear_bindings();

  int column_count() const;
  std::string column_name(int col) const;
  /// Index of a result column by name, or -1.
  int column_index(std::string_view name) const;
  ColumnType type(int col) const;
  bool is_null(int col) const { return type(col) == ColumnType::kNull; }
  int64_t integer(int col) const;
  double real(int col) const;
  /// The column as text ("" for NULL).
  std::string text(int col) const;

  /// SQLite's message for the last error on this statement's connection.
  std::string message() const;
  /// "path: sqlite: message".
  Error error() const;

 private:
  friend class Connection;
  Statement(sqlite3_stmt* stmt, std::string path) : stmt_(stmt), path_(std::move(path)) {}

  sqlite3_stmt* stmt_ = nullptr;
  std::string path_;
  std::string failure_;  ///< set by a failed next()
};

/// One open database file.
class Connection {
 public:
  /// Opens `path`; on failure the error is SQLite's message alone (callers name the file and what they tried).
  /// A file that is not SQLite opens fine and fails on its first read.
  static Result<Connection> open(const std::string& path, OpenMode mode, Threading threading = Threading::kSerialized);

  Connection(Connection&&) noexcept = default;
  Connection& operator=(Connection&&) noexcept = default;
  ~Connection();

  /// Runs SQL (several statements allowed) that returns nothing; error "path: sqlite: message".
  Status exec(const std::string& sql);
  /// Error "path: sqlite: message".
  Result<Statement> prepare(const std::string& sql) const;
  /// The first column of the first row of a query as an integer, 0 without a row; error "path: sqlite: message".
  Result<int64_t> query_int(const std::string& sql);

  /// Whether the database has a table of that name.
  bool has_table(const std::string& name) const;
  /// Column names of a table in their declared order (empty when the table is absent).
  std::vector<std::string> columns(const std::string& table) const;
  /// Names of the tables whose name starts with `prefix`, sorted.
  std::vector<std::string> tables_with_prefix(const std::string& prefix) const;

  /// How long a statement waits for another connection's lock.
  void set_busy_timeout(int ms);
  /// Text that message() appends to the message of a lock that did not come free (what may hold it).
  void set_busy_note(std::string note) { busy_note_ = std::move(note); }
  int64_t last_insert_rowid() const;

  /// SQLite's message for the last error, followed for a lock that did not come free by the busy note.
  std::string message() const;
  /// Bare SQLite message for the last error, without explanation.
  std::string sqlite_message() const;
  SqlFailure last_failure() const;
  /// "path: what: message()".
  Error error(std::string_view what) const;
  const std::string& path() const { return path_; }

 private:
  struct Closer {
    void operator()(sqlite3* db) const;
  };
  Connection() = default;

  std::string path_;
  std::unique_ptr<sqlite3, Closer> db_;
  std::string busy_note_;
};

/// A transaction from begin() until commit(); destroyed before, it rolls back. The connection must outlive it
/// and stay in place (as for a Savepoint).
class Transaction {
 public:
  enum class Kind { kDeferred, kImmediate };
  /// Error "path: cannot begin a transaction: message".
  static Result<Transaction> begin(Connection& db, Kind kind = Kind::kDeferred);
  Transaction(Transaction&& o) noexcept;
  Transaction& operator=(Transaction&&) = delete;
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction() { rollback(); }

  bool active() const { return db_ != nullptr; }
  /// Commits; the error is Connection::error(what).
  Status commit(std::string_view what = "sqlite");
  /// Rolls back (errors ignored: SQLite rolls back a transaction it could not finish anyway).
  void rollback();

 private:
  explicit Transaction(Connection& db) : db_(&db) {}
  Connection* db_ = nullptr;
};

/// A savepoint named `name` from begin() until release(): on its own a transaction, inside one a part of it that
/// can be undone alone. Destroyed before release(), it rolls back to where it began and is released.
class Savepoint {
 public:
  /// Errors as Connection::exec.
  static Result<Savepoint> begin(Connection& db, std::string name);
  Savepoint(Savepoint&& o) noexcept;
  Savepoint& operator=(Savepoint&&) = delete;
  Savepoint(const Savepoint&) = delete;
  Savepoint& operator=(const Savepoint&) = delete;
  ~Savepoint();

  Status release();

 private:
  Savepoint(Connection& db, std::string name) : db_(&db), name_(std::move(name)) {}
  Connection* db_ = nullptr;
  std::string name_;
};

/// The folder SQLite puts its temporary files in ("" for its default); process-wide.
std::string sqlite_temp_directory();
/// Sets it ("" restores the default). Not thread-safe: call before any connection is opened.
void set_sqlite_temp_directory(const std::string& dir);

}  // namespace kickscope::analysis
