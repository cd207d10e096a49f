// The SQLite wrapper (see sqlite.h): the only file of the project that calls SQLite's C API.
#include "kickscope/analyzer/sqlite.h"

#include <sqlite3.h>

#include <cstddef>
#include <cstring>
#include <mutex>
#include <optional>
#include <utility>

#include "kickscope/platform/huge_pages.h"

namespace kickscope::analysis {

namespace {

/// SQLite's page-cache lines of 16 KiB pages (the match database's page size: 16 KiB of page and pcache1's 264
/// bytes of headers in SQLite 3.40) come from one reserved region instead of the allocating thread's heap. From
/// the heap, every new line of an import's page cache grew the database thread's arena by one mprotect call and
/// faulted in its four 4 KiB pages one by one (about 1300 calls and 5000 faults for the 21 MB of a 30-minute
/// Division B match). Here the region is prefaulted 2 MiB at a time, in huge pages where the kernel gives them.
/// Lines are reused (a free list), never returned to the system before exit; every other allocation, and any line
/// once the region is used up, goes to SQLite's own allocator. Nothing SQLite decides depends on where its memory
/// comes from: its page cache, its spills and its results are the same.
class PageLines {
 public:
  static constexpr int kMinBytes = 16 * 1024 + 1;          ///< a smaller request is no 16 KiB page's line
  static constexpr int kLineBytes = 17 * 1024;             ///< a 16 KiB page's line with room for larger headers
  static constexpr size_t kRegionBytes = size_t{1} << 30;  ///< address space only (MAP_NORESERVE)

  /// Installs the allocator; must run before SQLite initialises itself. False (SQLite keeps its own allocator)
  /// where the region cannot be reserved.
  static bool install() {
    static PageLines lines;
    if (lines.begin_ == nullptr) return false;
    if (sqlite3_config(SQLITE_CONFIG_GETMALLOC, &lines.system_) != SQLITE_OK) return false;
    self_ = &lines;
    sqlite3_mem_methods methods{&malloc_, &free_, &realloc_, &size_, &roundup_, &init_, &shutdown_, nullptr};
    return sqlite3_config(SQLITE_CONFIG_MALLOC, &methods) == SQLITE_OK;
  }

 private:
  PageLines() : region_(kRegionBytes, /*reserve_only=*/true) {
    begin_ = reinterpret_cast<char*>(region_.data());
    end_ = begin_ + region_.size();
    next_ = begin_;
    populated_ = begin_;
  }

  bool owns(const void* p) const { return static_cast<const char*>(p) >= begin_ && static_cast<const char*>(p) < end_; }

  void* take() {
    std::lock_guard lock(mutex_);
    if (free_list_ != nullptr) {
      void* line = free_list_;
      std::memcpy(&free_list_, line, sizeof free_list_);
      return line;
    }
    if (static_cast<size_t>(end_ - next_) < kLineBytes) return nullptr;
    char* line = next_;
    next_ += kLineBytes;
    while (populated_ < next_) {
      region_.populate(static_cast<size_t>(populated_ - begin_), HugePages::kPageBytes);
      populated_ += HugePages::kPageBytes;
    }
    return line;
  }

  void give_back(void* line) {
    std::lock_guard lock(mutex_);
    std::memcpy(line, &free_list_, sizeof free_list_);
    free_list_ = line;
  }

  static void* malloc_(int n) {
    if (n >= kMinBytes && n <= kLineBytes) {
      if (void* line = self_->take()) return line;
    }
    return self_->system_.xMalloc(n);
  }
  static void free_(void* p) {
    if (self_->owns(p)) {
      self_->give_back(p);
    } else {
      self_->system_.xFree(p);
    }
  }
  static void* realloc_(void* p, int n) {
    if (!self_->owns(p)) return self_->system_.xRealloc(p, n);
    if (n <= kLineBytes) return p;
    void* moved = self_->system_.xMalloc(n);
    if (moved == nullptr) return nullptr;
    std::memcpy(moved, p, kLineBytes);
    self_->give_back(p);
    return moved;
  }
  static int size_(void* p) { return self_->owns(p) ? kLineBytes : self_->system_.xSize(p); }
  static int roundup_(int n) { return n >= kMinBytes && n <= kLineBytes ? kLineBytes : self_->system_.xRoundup(n); }
  static int init_(void*) { return self_->system_.xInit(self_->system_.pAppData); }
  static void shutdown_(void*) { self_->system_.xShutdown(self_->system_.pAppData); }

  static inline PageLines* self_ = nullptr;
  sqlite3_mem_methods system_{};
  HugePages region_;  ///< empty where it could not be mapped: then SQLite keeps its own allocator
  char* begin_ = nullptr;
  char* end_ = nullptr;
  char* next_ = nullptr;       ///< the first line never handed out
  char* populated_ = nullptr;  ///< the end of the prefaulted chunks
  void* free_list_ = nullptr;  ///< lines given back, each holding the next one's address in its first bytes
  std::mutex mutex_;
};

}  // namespace

Statement::Statement(Statement&& o) noexcept
    : stmt_(std::exchange(o.stmt_, nullptr)), path_(std::move(o.path_)), failure_(std::move(o.failure_)) {}

Statement& Statement::operator=(Statement&& o) noexcept {
  if (this != &o) {
    if (stmt_) sqlite3_finalize(stmt_);
    stmt_ = std::exchange(o.stmt_, nullptr);
    path_ = std::move(o.path_);
    failure_ = std::move(o.failure_);
  }
  return *this;
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

void Statement::bind_int(int param, int64_t v) {
  sqlite3_bind_int64(stmt_, param, v);
}
void Statement::bind_real(int param, double v) {
  sqlite3_bind_double(stmt_, param, v);
}
void Statement::bind_text(int param, std::string_view v) {
  sqlite3_bind_text(stmt_, param, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}
void Statement::bind_static_text(int param, std::string_view v) {
  sqlite3_bind_text(stmt_, param, v.data(), static_cast<int>(v.size()), SQLITE_STATIC);
}
void Statement::bind_null(int param) {
  sqlite3_bind_null(stmt_, param);
}

StepResult Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return StepResult::kRow;
  if (rc == SQLITE_DONE) return StepResult::kDone;
  return StepResult::kError;
}

bool Statement::next() {
  const StepResult r = step();
  if (r == StepResult::kError) failure_ = error().message;
  return r == StepResult::kRow;
}

Status Statement::status() const {
  if (!failure_.empty()) return Error{failure_};
  return Ok{};
}

Status Statement::run() {
  const int rc = sqlite3_step(stmt_);
  std::optional<Error> failed;
  if (rc != SQLITE_DONE) failed = error();
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
  if (failed) return *failed;
  return Ok{};
}

void Statement::reset() {
  sqlite3_reset(stmt_);
}
void Statement::clear_bindings() {
  sqlite3_clear_bindings(stmt_);
}

int Statement::column_count() const {
  return sqlite3_column_count(stmt_);
}
std::string Statement::column_name(int col) const {
  return sqlite3_column_name(stmt_, col);
}

int Statement::column_index(std::string_view name) const {
  for (int i = 0; i < column_count(); ++i) {
    if (column_name(i) == name) return i;
  }
  return -1;
}

ColumnType Statement::type(int col) const {
  switch (sqlite3_column_type(stmt_, col)) {
    case SQLITE_INTEGER:
      return ColumnType::kInteger;
    case SQLITE_FLOAT:
      return ColumnType::kReal;
    case SQLITE_TEXT:
      return ColumnType::kText;
    case SQLITE_BLOB:
      return ColumnType::kBlob;
    default:
      return ColumnType::kNull;
  }
}

int64_t Statement::integer(int col) const {
  return sqlite3_column_int64(stmt_, col);
}
double Statement::real(int col) const {
  return sqlite3_column_double(stmt_, col);
}
std::string Statement::text(int col) const {
  const unsigned char* s = sqlite3_column_text(stmt_, col);
  if (s == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(s), static_cast<size_t>(sqlite3_column_bytes(stmt_, col)));
}

std::string Statement::message() const {
  return sqlite3_errmsg(sqlite3_db_handle(stmt_));
}
Error Statement::error() const {
  return Error{path_ + ": sqlite: " + message()};
}

void Connection::Closer::operator()(sqlite3* db) const {
  sqlite3_close(db);
}

Connection::~Connection() = default;

Result<Connection> Connection::open(const std::string& path, OpenMode mode, Threading threading) {
  int flags = mode == OpenMode::kReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (mode == OpenMode::kReadWriteCreate) flags |= SQLITE_OPEN_CREATE;
  if (threading == Threading::kHandOver) flags |= SQLITE_OPEN_NOMUTEX;
  // SQLite's memory statistics (sqlite3_memory_used, a soft heap limit) are never read: without them its
  // allocator takes no global mutex for each allocation and free. The setting must come before SQLite
  // initialises itself (at the first open); made later, it is refused and changes nothing.
  [[maybe_unused]] static const int memstatus_off = sqlite3_config(SQLITE_CONFIG_MEMSTATUS, 0);
  [[maybe_unused]] static const bool page_lines = PageLines::install();
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  Connection c;
  c.path_ = path;
  c.db_.reset(raw);
  if (rc != SQLITE_OK) return Error{raw != nullptr ? sqlite3_errmsg(raw) : "cannot open"};
  return c;
}

Status Connection::exec(const std::string& sql) {
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) return error("sqlite");
  return Ok{};
}

Result<Statement> Connection::prepare(const std::string& sql) const {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
    sqlite3_finalize(stmt);
    return error("sqlite");
  }
  return Statement(stmt, path_);
}

Result<int64_t> Connection::query_int(const std::string& sql) {
  auto st = prepare(sql);
  if (!st) return st.error();
  const StepResult r = st->step();
  if (r == StepResult::kRow) return st->integer(0);
  if (r == StepResult::kDone) return int64_t{0};
  return error("sqlite");
}

bool Connection::has_table(const std::string& name) const {
  auto q = prepare("SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?");
  if (!q) return false;
  q->bind_text(1, name);
  return q->next();
}

std::vector<std::string> Connection::columns(const std::string& table) const {
  std::vector<std::string> names;
  auto q = prepare("SELECT name FROM pragma_table_info(?) ORDER BY cid");
  if (!q) return names;
  q->bind_text(1, table);
  while (q->next()) names.push_back(q->text(0));
  return names;
}

std::vector<std::string> Connection::tables_with_prefix(const std::string& prefix) const {
  std::vector<std::string> names;
  auto q = prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name");
  if (!q) return names;
  while (q->next()) {
    std::string n = q->text(0);
    if (n.rfind(prefix, 0) == 0) names.push_back(std::move(n));
  }
  return names;
}

void Connection::set_busy_timeout(int ms) {
  sqlite3_busy_timeout(db_.get(), ms);
}

int64_t Connection::last_insert_rowid() const {
  return sqlite3_last_insert_rowid(db_.get());
}

std::string Connection::sqlite_message() const {
  return sqlite3_errmsg(db_.get());
}

std::string Connection::message() const {
  std::string text = sqlite3_errmsg(db_.get());
  if ((sqlite3_extended_errcode(db_.get()) & 0xff) == SQLITE_BUSY) text += busy_note_;
  return text;
}

SqlFailure Connection::last_failure() const {
  switch (sqlite3_errcode(db_.get()) & 0xff) {
    case SQLITE_OK:
    case SQLITE_ROW:
    case SQLITE_DONE:
      return SqlFailure::kNone;
    case SQLITE_BUSY:
      return SqlFailure::kBusy;
    case SQLITE_NOTADB:
      return SqlFailure::kNotADatabase;
    case SQLITE_CORRUPT:
      return SqlFailure::kCorrupt;
    default:
      return SqlFailure::kOther;
  }
}

Error Connection::error(std::string_view what) const {
  return Error{path_ + ": " + std::string(what) + ": " + (db_ ? message() : std::string("no database"))};
}

Result<Transaction> Transaction::begin(Connection& db, Kind kind) {
  if (!db.exec(kind == Kind::kImmediate ? "BEGIN IMMEDIATE" : "BEGIN")) return db.error("cannot begin a transaction");
  return Transaction(db);
}

Transaction::Transaction(Transaction&& o) noexcept : db_(std::exchange(o.db_, nullptr)) {}

Status Transaction::commit(std::string_view what) {
  Connection* db = std::exchange(db_, nullptr);
  if (db == nullptr) return Error{"no transaction"};
  if (!db->exec("COMMIT")) {
    db_ = db;  // still open: rolled back by rollback() or the destructor
    return db->error(what);
  }
  return Ok{};
}

void Transaction::rollback() {
  if (Connection* db = std::exchange(db_, nullptr)) (void)db->exec("ROLLBACK");
}

Result<Savepoint> Savepoint::begin(Connection& db, std::string name) {
  if (Status st = db.exec("SAVEPOINT " + name); !st) return st.error();
  return Savepoint(db, std::move(name));
}

Savepoint::Savepoint(Savepoint&& o) noexcept : db_(std::exchange(o.db_, nullptr)), name_(std::move(o.name_)) {}

Savepoint::~Savepoint() {
  if (db_ == nullptr) return;
  (void)db_->exec("ROLLBACK TO " + name_);
  (void)db_->exec("RELEASE " + name_);
}

Status Savepoint::release() {
  Connection* db = std::exchange(db_, nullptr);
  if (db == nullptr) return Error{"no savepoint"};
  return db->exec("RELEASE " + name_);
}

std::string sqlite_temp_directory() {
  return sqlite3_temp_directory != nullptr ? std::string(sqlite3_temp_directory) : std::string();
}

void set_sqlite_temp_directory(const std::string& dir) {
  sqlite3_free(sqlite3_temp_directory);
  sqlite3_temp_directory = dir.empty() ? nullptr : sqlite3_mprintf("%s", dir.c_str());
}

}  // namespace kickscope::analysis
