// SQLite storage of analysed matches: schema, one transaction per match, replace by SHA-256.
#include "kickscope/analyzer/match_db.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <span>
#include <stdexcept>
#include <thread>

#include <openssl/evp.h>
#include <sqlite3.h>

namespace kickscope::analysis {

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE IF NOT EXISTS matches (
  id INTEGER PRIMARY KEY,
  file_name TEXT NOT NULL,
  sha256 TEXT NOT NULL UNIQUE,
  division TEXT NOT NULL,
  yellow_team TEXT NOT NULL,
  blue_team TEXT NOT NULL,
  yellow_score INTEGER NOT NULL,
  blue_score INTEGER NOT NULL,
  t_start_s REAL NOT NULL,
  duration_s REAL NOT NULL,
  kickscope_version TEXT NOT NULL,
  imported_at TEXT NOT NULL DEFAULT (datetime('now'))
);
CREATE TABLE IF NOT EXISTS kicks (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  kick_idx INTEGER NOT NULL, t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
  team TEXT NOT NULL, robot_id INTEGER, speed_mps REAL NOT NULL, dir_x REAL NOT NULL, dir_y REAL NOT NULL,
  chipped INTEGER NOT NULL, PRIMARY KEY (match_id, kick_idx));
CREATE TABLE IF NOT EXISTS touches (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_start_s REAL NOT NULL, t_end_s REAL NOT NULL, team TEXT NOT NULL, robot_id INTEGER NOT NULL,
  x_m REAL NOT NULL, y_m REAL NOT NULL, controlled INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS possessions (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  possession_idx INTEGER NOT NULL, team TEXT NOT NULL, t_start_s REAL NOT NULL, t_end_s REAL NOT NULL,
  start_x_m REAL NOT NULL, start_y_m REAL NOT NULL, start_cause TEXT NOT NULL, end_cause TEXT NOT NULL,
  reached_attacking_third INTEGER NOT NULL, ended_in_shot INTEGER NOT NULL,
  PRIMARY KEY (match_id, possession_idx));
CREATE TABLE IF NOT EXISTS passes (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  pass_idx INTEGER NOT NULL, kick_idx INTEGER NOT NULL, team TEXT NOT NULL, kicker_id INTEGER NOT NULL,
  outcome TEXT NOT NULL, receiver_team TEXT, receiver_id INTEGER, t_receive_s REAL,
  receive_x_m REAL, receive_y_m REAL, intended_receiver_id INTEGER, PRIMARY KEY (match_id, pass_idx));
CREATE TABLE IF NOT EXISTS offside (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  pass_idx INTEGER NOT NULL, team TEXT NOT NULL, line_x_m REAL NOT NULL, receiver_x_m REAL NOT NULL,
  ball_x_m REAL NOT NULL, receiver_field_x_m REAL NOT NULL, receiver_field_y_m REAL NOT NULL,
  offside INTEGER NOT NULL, PRIMARY KEY (match_id, pass_idx));
CREATE TABLE IF NOT EXISTS shots (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  shot_idx INTEGER NOT NULL, kick_idx INTEGER NOT NULL, team TEXT NOT NULL, robot_id INTEGER,
  t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL, speed_mps REAL NOT NULL, outcome TEXT NOT NULL,
  third TEXT NOT NULL, lane TEXT NOT NULL, near INTEGER NOT NULL, zone TEXT NOT NULL,
  PRIMARY KEY (match_id, shot_idx));
CREATE TABLE IF NOT EXISTS goals (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  goal_idx INTEGER NOT NULL, t_s REAL NOT NULL, team TEXT NOT NULL, kick_idx INTEGER,
  kick_x_m REAL, kick_y_m REAL, revoked INTEGER NOT NULL, PRIMARY KEY (match_id, goal_idx));
CREATE TABLE IF NOT EXISTS attack_starts (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  possession_idx INTEGER NOT NULL, team TEXT NOT NULL, t_s REAL NOT NULL, x_m REAL NOT NULL, y_m REAL NOT NULL,
  cause TEXT NOT NULL, third TEXT NOT NULL, lane TEXT NOT NULL, near INTEGER NOT NULL, zone TEXT NOT NULL,
  PRIMARY KEY (match_id, possession_idx));
CREATE TABLE IF NOT EXISTS offside_samples (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_s REAL NOT NULL, defending_team TEXT NOT NULL, line_x_m REAL NOT NULL);
CREATE TABLE IF NOT EXISTS referee_commands (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_s REAL NOT NULL, command TEXT NOT NULL, team TEXT NOT NULL, stage TEXT NOT NULL,
  ball_x_m REAL, ball_y_m REAL, designated_x_m REAL, designated_y_m REAL);
CREATE TABLE IF NOT EXISTS game_events (
  match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE CASCADE,
  t_s REAL NOT NULL, type TEXT NOT NULL, by_team TEXT NOT NULL, by_bot INTEGER,
  x_m REAL, y_m REAL, kick_x_m REAL, kick_y_m REAL, speed_mps REAL, message TEXT);
CREATE TABLE IF NOT EXISTS tracked_samples (
  match_id INTEGER NOT NULL,
  t_s REAL NOT NULL, object TEXT NOT NULL, robot_id INTEGER, x_m REAL NOT NULL, y_m REAL NOT NULL,
  vx_mps REAL NOT NULL, vy_mps REAL NOT NULL);
CREATE TRIGGER IF NOT EXISTS matches_delete_tracked_samples AFTER DELETE ON matches
BEGIN DELETE FROM tracked_samples WHERE match_id = old.id; END;
CREATE INDEX IF NOT EXISTS touches_match ON touches(match_id, t_start_s);
CREATE INDEX IF NOT EXISTS shots_team_zone ON shots(match_id, team, zone);
CREATE INDEX IF NOT EXISTS goals_team ON goals(match_id, team);
CREATE INDEX IF NOT EXISTS attack_starts_team_zone ON attack_starts(match_id, team, zone);
CREATE INDEX IF NOT EXISTS offside_samples_team ON offside_samples(match_id, defending_team);
CREATE INDEX IF NOT EXISTS referee_commands_match ON referee_commands(match_id, t_s);
CREATE INDEX IF NOT EXISTS game_events_match ON game_events(match_id, type);
CREATE INDEX IF NOT EXISTS tracked_samples_match ON tracked_samples(match_id, t_s);
)sql";

std::string team_text(TeamColor t) {
  return std::string(to_string(t));
}

/// The page cache of a connection, 64 MiB: a 30-minute Division A match's rows (35 MB) fit, so its commit is the
/// only time its pages are written (see MatchDatabase::open); a larger match spills into the file before.
constexpr const char* kCacheSize = "PRAGMA cache_size=-65536";

/// How long a statement waits for another connection's lock: a commit waits for the readers that are reading
/// (new ones wait for it), and an import for another process's import of a match to commit.
constexpr int kBusyTimeoutMs = 60000;

/// SQLite's message for the last error of `db`, and for a lock that did not come free in time what holds it: in
/// rollback-journal mode a commit (or a page spill) waits for every connection that is reading.
std::string error_text(sqlite3* db) {
  std::string text = sqlite3_errmsg(db);
  if ((sqlite3_extended_errcode(db) & 0xff) == SQLITE_BUSY) {
    text +=
        " (another connection holds it: a read transaction left open, e.g. after BEGIN in a sqlite3 shell, or "
        "another import that is committing; kickscope waits up to " +
        std::to_string(kBusyTimeoutMs / 1000) + " s)";
  }
  return text;
}

/// The error of a failed read while `path` is checked, naming what is wrong with the file when SQLite says so.
Error check_error(sqlite3* db, const std::string& path) {
  const int code = sqlite3_errcode(db) & 0xff;
  if (code == SQLITE_NOTADB) return Error{path + ": not a SQLite database (" + sqlite3_errmsg(db) + ")"};
  if (code == SQLITE_CORRUPT) return Error{path + ": the match database is damaged (" + sqlite3_errmsg(db) + ")"};
  return Error{path + ": cannot read the database: " + error_text(db)};
}

/// Runs `sql` and appends the first column of each row, as text, to `out`; false on an error (see check_error).
bool first_column(sqlite3* db, const char* sql, std::vector<std::string>& out) {
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &raw, nullptr) != SQLITE_OK) return false;
  const Statement stmt(raw);
  int rc = 0;
  while ((rc = sqlite3_step(raw)) == SQLITE_ROW) {
    const unsigned char* t = sqlite3_column_text(raw, 0);
    out.emplace_back(t != nullptr ? reinterpret_cast<const char*>(t) : "");
  }
  return rc == SQLITE_DONE;
}

/// Big-endian unsigned integer of `n` bytes at `at`.
uint64_t big_endian(const unsigned char* at, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | at[i];
  return v;
}

/// A file shorter than its header's page count says (https://www.sqlite.org/fileformat.html, "in-header database
/// size", valid when the change counter equals "version-valid-for") was cut short: SQLite itself sees that only
/// when a query reaches a missing page. Called after SQLite has read the file (a hot journal is rolled back by
/// then); a database in WAL mode may keep pages in its -wal file and is not checked here.
Status check_length(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path + "-wal", ec)) return Ok{};
  std::array<unsigned char, 100> header{};
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(header.data()), header.size())) return Ok{};  // SQLite's checks decide
  uint64_t page_size = big_endian(&header[16], 2);
  if (page_size == 1) page_size = 65536;
  const uint64_t pages = big_endian(&header[28], 4);
  if (pages == 0 || big_endian(&header[24], 4) != big_endian(&header[92], 4)) return Ok{};
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec || size >= pages * page_size) return Ok{};
  return Error{path + ": the match database is damaged (cut short: " + std::to_string(size) + " of " +
               std::to_string(pages * page_size) + " bytes)"};
}

/// What an open match database holds before anything is written to it.
struct DbContents {
  bool empty = false;  ///< no tables and version 0: a new database
  int version = 0;     ///< PRAGMA user_version (0: none yet, or written before versions were kept)
};

/// Checks that the file open in `db` is SQLite, not cut short, either empty or kickscope's (a matches table with
/// columns sha256 and kickscope_version) and of a version this code knows; with `quick_check` every page too (PRAGMA
/// quick_check, time linear in the file's size). Only reads.
Result<DbContents> inspect(sqlite3* db, const std::string& path, bool quick_check) {
  std::vector<std::string> tables;
  constexpr const char* kTables =
      R"(SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite\_%' ESCAPE '\')"
      " ORDER BY name";
  // A file cut short is named as such whether or not SQLite could still read its schema.
  const bool read = first_column(db, kTables, tables);
  if (Status st = check_length(path); !st) return st.error();
  if (!read) return check_error(db, path);
  std::vector<std::string> version;
  if (!first_column(db, "PRAGMA user_version", version) || version.empty()) return check_error(db, path);
  if (quick_check) {
    std::vector<std::string> problems;
    if (!first_column(db, "PRAGMA quick_check(1)", problems)) return check_error(db, path);
    if (problems.empty() || problems.front() != "ok") {
      // One line: "*** in database main ***\nPage 50: btreeInitPage() returns error code 11" -> "Page 50: ...".
      std::string what = problems.empty() ? std::string("no answer") : problems.front();
      if (const auto header = what.find("***\n"); what.rfind("*** ", 0) == 0 && header != std::string::npos) {
        what.erase(0, header + 4);
      }
      std::replace(what.begin(), what.end(), '\n', ' ');
      return Error{path + ": the match database is damaged (quick_check: " + what + ")"};
    }
  }
  DbContents out;
  out.version = std::atoi(version.front().c_str());
  // kickscope's: a matches table with its digest and version columns (the other tables are created with it, or by
  // a writer where an earlier kickscope did not have them yet).
  std::vector<std::string> columns;
  if (std::find(tables.begin(), tables.end(), "matches") != tables.end() &&
      !first_column(db, "SELECT name FROM pragma_table_info('matches')", columns)) {
    return check_error(db, path);
  }
  const auto has = [&](const char* name) { return std::find(columns.begin(), columns.end(), name) != columns.end(); };
  if (!has("sha256") || !has("kickscope_version")) {
    if (tables.empty() && out.version == 0) {
      out.empty = true;
      return out;
    }
    std::string names;
    for (size_t i = 0; i < tables.size() && i < 5; ++i) names += (i == 0 ? "" : ", ") + tables[i];
    if (tables.size() > 5) names += ", ...";
    return Error{path + ": not a kickscope match database (" +
                 (tables.empty() ? "no tables, user_version " + version.front() : "its tables: " + names) + ")"};
  }
  if (out.version < 0 || out.version > kSchemaVersion) {
    return Error{path + ": match database schema version " + version.front() +
                 (out.version < 0 ? " is not one this kickscope knows (" : " is newer than this kickscope knows (") +
                 std::to_string(kSchemaVersion) + "); read it with a newer kickscope"};
  }
  return out;
}

/// The matches.sha256 of a row whose digest is still being computed (never committed).
constexpr std::string_view kPendingSha256 = "pending";

/// tracked_samples goes with its match by a trigger (matches_delete_tracked_samples), not by a foreign key, and
/// its rows are inserted OR FAIL. A foreign key costs twice: deleting a match's 414 000 samples (a re-import of a
/// 30-minute match) takes 0.61 s with it against 0.29-0.37 s with the trigger (sqlite3 shell), since SQLite looks
/// up the parent of every deleted child; and a multi-row INSERT that might abort half-way (an immediate foreign
/// key, or NOT NULL with the default ABORT) needs a statement journal, into which SQLite copies every page the
/// statement touches for the first time, spilling into a temporary file (with 16 KiB pages about 750 MB of writes
/// into /var/tmp for a 30-minute match, 45 000 pwrite calls). A failed insert still fails the match, whose
/// transaction is rolled back. A database created before keeps its foreign key, and with it the slower path:
/// the same rows, more time. The trigger also holds for connections that leave foreign keys off (sqlite3's
/// default).
constexpr const char* kInsertTracked = "INSERT OR FAIL INTO tracked_samples VALUES (?,?,?,?,?,?,?,?)";

/// Rows per multi-row INSERT of tracked samples: one statement step per 64 rows costs about half the time of
/// 64 single-row steps (the per-statement VDBE overhead dominates such narrow rows).
constexpr int kTrackedRowsPerInsert = 64;

/// "INSERT OR FAIL INTO tracked_samples VALUES (?,?,?,?,?,?,?,?),... " with `rows` rows.
std::string insert_tracked_sql(int rows) {
  std::string sql = "INSERT OR FAIL INTO tracked_samples VALUES ";
  for (int r = 0; r < rows; ++r) sql += r == 0 ? "(?,?,?,?,?,?,?,?)" : ",(?,?,?,?,?,?,?,?)";
  return sql;
}

/// Binds one sample to the 8 parameters starting at `first` (1-based).
void bind_tracked(sqlite3_stmt* stmt, int first, int64_t match_id, const TrackedSample& t) {
  sqlite3_bind_int64(stmt, first, match_id);
  sqlite3_bind_double(stmt, first + 1, t.t_s);
  if (t.team == TeamColor::kUnknown) {
    sqlite3_bind_text(stmt, first + 2, "ball", 4, SQLITE_STATIC);
    sqlite3_bind_null(stmt, first + 3);
  } else {
    sqlite3_bind_text(stmt, first + 2, t.team == TeamColor::kYellow ? "yellow" : "blue", -1, SQLITE_STATIC);
    sqlite3_bind_int64(stmt, first + 3, t.id);
  }
  sqlite3_bind_double(stmt, first + 4, t.pos_m.x());
  sqlite3_bind_double(stmt, first + 5, t.pos_m.y());
  sqlite3_bind_double(stmt, first + 6, t.vel_mps.x());
  sqlite3_bind_double(stmt, first + 7, t.vel_mps.y());
}

/// Inserts samples, `kTrackedRowsPerInsert` at a time with `multi` (insert_tracked_sql of that many rows; may
/// be null) and the rest with `single` (kInsertTracked); false on the first failing step (see sqlite3_errmsg).
bool insert_tracked(sqlite3_stmt* single, sqlite3_stmt* multi, int64_t match_id,
                    std::span<const TrackedSample> samples) {
  size_t i = 0;
  if (multi != nullptr) {
    for (; i + kTrackedRowsPerInsert <= samples.size(); i += kTrackedRowsPerInsert) {
      sqlite3_reset(multi);
      for (int r = 0; r < kTrackedRowsPerInsert; ++r) bind_tracked(multi, 1 + 8 * r, match_id, samples[i + r]);
      if (sqlite3_step(multi) != SQLITE_DONE) return false;
    }
    sqlite3_reset(multi);
  }
  for (; i < samples.size(); ++i) {
    sqlite3_reset(single);
    bind_tracked(single, 1, match_id, samples[i]);
    if (sqlite3_step(single) != SQLITE_DONE) return false;
  }
  sqlite3_reset(single);
  return true;
}

constexpr const char* kInsertOffside = "INSERT INTO offside_samples VALUES (?,?,?,?)";

/// Inserts offside samples with `stmt` (kInsertOffside); false on the first failing step.
bool insert_offside(sqlite3_stmt* stmt, int64_t match_id, std::span<const OffsideSample> samples) {
  for (const auto& o : samples) {
    sqlite3_reset(stmt);
    sqlite3_bind_int64(stmt, 1, match_id);
    sqlite3_bind_double(stmt, 2, o.t_s);
    const std::string_view team = to_string(o.defending);  // static text
    sqlite3_bind_text(stmt, 3, team.data(), static_cast<int>(team.size()), SQLITE_STATIC);
    sqlite3_bind_double(stmt, 4, o.line_x_m);
    if (sqlite3_step(stmt) != SQLITE_DONE) return false;
  }
  sqlite3_reset(stmt);
  return true;
}

/// Binds values by position and steps a prepared insert; resets it for reuse.
class Inserter {
 public:
  Inserter(sqlite3_stmt* stmt) : stmt_(stmt) {}  // NOLINT(google-explicit-constructor)
  Inserter& i(int64_t v) {
    sqlite3_bind_int64(stmt_, ++n_, v);
    return *this;
  }
  Inserter& d(double v) {
    sqlite3_bind_double(stmt_, ++n_, v);
    return *this;
  }
  Inserter& s(const std::string& v) {
    sqlite3_bind_text(stmt_, ++n_, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Inserter& s(std::string_view v) { return s(std::string(v)); }
  template <class T>
  Inserter& oi(const std::optional<T>& v) {
    if (v) return i(static_cast<int64_t>(*v));
    sqlite3_bind_null(stmt_, ++n_);
    return *this;
  }
  Inserter& od(const std::optional<double>& v) {
    if (v) return d(*v);
    sqlite3_bind_null(stmt_, ++n_);
    return *this;
  }
  Inserter& null() {
    sqlite3_bind_null(stmt_, ++n_);
    return *this;
  }
  /// Steps; returns false on failure (the caller reads sqlite3_errmsg).
  bool run() {
    const int rc = sqlite3_step(stmt_);
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
    n_ = 0;
    return rc == SQLITE_DONE;
  }

 private:
  sqlite3_stmt* stmt_;
  int n_ = 0;
};

}  // namespace

Statement& Statement::operator=(Statement&& o) noexcept {
  if (this != &o) {
    if (stmt_) sqlite3_finalize(stmt_);
    stmt_ = std::exchange(o.stmt_, nullptr);
  }
  return *this;
}

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

void MatchDatabase::Closer::operator()(sqlite3* db) const {
  sqlite3_close(db);
}

MatchDatabase::~MatchDatabase() = default;

/// The background inserter of a MatchWriter's streamed tracked and offside samples. Batches of kBatch samples
/// queue up to kMaxQueued deep (then add() waits), so memory stays bounded however long the match. Its thread
/// takes the connection over from the caller's between the first hand-over and finish() (or destruction): the
/// connection has no mutexes of its own (SQLITE_OPEN_NOMUTEX; they cost a lock pair per bind, step and reset), so the
/// caller must not use it in between (MatchWriter::finish_events joins this thread first).
class TrackedSampleWriter {
 public:
  TrackedSampleWriter(std::string path, sqlite3* db, Statement single, Statement multi, Statement offside,
                      int64_t match_id)
      : path_(std::move(path)),
        db_(db),
        single_(std::move(single)),
        multi_(std::move(multi)),
        offside_(std::move(offside)),
        match_id_(match_id) {
    batch_.tracked.reserve(kBatch);
  }
  TrackedSampleWriter(const TrackedSampleWriter&) = delete;
  TrackedSampleWriter& operator=(const TrackedSampleWriter&) = delete;
  /// Abandons whatever is queued (the transaction is being rolled back) and stops the thread.
  ~TrackedSampleWriter() {
    {
      std::lock_guard lock(mutex_);
      abandon_ = true;
      stop_ = true;
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
  }

  Status add(const TrackedSample& t) {
    batch_.tracked.push_back(t);
    if (batch_.tracked.size() < kBatch) return Ok{};
    return hand_over();
  }
  Status add(const OffsideSample& o) {
    batch_.offside.push_back(o);
    if (batch_.offside.size() < kBatch) return Ok{};
    return hand_over();
  }

  /// Inserts everything added and stops the thread; the first insert error, if any.
  Status finish() {
    if (!batch_.tracked.empty() || !batch_.offside.empty()) {
      if (Status st = hand_over(); !st) return st;
    }
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    if (thread_.joinable()) thread_.join();
    if (error_) return *error_;
    return Ok{};
  }

 private:
  static constexpr size_t kBatch = 4096;
  static constexpr size_t kMaxQueued = 4;

  struct Batch {
    std::vector<TrackedSample> tracked;
    std::vector<OffsideSample> offside;
  };

  Status hand_over() {
    std::unique_lock lock(mutex_);
    if (error_) return *error_;
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
    changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_.has_value(); });
    if (error_) return *error_;
    queue_.push_back(std::move(batch_));
    batch_ = {};
    batch_.tracked.reserve(kBatch);
    lock.unlock();
    changed_.notify_all();
    return Ok{};
  }

  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [&] { return !queue_.empty() || stop_; });
      if (abandon_ || queue_.empty()) return;
      Batch batch = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      changed_.notify_all();
      const bool tracked_ok = insert_tracked(single_.get(), multi_.get(), match_id_, batch.tracked);
      const bool ok = tracked_ok && insert_offside(offside_.get(), match_id_, batch.offside);
      const std::string message = ok ? std::string() : error_text(db_);
      lock.lock();
      if (!ok) {
        error_ = Error{path_ + ": cannot store the match (" + (tracked_ok ? "offside_samples" : "tracked_samples") +
                       "): " + message};
        changed_.notify_all();
        return;
      }
    }
  }

  std::string path_;
  sqlite3* db_;
  Statement single_;
  Statement multi_;
  Statement offside_;
  int64_t match_id_;
  Batch batch_;  ///< filled by the caller's thread only
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;
  std::optional<Error> error_;
  bool stop_ = false;
  bool abandon_ = false;
  std::thread thread_;
};

Error MatchDatabase::sqlite_error(const std::string& what) const {
  return Error{path_ + ": " + what + ": " + (db_ ? error_text(db_.get()) : std::string("no database"))};
}

Result<MatchDatabase> MatchDatabase::open(const std::string& path, DbAccess access) {
  const bool writing = access == DbAccess::kWrite;
  std::error_code ec;
  if (!writing && !std::filesystem::is_regular_file(path, ec)) return Error{path + ": no such database"};
  MatchDatabase db;
  db.path_ = path;
  sqlite3* raw = nullptr;
  // Multi-thread mode: a connection is used by one thread at a time (TrackedSampleWriter hands it over). A reader
  // opens read-write where the file allows it, so that it rolls back the journal of a killed import (a read-only
  // connection refuses such a file), and is query-only below.
  const int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_NOMUTEX | (writing ? SQLITE_OPEN_CREATE : 0);
  int rc = sqlite3_open_v2(path.c_str(), &raw, flags, nullptr);
  if (rc != SQLITE_OK && !writing) {
    sqlite3_close(raw);
    raw = nullptr;
    rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX, nullptr);
  }
  db.db_.reset(raw);
  if (rc != SQLITE_OK) return db.sqlite_error("cannot open the database");
  sqlite3_busy_timeout(raw, kBusyTimeoutMs);
  // Nothing is written before the file is known to be an empty or a kickscope database. A writer reads only the
  // schema and the header (the full check costs time linear in the file's size, on every import; a page that is
  // damaged fails the store that reads it, see damaged()).
  auto contents = inspect(raw, path, /*quick_check=*/!writing);
  if (!contents) return contents.error();
  if (!writing) {
    if (contents->empty) return Error{path + ": not a kickscope match database (an empty database)"};
    for (const char* sql : {kCacheSize, "PRAGMA query_only=1"}) {
      if (sqlite3_exec(raw, sql, nullptr, nullptr, nullptr) != SQLITE_OK) return db.sqlite_error("cannot set up");
    }
    return db;
  }
  // A rollback journal, not WAL: a match's new pages stay in the page cache until its commit writes them once
  // into the database file. WAL wrote them twice (into the log, then a checkpoint copied them) and the
  // checkpoint, its fsync and removing the log were a serial tenth of a long import. Readers still read the
  // committed matches while an import runs; they wait only while a commit writes (or, for a match larger than
  // the cache, from its first spill on). A database that an earlier kickscope left in WAL mode is converted
  // here; while another connection has it open the conversion fails at once (no busy wait yet) and it stays WAL.
  // 16 KiB pages in a new file (an existing one keeps its size): a quarter of the page writes and b-tree
  // page splits of 4 KiB pages for the same rows.
  (void)sqlite3_exec(raw, "PRAGMA page_size=16384", nullptr, nullptr, nullptr);
  (void)sqlite3_exec(raw, "PRAGMA journal_mode=DELETE", nullptr, nullptr, nullptr);
  // The schema of a new database gets its version; a version-0 one (kickscope's tables, written before versions
  // were kept) is the same schema and gets it too.
  const std::string set_version = "PRAGMA user_version=" + std::to_string(kSchemaVersion);
  const char* version_sql = contents->version == kSchemaVersion ? "" : set_version.c_str();
  for (const char* sql : {kCacheSize, "PRAGMA foreign_keys=ON", "BEGIN", kSchema, version_sql, "COMMIT"}) {
    if (sqlite3_exec(raw, sql, nullptr, nullptr, nullptr) != SQLITE_OK) return db.sqlite_error("cannot set up");
  }
  return db;
}

bool MatchDatabase::damaged(const std::string& path) {
  return !open(path, DbAccess::kRead);
}

Status MatchDatabase::exec(const std::string& sql) {
  if (sqlite3_exec(db_.get(), sql.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) return sqlite_error("sqlite");
  return Ok{};
}

Result<Statement> MatchDatabase::prepare(const std::string& sql) {
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_.get(), sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) return sqlite_error("sqlite");
  return Statement(stmt);
}

Result<int64_t> MatchDatabase::query_int(const std::string& sql) {
  auto st = prepare(sql);
  if (!st) return st.error();
  const int rc = sqlite3_step(st->get());
  if (rc == SQLITE_ROW) return static_cast<int64_t>(sqlite3_column_int64(st->get(), 0));
  if (rc == SQLITE_DONE) return int64_t{0};
  return sqlite_error("sqlite");
}

Result<int64_t> MatchDatabase::store(const MatchSource& source, const MatchResult& r) {
  auto writer = begin_match(source);
  if (!writer) return writer.error();
  return writer->finish(r);
}

Result<MatchWriter> MatchDatabase::begin_match(const MatchSource& source) {
  if (sqlite3_exec(db_.get(), "BEGIN IMMEDIATE", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return sqlite_error("cannot begin a transaction");
  }
  auto fail = [&](const char* what) {
    Error e = sqlite_error(std::string("cannot store the match (") + what + ")");
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    return e;
  };
  {
    // Without a digest yet, the row gets a placeholder that MatchWriter::set_sha256 replaces before the commit.
    if (!source.sha256.empty()) {
      auto del = prepare("DELETE FROM matches WHERE sha256 = ?");
      if (!del || !Inserter(del->get()).s(source.sha256).run()) return fail("replace");
    }
    // The row is completed by MatchWriter::finish once the match has been analysed.
    auto m = prepare(
        "INSERT INTO matches (file_name, sha256, division, yellow_team, blue_team, yellow_score, blue_score, "
        "t_start_s, duration_s, kickscope_version) VALUES (?,?,'','','',0,0,0,0,?)");
    const std::string sha256 = source.sha256.empty() ? std::string(kPendingSha256) : source.sha256;
    if (!m || !Inserter(m->get()).s(source.file_name).s(sha256).s(source.kickscope_version).run()) {
      return fail("matches");
    }
  }
  const int64_t id = sqlite3_last_insert_rowid(db_.get());
  auto single = prepare(kInsertTracked);
  auto multi = prepare(insert_tracked_sql(kTrackedRowsPerInsert));
  if (!single || !multi) return fail("tracked_samples");
  auto offside = prepare(kInsertOffside);
  if (!offside) return fail("offside_samples");
  return MatchWriter(this, id,
                     std::make_unique<TrackedSampleWriter>(path_, handle(), std::move(*single), std::move(*multi),
                                                           std::move(*offside), id));
}

MatchWriter::MatchWriter(MatchDatabase* db, int64_t id, std::unique_ptr<TrackedSampleWriter> tracked)
    : db_(db), id_(id), tracked_(std::move(tracked)) {}

MatchWriter::MatchWriter(MatchWriter&& o) noexcept
    : db_(o.db_),
      id_(o.id_),
      tracked_(std::move(o.tracked_)),
      pending_sha256_(std::move(o.pending_sha256_)),
      open_(std::exchange(o.open_, false)) {}

MatchWriter::~MatchWriter() {
  rollback();
}

void MatchWriter::rollback() {
  if (!open_) return;
  open_ = false;
  tracked_.reset();  // stops its thread before the connection is used here again
  sqlite3_exec(db_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

template <class Sample>
Status MatchWriter::add_streamed(const Sample& sample) {
  if (!open_ || !tracked_) return Error{db_->path() + ": cannot store the match (closed)"};
  if (Status st = tracked_->add(sample); !st) {
    rollback();
    return st;
  }
  return Ok{};
}

Status MatchWriter::add_tracked(const TrackedSample& t) {
  return add_streamed(t);
}

Status MatchWriter::add_offside(const OffsideSample& o) {
  return add_streamed(o);
}

Result<int64_t> MatchWriter::finish(const MatchResult& r, const BeforeCommit& before_commit) {
  if (!open_) return Error{db_->path() + ": cannot store the match (closed)"};
  auto res = finish_events(r, before_commit);
  if (!res) {
    rollback();
    return res;
  }
  open_ = false;
  return res;
}

Result<int64_t> MatchWriter::finish_events(const MatchResult& r, const BeforeCommit& before_commit) {
  const int64_t id = id_;
  // The streamed samples first: their thread ends here, before this thread uses the connection again (it is
  // opened without SQLite's mutexes, so two threads must never use it at once).
  if (tracked_) {
    Status streamed = tracked_->finish();
    tracked_.reset();
    if (!streamed) return streamed.error();
  }
  std::vector<Statement> owned;
  auto prep = [&](const char* sql) -> sqlite3_stmt* {
    auto st = db_->prepare(sql);
    if (!st) return nullptr;
    owned.push_back(std::move(*st));
    return owned.back().get();
  };
  auto fail = [&](const char* what) { return db_->sqlite_error(std::string("cannot store the match (") + what + ")"); };
  sqlite3_stmt* m = prep(
      "UPDATE matches SET division = ?, yellow_team = ?, blue_team = ?, yellow_score = ?, blue_score = ?, "
      "t_start_s = ?, duration_s = ? WHERE id = ?");
  if (!m || !Inserter(m)
                 .s(to_string(r.info.field_kind))
                 .s(r.info.yellow_name)
                 .s(r.info.blue_name)
                 .i(r.info.yellow_score)
                 .i(r.info.blue_score)
                 .d(r.info.t_first_s)
                 .d(r.info.duration_s())
                 .i(id)
                 .run()) {
    return fail("matches");
  }
  sqlite3_stmt* st = prep("INSERT INTO kicks VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return fail("kicks");
  for (size_t i = 0; i < r.kicks.size(); ++i) {
    const Kick& k = r.kicks[i];
    if (!Inserter(st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .d(k.t_s)
             .d(k.pos_m.x())
             .d(k.pos_m.y())
             .s(team_text(k.team))
             .oi(k.robot_id)
             .d(k.speed_mps)
             .d(k.dir.x())
             .d(k.dir.y())
             .i(k.chipped)
             .run()) {
      return fail("kicks");
    }
  }
  st = prep("INSERT INTO touches VALUES (?,?,?,?,?,?,?,?)");
  if (!st) return fail("touches");
  for (const auto& t : r.touches) {
    if (!Inserter(st)
             .i(id)
             .d(t.t_start_s)
             .d(t.t_end_s)
             .s(team_text(t.team))
             .i(t.robot_id)
             .d(t.pos_m.x())
             .d(t.pos_m.y())
             .i(t.controlled)
             .run()) {
      return fail("touches");
    }
  }
  st = prep("INSERT INTO possessions VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return fail("possessions");
  for (size_t i = 0; i < r.possessions.size(); ++i) {
    const Possession& p = r.possessions[i];
    if (!Inserter(st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .s(team_text(p.team))
             .d(p.t_start_s)
             .d(p.t_end_s)
             .d(p.start_pos_m.x())
             .d(p.start_pos_m.y())
             .s(to_string(p.cause))
             .s(to_string(p.end))
             .i(p.reached_attacking_third)
             .i(p.ended_in_shot)
             .run()) {
      return fail("possessions");
    }
  }
  st = prep("INSERT INTO passes VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
  sqlite3_stmt* off = prep("INSERT INTO offside VALUES (?,?,?,?,?,?,?,?,?)");
  if (!st || !off) return fail("passes");
  for (size_t i = 0; i < r.passes.size(); ++i) {
    const Pass& p = r.passes[i];
    const bool received = p.receiver_id.has_value();
    Inserter ins(st);
    ins.i(id).i(static_cast<int64_t>(i)).i(static_cast<int64_t>(p.kick)).s(team_text(p.team)).i(p.kicker_id);
    ins.s(to_string(p.outcome));
    if (received) {
      ins.s(team_text(p.receiver_team))
          .oi(p.receiver_id)
          .d(p.t_receive_s)
          .d(p.receive_pos_m.x())
          .d(p.receive_pos_m.y());
    } else {
      ins.null().null().null().null().null();
    }
    ins.oi(p.intended_receiver_id);
    if (!ins.run()) return fail("passes");
    if (p.offside) {
      const OffsideDecision& o = *p.offside;
      if (!Inserter(off)
               .i(id)
               .i(static_cast<int64_t>(i))
               .s(team_text(p.team))
               .d(o.line_x_m)
               .d(o.receiver_x_m)
               .d(o.ball_x_m)
               .d(o.receiver_pos_m.x())
               .d(o.receiver_pos_m.y())
               .i(o.offside)
               .run()) {
        return fail("offside");
      }
    }
  }
  st = prep("INSERT INTO shots VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return fail("shots");
  for (size_t i = 0; i < r.shots.size(); ++i) {
    const Shot& s = r.shots[i];
    if (!Inserter(st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .i(static_cast<int64_t>(s.kick))
             .s(team_text(s.team))
             .oi(s.robot_id)
             .d(s.t_s)
             .d(s.pos_m.x())
             .d(s.pos_m.y())
             .d(s.speed_mps)
             .s(to_string(s.outcome))
             .s(to_string(s.zone.third))
             .s(to_string(s.zone.lane))
             .i(s.zone.near)
             .s(zone_name(s.zone))
             .run()) {
      return fail("shots");
    }
  }
  st = prep("INSERT INTO goals VALUES (?,?,?,?,?,?,?,?)");
  if (!st) return fail("goals");
  for (size_t i = 0; i < r.goals.size(); ++i) {
    const Goal& g = r.goals[i];
    Inserter ins(st);
    ins.i(id).i(static_cast<int64_t>(i)).d(g.t_s).s(team_text(g.team)).oi(g.kick);
    if (g.kick_pos_m) {
      ins.d(g.kick_pos_m->x()).d(g.kick_pos_m->y());
    } else {
      ins.null().null();
    }
    if (!ins.i(g.revoked).run()) return fail("goals");
  }
  st = prep("INSERT INTO attack_starts VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return fail("attack_starts");
  for (const auto& a : r.attack_starts) {
    if (!Inserter(st)
             .i(id)
             .i(static_cast<int64_t>(a.possession))
             .s(team_text(a.team))
             .d(a.t_s)
             .d(a.pos_m.x())
             .d(a.pos_m.y())
             .s(to_string(a.cause))
             .s(to_string(a.zone.third))
             .s(to_string(a.zone.lane))
             .i(a.zone.near)
             .s(zone_name(a.zone))
             .run()) {
      return fail("attack_starts");
    }
  }
  st = prep(kInsertOffside);
  if (!st || !insert_offside(st, id, r.offside_samples)) return fail("offside_samples");
  st = prep("INSERT INTO referee_commands VALUES (?,?,?,?,?,?,?,?,?)");
  if (!st) return fail("referee_commands");
  for (const auto& c : r.commands) {
    Inserter ins(st);
    ins.i(id).d(c.t_s).s(to_string(c.command)).s(team_text(c.team)).s(to_string(c.stage));
    if (c.ball_pos_m) {
      ins.d(c.ball_pos_m->x()).d(c.ball_pos_m->y());
    } else {
      ins.null().null();
    }
    if (c.designated_pos_m) {
      ins.d(c.designated_pos_m->x()).d(c.designated_pos_m->y());
    } else {
      ins.null().null();
    }
    if (!ins.run()) return fail("referee_commands");
  }
  st = prep("INSERT INTO game_events VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return fail("game_events");
  for (const auto& g : r.game_events) {
    const GameEvent& e = g.event;
    Inserter ins(st);
    ins.i(id).d(g.t_s).s(to_string(e.type)).s(team_text(e.by_team)).oi(e.by_bot);
    if (e.location_m) {
      ins.d(e.location_m->x()).d(e.location_m->y());
    } else {
      ins.null().null();
    }
    if (e.kick_location_m) {
      ins.d(e.kick_location_m->x()).d(e.kick_location_m->y());
    } else {
      ins.null().null();
    }
    ins.od(e.speed_mps);
    if (e.message) {
      ins.s(*e.message);
    } else {
      ins.null();
    }
    if (!ins.run()) return fail("game_events");
  }
  if (pending_sha256_) {
    sqlite3_stmt* del = prep("DELETE FROM matches WHERE sha256 = ? AND id != ?");
    if (!del || !Inserter(del).s(*pending_sha256_).i(id).run()) return fail("replace");
    sqlite3_stmt* upd = prep("UPDATE matches SET sha256 = ? WHERE id = ?");
    if (!upd || !Inserter(upd).s(*pending_sha256_).i(id).run()) return fail("matches");
  }
  if (!r.tracked.empty()) {
    sqlite3_stmt* single = prep(kInsertTracked);
    const std::string multi_sql = insert_tracked_sql(kTrackedRowsPerInsert);
    sqlite3_stmt* multi = prep(multi_sql.c_str());
    if (!single || !multi || !insert_tracked(single, multi, id, r.tracked)) return fail("tracked_samples");
  }
  owned.clear();
  if (before_commit) {
    if (Status hook = before_commit(id); !hook) return hook.error();
  }
  if (sqlite3_exec(db_->handle(), "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK) return fail("commit");
  return id;
}

Result<std::vector<MatchRow>> MatchDatabase::matches() {
  auto st = prepare(
      "SELECT id, file_name, sha256, division, yellow_team, blue_team, yellow_score, blue_score, duration_s, "
      "kickscope_version FROM matches ORDER BY id");
  if (!st) return st.error();
  std::vector<MatchRow> rows;
  auto text = [&](int col) {
    const unsigned char* t = sqlite3_column_text(st->get(), col);
    return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
  };
  int rc = 0;
  while ((rc = sqlite3_step(st->get())) == SQLITE_ROW) {
    MatchRow r;
    r.id = sqlite3_column_int64(st->get(), 0);
    r.file_name = text(1);
    r.sha256 = text(2);
    r.division = text(3);
    r.yellow_team = text(4);
    r.blue_team = text(5);
    r.yellow_score = sqlite3_column_int64(st->get(), 6);
    r.blue_score = sqlite3_column_int64(st->get(), 7);
    r.duration_s = sqlite3_column_double(st->get(), 8);
    r.kickscope_version = text(9);
    rows.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) return sqlite_error("sqlite");
  return rows;
}

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_ || EVP_DigestInit_ex(static_cast<EVP_MD_CTX*>(ctx_.get()), EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("OpenSSL SHA-256 failed");
}

void Sha256::Free::operator()(void* ctx) const {
  EVP_MD_CTX_free(static_cast<EVP_MD_CTX*>(ctx));
}

void Sha256::update(std::span<const uint8_t> bytes) {
  EVP_DigestUpdate(static_cast<EVP_MD_CTX*>(ctx_.get()), bytes.data(), bytes.size());
  size_ += bytes.size();
}

std::string Sha256::hex() {
  std::array<unsigned char, EVP_MAX_MD_SIZE> md{};
  unsigned int len = 0;
  EVP_DigestFinal_ex(static_cast<EVP_MD_CTX*>(ctx_.get()), md.data(), &len);
  std::string hex;
  char two[3];
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(two, sizeof two, "%02x", md[i]);
    hex += two;
  }
  return hex;
}

Result<std::string> sha256_file(const std::string& path) {
  Sha256 digest;
  return sha256_file_rest(path, digest);
}

Result<std::string> sha256_file_rest(const std::string& path, Sha256& digest) {
  // Plain read(2) into a large buffer, with the kernel told the file is read once from start to end.
  struct Fd {
    int fd;
    ~Fd() {
      if (fd >= 0) ::close(fd);
    }
  } const file{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  const int fd = file.fd;
  if (fd < 0) return Error{path + ": cannot open the file"};
  if (digest.size() > 0 && ::lseek(fd, static_cast<off_t>(digest.size()), SEEK_SET) < 0) {
    return Error{path + ": seek failed: " + std::strerror(errno)};
  }
  ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  std::vector<uint8_t> buf(size_t{1} << 22);
  for (;;) {
    const ssize_t n = ::read(fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Error{path + ": read error: " + std::strerror(errno)};
    if (n == 0) break;
    digest.update(std::span<const uint8_t>(buf.data(), static_cast<size_t>(n)));
  }
  return digest.hex();
}

}  // namespace kickscope::analysis
