// SQLite storage of analysed matches: one transaction per match, replace by SHA-256 (tables: schema.h).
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
#include <new>
#include <span>
#include <stdexcept>
#include <thread>
#include <type_traits>

#include <openssl/evp.h>

#include "kickscope/platform/huge_pages.h"
#include "kickscope/platform/trace.h"

namespace kickscope::analysis {

namespace {

/// The page cache of a connection, 64 MiB: a 30-minute Division A match's rows (35 MB) fit, so its commit is the
/// only time its pages are written (see MatchDatabase::open); a larger match spills into the file before.
constexpr const char* kCacheSize = "PRAGMA cache_size=-65536";

/// How long a statement waits for another connection's lock: a commit waits for the readers that are reading
/// (new ones wait for it), and an import for another process's import of a match to commit.
constexpr int kBusyTimeoutMs = 60000;

/// What may hold a lock that did not come free in time (Connection::set_busy_note): in rollback-journal mode a
/// commit (or a page spill) waits for every connection that is reading.
std::string busy_note() {
  return " (another connection holds it: a read transaction left open, e.g. after BEGIN in a sqlite3 shell, or "
         "another import that is committing; kickscope waits up to " +
         std::to_string(kBusyTimeoutMs / 1000) + " s)";
}

/// The error of a failed read while `path` is checked, naming what is wrong with the file when SQLite says so.
Error check_error(const Connection& db, const std::string& path) {
  const SqlFailure failure = db.last_failure();
  if (failure == SqlFailure::kNotADatabase)
    return Error{path + ": not a SQLite database (" + db.sqlite_message() + ")"};
  if (failure == SqlFailure::kCorrupt) {
    return Error{path + ": the match database is damaged (" + db.sqlite_message() + ")"};
  }
  return Error{path + ": cannot read the database: " + db.message()};
}

/// Runs `sql` and appends the first column of each row, as text, to `out`; false on an error (see check_error).
bool first_column(Connection& db, const char* sql, std::vector<std::string>& out) {
  auto stmt = db.prepare(sql);
  if (!stmt) return false;
  while (stmt->next()) out.push_back(stmt->text(0));
  return stmt->status().ok();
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
Result<DbContents> inspect(Connection& db, const std::string& path, bool quick_check) {
  // One read transaction: the schema and the version are read from the same state of the file (read one after the
  // other in autocommit, another import's commit in between showed "no tables, user_version 1").
  auto snapshot = Transaction::begin(db);
  if (!snapshot) return snapshot.error();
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
/// Every row takes the match id from parameter 1, bound once per batch (bindings outlive a reset), and its own
/// seven values from the parameters after it.
constexpr const char* kInsertTracked = "INSERT OR FAIL INTO tracked_samples VALUES (?1,?,?,?,?,?,?,?)";

/// Rows per multi-row INSERT of tracked samples: one statement step per 64 rows costs about half the time of
/// 64 single-row steps (the per-statement VDBE overhead dominates such narrow rows).
constexpr int kTrackedRowsPerInsert = 64;

/// "INSERT OR FAIL INTO tracked_samples VALUES (?1,?,?,?,?,?,?,?),(?1,?,...),... " with `rows` rows (see
/// kInsertTracked): row r's own values are parameters 2 + 7 r to 8 + 7 r.
std::string insert_tracked_sql(int rows) {
  std::string sql = "INSERT OR FAIL INTO tracked_samples VALUES ";
  for (int r = 0; r < rows; ++r) sql += r == 0 ? "(?1,?,?,?,?,?,?,?)" : ",(?1,?,?,?,?,?,?,?)";
  return sql;
}

/// Parameters of one sample's own values in a row (the match id is parameter 1 of every row).
constexpr int kTrackedParams = 7;

/// Binds one sample's own values to the 7 parameters starting at `first` (1-based).
void bind_tracked(Statement& stmt, int first, const TrackedSample& t) {
  stmt.bind_real(first, t.t_s);
  if (t.team == TeamColor::kUnknown) {
    stmt.bind_static_text(first + 1, "ball");
    stmt.bind_null(first + 2);
  } else {
    stmt.bind_static_text(first + 1, to_string(t.team));
    stmt.bind_int(first + 2, t.id);
  }
  stmt.bind_real(first + 3, t.pos_m.x());
  stmt.bind_real(first + 4, t.pos_m.y());
  stmt.bind_real(first + 5, t.vel_mps.x());
  stmt.bind_real(first + 6, t.vel_mps.y());
}

/// Inserts samples, `kTrackedRowsPerInsert` at a time with `multi` (insert_tracked_sql of that many rows; may
/// be empty) and the rest with `single` (kInsertTracked); false on the first failing step (see
/// Connection::message).
bool insert_tracked(Statement& single, Statement& multi, int64_t match_id, std::span<const TrackedSample> samples) {
  size_t i = 0;
  if (multi) {
    multi.bind_int(1, match_id);
    for (; i + kTrackedRowsPerInsert <= samples.size(); i += kTrackedRowsPerInsert) {
      multi.reset();
      for (int r = 0; r < kTrackedRowsPerInsert; ++r) bind_tracked(multi, 2 + kTrackedParams * r, samples[i + r]);
      if (multi.step() != StepResult::kDone) return false;
    }
    multi.reset();
  }
  single.bind_int(1, match_id);
  for (; i < samples.size(); ++i) {
    single.reset();
    bind_tracked(single, 2, samples[i]);
    if (single.step() != StepResult::kDone) return false;
  }
  single.reset();
  return true;
}

constexpr const char* kInsertOffside = "INSERT INTO offside_samples VALUES (?,?,?,?)";

/// Inserts offside samples with `stmt` (kInsertOffside); false on the first failing step.
bool insert_offside(Statement& stmt, int64_t match_id, std::span<const OffsideSample> samples) {
  for (const auto& o : samples) {
    stmt.reset();
    stmt.bind_int(1, match_id);
    stmt.bind_real(2, o.t_s);
    stmt.bind_static_text(3, to_string(o.defending));  // static text
    stmt.bind_real(4, o.line_x_m);
    if (stmt.step() != StepResult::kDone) return false;
  }
  stmt.reset();
  return true;
}

/// Binds values by position and steps a prepared insert; resets it for reuse.
class Inserter {
 public:
  Inserter(Statement& stmt) : stmt_(stmt) {}  // NOLINT(google-explicit-constructor)
  Inserter& i(int64_t v) {
    stmt_.bind_int(++n_, v);
    return *this;
  }
  Inserter& d(double v) {
    stmt_.bind_real(++n_, v);
    return *this;
  }
  Inserter& s(std::string_view v) {
    stmt_.bind_text(++n_, v);
    return *this;
  }
  template <class T>
  Inserter& oi(const std::optional<T>& v) {
    if (v) return i(static_cast<int64_t>(*v));
    return null();
  }
  Inserter& od(const std::optional<double>& v) {
    if (v) return d(*v);
    return null();
  }
  /// An optional position as two columns, or two NULLs.
  Inserter& pos(const std::optional<Vec2>& v) {
    if (v) return d(v->x()).d(v->y());
    return null().null();
  }
  Inserter& null() {
    stmt_.bind_null(++n_);
    return *this;
  }
  /// Steps; returns false on failure (the caller reads Connection::message).
  bool run() {
    n_ = 0;
    return stmt_.run().ok();
  }

 private:
  Statement& stmt_;
  int n_ = 0;
};

}  // namespace

/// The background inserter of a MatchWriter's streamed tracked and offside samples. Batches of kBatch samples
/// queue up to kMaxQueued deep (then add() waits), so memory stays bounded however long the match. Its thread
/// takes the connection over from the caller's between the first hand-over and finish() (or destruction): the
/// connection has no mutexes of its own (SQLITE_OPEN_NOMUTEX; they cost a lock pair per bind, step and reset), so the
/// caller must not use it in between (MatchWriter::finish_events joins this thread first).
class TrackedSampleWriter {
 public:
  TrackedSampleWriter(Connection& db, Statement single, Statement multi, Statement offside, int64_t match_id)
      : db_(db),
        single_(std::move(single)),
        multi_(std::move(multi)),
        offside_(std::move(offside)),
        match_id_(match_id),
        memory_(kSlots * kBatch * (sizeof(TrackedSample) + sizeof(OffsideSample))) {
    if (memory_.empty()) throw std::bad_alloc();
    auto* tracked = reinterpret_cast<TrackedSample*>(memory_.data());
    auto* offside_rows = reinterpret_cast<OffsideSample*>(memory_.data() + kSlots * kBatch * sizeof(TrackedSample));
    std::uninitialized_default_construct_n(tracked, kSlots * kBatch);
    std::uninitialized_default_construct_n(offside_rows, kSlots * kBatch);
    for (size_t i = 0; i < kSlots; ++i) {
      spare_.push_back(
          Batch{std::span(tracked + i * kBatch, kBatch), 0, std::span(offside_rows + i * kBatch, kBatch), 0});
    }
    batch_ = spare_.back();
    spare_.pop_back();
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
    // A batch left full by a failed hand-over is handed over again (its error returned), never written past.
    if (batch_.tracked_used == kBatch) {
      if (Status st = hand_over(); !st) return st;
    }
    batch_.tracked[batch_.tracked_used++] = t;
    if (batch_.tracked_used < kBatch) return Ok{};
    return hand_over();
  }
  Status add(const OffsideSample& o) {
    if (batch_.offside_used == kBatch) {
      if (Status st = hand_over(); !st) return st;
    }
    batch_.offside[batch_.offside_used++] = o;
    if (batch_.offside_used < kBatch) return Ok{};
    return hand_over();
  }

  /// Inserts everything added and stops the thread; the first insert error, if any.
  Status finish() {
    if (batch_.tracked_used > 0 || batch_.offside_used > 0) {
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
  /// Batches that exist: queued, being inserted and being filled.
  static constexpr size_t kSlots = kMaxQueued + 2;
  static_assert(std::is_trivially_destructible_v<TrackedSample> && std::is_trivially_destructible_v<OffsideSample>);

  /// Samples in fixed slots of memory_: a batch's first kBatch-sample fill (about 200 KB) faulted in 50 page by
  /// page from the heap; in huge pages all six batches' 1.7 MB take one fault.
  struct Batch {
    std::span<TrackedSample> tracked;
    size_t tracked_used = 0;
    std::span<OffsideSample> offside;
    size_t offside_used = 0;
  };

  Status hand_over() {
    std::unique_lock lock(mutex_);
    if (error_) return *error_;
    if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
    changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_.has_value(); });
    if (error_) return *error_;
    queue_.push_back(batch_);
    // Never empty here: at most kMaxQueued batches are queued and one is being inserted.
    batch_ = spare_.back();
    spare_.pop_back();
    lock.unlock();
    changed_.notify_all();
    return Ok{};
  }

  void run() {
    std::unique_lock lock(mutex_);
    for (;;) {
      changed_.wait(lock, [&] { return !queue_.empty() || stop_; });
      if (abandon_ || queue_.empty()) return;
      Batch batch = queue_.front();
      queue_.pop_front();
      lock.unlock();
      changed_.notify_all();
      const bool tracked_ok = insert_tracked(single_, multi_, match_id_, batch.tracked.first(batch.tracked_used));
      const bool ok = tracked_ok && insert_offside(offside_, match_id_, batch.offside.first(batch.offside_used));
      const std::string message = ok ? std::string() : db_.message();
      batch.tracked_used = 0;
      batch.offside_used = 0;
      lock.lock();
      spare_.push_back(batch);
      if (!ok) {
        error_ = Error{db_.path() + ": cannot store the match (" +
                       (tracked_ok ? "offside_samples" : "tracked_samples") + "): " + message};
        changed_.notify_all();
        return;
      }
    }
  }

  Connection& db_;
  Statement single_;
  Statement multi_;
  Statement offside_;
  int64_t match_id_;
  HugePages memory_;  ///< the samples of all kSlots batches
  Batch batch_;       ///< filled by the caller's thread only
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;
  std::vector<Batch> spare_;  ///< inserted batches, emptied, for reuse
  std::optional<Error> error_;
  bool stop_ = false;
  bool abandon_ = false;
  std::thread thread_;
};

Result<MatchDatabase> MatchDatabase::open(const std::string& path, DbAccess access) {
  const bool writing = access == DbAccess::kWrite;
  std::error_code ec;
  if (!writing && !std::filesystem::is_regular_file(path, ec)) return Error{path + ": no such database"};
  // Multi-thread mode: a connection is used by one thread at a time (TrackedSampleWriter hands it over). A reader
  // opens read-write where the file allows it, so that it rolls back the journal of a killed import (a read-only
  // connection refuses such a file), and is query-only below.
  auto opened =
      Connection::open(path, writing ? OpenMode::kReadWriteCreate : OpenMode::kReadWrite, Threading::kHandOver);
  if (!opened && !writing) opened = Connection::open(path, OpenMode::kReadOnly, Threading::kHandOver);
  if (!opened) return Error{path + ": cannot open the database: " + opened.error().message};
  MatchDatabase db(std::move(*opened));
  Connection& c = db.db_;
  c.set_busy_timeout(kBusyTimeoutMs);
  c.set_busy_note(busy_note());
  // Nothing is written before the file is known to be an empty or a kickscope database. A writer reads only the
  // schema and the header (the full check costs time linear in the file's size, on every import; a page that is
  // damaged fails the store that reads it, see damaged()).
  auto contents = inspect(c, path, /*quick_check=*/!writing);
  if (!contents) return contents.error();
  if (!writing) {
    if (contents->empty) return Error{path + ": not a kickscope match database (an empty database)"};
    for (const char* sql : {kCacheSize, "PRAGMA query_only=1"}) {
      if (!c.exec(sql)) return c.error("cannot set up");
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
  (void)c.exec("PRAGMA page_size=16384");
  (void)c.exec("PRAGMA journal_mode=DELETE");
  // The schema of a new database gets its version; a version-0 one (kickscope's tables, written before versions
  // were kept) is the same schema and gets it too.
  const std::string set_version = "PRAGMA user_version=" + std::to_string(kSchemaVersion);
  const std::string version_sql = contents->version == kSchemaVersion ? "" : set_version;
  // BEGIN IMMEDIATE: the write lock is taken first. A deferred BEGIN would read (a shared lock) and then ask for
  // the write lock while another import, holding it, waits for the shared lock to commit: SQLite then fails one of
  // them at once with "database is locked" instead of letting it wait (two imports creating one database).
  // A new (empty) file gets its schema without fsyncs: its four (journal, directory, journal header, database)
  // were 10-20 ms of a 0.3 s import, all waiting. Should the system crash before the first match's commit syncs
  // the file, the file may be damaged where it would have been empty: it held nothing, and nothing is lost. Every
  // later transaction syncs as before (SQLite's setting, FULL in Debian's build), and the first commit syncs the
  // schema's pages too.
  std::string sync_off, sync_back;
  if (contents->empty) {
    auto synchronous = c.query_int("PRAGMA synchronous");
    if (!synchronous) return c.error("cannot set up");
    sync_off = "PRAGMA synchronous=OFF";
    sync_back = "PRAGMA synchronous=" + std::to_string(*synchronous);
  }
  for (const std::string& sql :
       {std::string(kCacheSize), std::string("PRAGMA foreign_keys=ON"), sync_off, std::string("BEGIN IMMEDIATE"),
        std::string(match_tables_sql()), version_sql, std::string("COMMIT"), sync_back}) {
    if (!c.exec(sql)) return c.error("cannot set up");
  }
  return db;
}

bool MatchDatabase::damaged(const std::string& path) {
  return !open(path, DbAccess::kRead);
}

Status MatchDatabase::exec(const std::string& sql) {
  return db_.exec(sql);
}

Result<Statement> MatchDatabase::prepare(const std::string& sql) {
  return db_.prepare(sql);
}

Result<int64_t> MatchDatabase::query_int(const std::string& sql) {
  return db_.query_int(sql);
}

Result<int64_t> MatchDatabase::store(const MatchSource& source, const MatchResult& r) {
  auto writer = begin_match(source);
  if (!writer) return writer.error();
  return writer->finish(r);
}

Result<MatchWriter> MatchDatabase::begin_match(const MatchSource& source) {
  auto transaction = Transaction::begin(db_, Transaction::Kind::kImmediate);
  if (!transaction) return transaction.error();
  // An error is read before the rollback (the destructor of `transaction`) can replace it.
  auto fail = [&](const char* what) { return db_.error(std::string("cannot store the match (") + what + ")"); };
  {
    // Without a digest yet, the row gets a placeholder that MatchWriter::set_sha256 replaces before the commit.
    if (!source.sha256.empty()) {
      auto del = prepare("DELETE FROM matches WHERE sha256 = ?");
      if (!del || !Inserter(*del).s(source.sha256).run()) return fail("replace");
    }
    // The row is completed by MatchWriter::finish once the match has been analysed.
    auto m = prepare(
        "INSERT INTO matches (file_name, sha256, division, yellow_team, blue_team, yellow_score, blue_score, "
        "t_start_s, duration_s, kickscope_version) VALUES (?,?,'','','',0,0,0,0,?)");
    const std::string sha256 = source.sha256.empty() ? std::string(kPendingSha256) : source.sha256;
    if (!m || !Inserter(*m).s(source.file_name).s(sha256).s(source.kickscope_version).run()) {
      return fail("matches");
    }
  }
  const int64_t id = db_.last_insert_rowid();
  auto single = prepare(kInsertTracked);
  auto multi = prepare(insert_tracked_sql(kTrackedRowsPerInsert));
  if (!single || !multi) return fail("tracked_samples");
  auto offside = prepare(kInsertOffside);
  if (!offside) return fail("offside_samples");
  return MatchWriter(
      this, std::move(*transaction), id,
      std::make_unique<TrackedSampleWriter>(db_, std::move(*single), std::move(*multi), std::move(*offside), id));
}

MatchWriter::MatchWriter(MatchDatabase* db, Transaction transaction, int64_t id,
                         std::unique_ptr<TrackedSampleWriter> tracked)
    : db_(db), transaction_(std::move(transaction)), id_(id), tracked_(std::move(tracked)) {}

MatchWriter::MatchWriter(MatchWriter&& o) noexcept
    : db_(o.db_),
      transaction_(std::move(o.transaction_)),
      id_(o.id_),
      tracked_(std::move(o.tracked_)),
      pending_sha256_(std::move(o.pending_sha256_)) {}

MatchWriter::~MatchWriter() {
  rollback();
}

void MatchWriter::rollback() {
  if (!transaction_.active()) return;
  tracked_.reset();  // stops its thread before the connection is used here again
  transaction_.rollback();
}

template <class Sample>
Status MatchWriter::add_streamed(const Sample& sample) {
  if (!transaction_.active() || !tracked_) return Error{db_->path() + ": cannot store the match (closed)"};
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
  if (!transaction_.active()) return Error{db_->path() + ": cannot store the match (closed)"};
  auto res = finish_events(r, before_commit);
  if (!res) rollback();
  return res;
}

namespace {

/// The error of a failed store of `table` ("path: cannot store the match (table): message").
Error store_error(const Connection& db, const char* table) {
  return db.error(std::string("cannot store the match (") + table + ")");
}

Status store_match_row(Connection& db, int64_t id, const MatchInfo& info) {
  auto st = db.prepare(
      "UPDATE matches SET division = ?, yellow_team = ?, blue_team = ?, yellow_score = ?, blue_score = ?, "
      "t_start_s = ?, duration_s = ? WHERE id = ?");
  if (!st || !Inserter(*st)
                  .s(to_string(info.field_kind))
                  .s(info.yellow_name)
                  .s(info.blue_name)
                  .i(info.yellow_score)
                  .i(info.blue_score)
                  .d(info.t_first_s)
                  .d(info.duration_s())
                  .i(id)
                  .run()) {
    return store_error(db, "matches");
  }
  return Ok{};
}

Status store_kicks(Connection& db, int64_t id, const std::vector<Kick>& kicks) {
  auto st = db.prepare("INSERT INTO kicks VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "kicks");
  for (size_t i = 0; i < kicks.size(); ++i) {
    const Kick& k = kicks[i];
    if (!Inserter(*st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .d(k.t_s)
             .d(k.pos_m.x())
             .d(k.pos_m.y())
             .s(to_string(k.team))
             .oi(k.robot_id)
             .d(k.speed_mps)
             .d(k.dir.x())
             .d(k.dir.y())
             .i(k.chipped)
             .run()) {
      return store_error(db, "kicks");
    }
  }
  return Ok{};
}

Status store_touches(Connection& db, int64_t id, const std::vector<Touch>& touches) {
  auto st = db.prepare("INSERT INTO touches VALUES (?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "touches");
  for (const auto& t : touches) {
    if (!Inserter(*st)
             .i(id)
             .d(t.t_start_s)
             .d(t.t_end_s)
             .s(to_string(t.team))
             .i(t.robot_id)
             .d(t.pos_m.x())
             .d(t.pos_m.y())
             .i(t.controlled)
             .run()) {
      return store_error(db, "touches");
    }
  }
  return Ok{};
}

Status store_possessions(Connection& db, int64_t id, const std::vector<Possession>& possessions) {
  auto st = db.prepare("INSERT INTO possessions VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "possessions");
  for (size_t i = 0; i < possessions.size(); ++i) {
    const Possession& p = possessions[i];
    if (!Inserter(*st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .s(to_string(p.team))
             .d(p.t_start_s)
             .d(p.t_end_s)
             .d(p.start_pos_m.x())
             .d(p.start_pos_m.y())
             .s(to_string(p.cause))
             .s(to_string(p.end))
             .i(p.reached_attacking_third)
             .i(p.ended_in_shot)
             .run()) {
      return store_error(db, "possessions");
    }
  }
  return Ok{};
}

/// Passes, and the offside decision of each pass that has one (table offside, keyed by the pass).
Status store_passes(Connection& db, int64_t id, const std::vector<Pass>& passes) {
  auto st = db.prepare("INSERT INTO passes VALUES (?,?,?,?,?,?,?,?,?,?,?,?)");
  auto off = db.prepare("INSERT INTO offside VALUES (?,?,?,?,?,?,?,?,?)");
  if (!st || !off) return store_error(db, "passes");
  for (size_t i = 0; i < passes.size(); ++i) {
    const Pass& p = passes[i];
    Inserter ins(*st);
    ins.i(id).i(static_cast<int64_t>(i)).i(static_cast<int64_t>(p.kick)).s(to_string(p.team)).i(p.kicker_id);
    ins.s(to_string(p.outcome));
    if (p.receiver_id.has_value()) {
      ins.s(to_string(p.receiver_team))
          .oi(p.receiver_id)
          .d(p.t_receive_s)
          .d(p.receive_pos_m.x())
          .d(p.receive_pos_m.y());
    } else {
      ins.null().null().null().null().null();
    }
    ins.oi(p.intended_receiver_id);
    if (!ins.run()) return store_error(db, "passes");
    if (p.offside) {
      const OffsideDecision& o = *p.offside;
      if (!Inserter(*off)
               .i(id)
               .i(static_cast<int64_t>(i))
               .s(to_string(p.team))
               .d(o.line_x_m)
               .d(o.receiver_x_m)
               .d(o.ball_x_m)
               .d(o.receiver_pos_m.x())
               .d(o.receiver_pos_m.y())
               .i(o.offside)
               .run()) {
        return store_error(db, "offside");
      }
    }
  }
  return Ok{};
}

Status store_shots(Connection& db, int64_t id, const std::vector<Shot>& shots) {
  auto st = db.prepare("INSERT INTO shots VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "shots");
  for (size_t i = 0; i < shots.size(); ++i) {
    const Shot& s = shots[i];
    if (!Inserter(*st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .i(static_cast<int64_t>(s.kick))
             .s(to_string(s.team))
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
      return store_error(db, "shots");
    }
  }
  return Ok{};
}

Status store_goals(Connection& db, int64_t id, const std::vector<Goal>& goals) {
  auto st = db.prepare("INSERT INTO goals VALUES (?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "goals");
  for (size_t i = 0; i < goals.size(); ++i) {
    const Goal& g = goals[i];
    if (!Inserter(*st)
             .i(id)
             .i(static_cast<int64_t>(i))
             .d(g.t_s)
             .s(to_string(g.team))
             .oi(g.kick)
             .pos(g.kick_pos_m)
             .i(g.revoked)
             .run()) {
      return store_error(db, "goals");
    }
  }
  return Ok{};
}

Status store_attack_starts(Connection& db, int64_t id, const std::vector<AttackStart>& attack_starts) {
  auto st = db.prepare("INSERT INTO attack_starts VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "attack_starts");
  for (const auto& a : attack_starts) {
    if (!Inserter(*st)
             .i(id)
             .i(static_cast<int64_t>(a.possession))
             .s(to_string(a.team))
             .d(a.t_s)
             .d(a.pos_m.x())
             .d(a.pos_m.y())
             .s(to_string(a.cause))
             .s(to_string(a.zone.third))
             .s(to_string(a.zone.lane))
             .i(a.zone.near)
             .s(zone_name(a.zone))
             .run()) {
      return store_error(db, "attack_starts");
    }
  }
  return Ok{};
}

Status store_offside_samples(Connection& db, int64_t id, std::span<const OffsideSample> samples) {
  auto st = db.prepare(kInsertOffside);
  if (!st || !insert_offside(*st, id, samples)) return store_error(db, "offside_samples");
  return Ok{};
}

Status store_referee_commands(Connection& db, int64_t id, const std::vector<RefereeCommandEvent>& commands) {
  auto st = db.prepare("INSERT INTO referee_commands VALUES (?,?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "referee_commands");
  for (const auto& c : commands) {
    if (!Inserter(*st)
             .i(id)
             .d(c.t_s)
             .s(to_string(c.command))
             .s(to_string(c.team))
             .s(to_string(c.stage))
             .pos(c.ball_pos_m)
             .pos(c.designated_pos_m)
             .run()) {
      return store_error(db, "referee_commands");
    }
  }
  return Ok{};
}

Status store_game_events(Connection& db, int64_t id, const std::vector<GameEventRecord>& game_events) {
  auto st = db.prepare("INSERT INTO game_events VALUES (?,?,?,?,?,?,?,?,?,?,?)");
  if (!st) return store_error(db, "game_events");
  for (const auto& g : game_events) {
    const GameEvent& e = g.event;
    Inserter ins(*st);
    ins.i(id).d(g.t_s).s(to_string(e.type)).s(to_string(e.by_team)).oi(e.by_bot);
    ins.pos(e.location_m).pos(e.kick_location_m).od(e.speed_mps);
    if (e.message) {
      ins.s(*e.message);
    } else {
      ins.null();
    }
    if (!ins.run()) return store_error(db, "game_events");
  }
  return Ok{};
}

/// Tracked samples of a result that holds them (instead of streaming them through add_tracked).
Status store_tracked(Connection& db, int64_t id, std::span<const TrackedSample> tracked) {
  auto single = db.prepare(kInsertTracked);
  auto multi = db.prepare(insert_tracked_sql(kTrackedRowsPerInsert));
  if (!single || !multi || !insert_tracked(*single, *multi, id, tracked)) return store_error(db, "tracked_samples");
  return Ok{};
}

}  // namespace

Status MatchWriter::store_pending_sha256() {
  Connection& db = db_->db_;
  auto del = db.prepare("DELETE FROM matches WHERE sha256 = ? AND id != ?");
  if (!del || !Inserter(*del).s(*pending_sha256_).i(id_).run()) return store_error(db, "replace");
  auto upd = db.prepare("UPDATE matches SET sha256 = ? WHERE id = ?");
  if (!upd || !Inserter(*upd).s(*pending_sha256_).i(id_).run()) return store_error(db, "matches");
  return Ok{};
}

Result<int64_t> MatchWriter::finish_events(const MatchResult& r, const BeforeCommit& before_commit) {
  const int64_t id = id_;
  // The streamed samples first: their thread ends here, before this thread uses the connection again (it is
  // opened without SQLite's mutexes, so two threads must never use it at once).
  if (tracked_) {
    Status streamed = tracked_->finish();
    tracked_.reset();
    if (!streamed) return streamed.error();
    trace("samples stored");
  }
  Connection& db = db_->db_;
  // One table after the other, in this order; the first failure ends the match.
  const std::function<Status()> tables[] = {
      [&] { return store_match_row(db, id, r.info); },
      [&] { return store_kicks(db, id, r.kicks); },
      [&] { return store_touches(db, id, r.touches); },
      [&] { return store_possessions(db, id, r.possessions); },
      [&] { return store_passes(db, id, r.passes); },
      [&] { return store_shots(db, id, r.shots); },
      [&] { return store_goals(db, id, r.goals); },
      [&] { return store_attack_starts(db, id, r.attack_starts); },
      [&] { return store_offside_samples(db, id, r.offside_samples); },
      [&] { return store_referee_commands(db, id, r.commands); },
      [&] { return store_game_events(db, id, r.game_events); },
      [&]() -> Status { return pending_sha256_ ? store_pending_sha256() : Status(Ok{}); },
      [&]() -> Status { return r.tracked.empty() ? Status(Ok{}) : store_tracked(db, id, r.tracked); },
  };
  for (const auto& table : tables) {
    if (Status st = table(); !st) return st.error();
  }
  trace("events stored");
  if (before_commit) {
    if (Status hook = before_commit(id); !hook) return hook.error();
  }
  if (Status st = transaction_.commit("cannot store the match (commit)"); !st) return st.error();
  return id;
}

Result<std::vector<MatchRow>> MatchDatabase::matches() {
  auto st = prepare(
      "SELECT id, file_name, sha256, division, yellow_team, blue_team, yellow_score, blue_score, t_start_s, "
      "duration_s, kickscope_version FROM matches ORDER BY id");
  if (!st) return st.error();
  std::vector<MatchRow> rows;
  while (st->next()) {
    MatchRow r;
    r.id = st->integer(0);
    r.file_name = st->text(1);
    r.sha256 = st->text(2);
    r.division = st->text(3);
    r.yellow_team = st->text(4);
    r.blue_team = st->text(5);
    r.yellow_score = st->integer(6);
    r.blue_score = st->integer(7);
    r.t_start_s = st->real(8);
    r.duration_s = st->real(9);
    r.kickscope_version = st->text(10);
    rows.push_back(std::move(r));
  }
  if (!st->status()) return db_.error("sqlite");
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
  // Not zero-filled: a buffer of this size is mapped on demand, so a file already read to its end costs no page.
  constexpr size_t kBufferBytes = size_t{1} << 22;
  const auto buf = std::make_unique_for_overwrite<uint8_t[]>(kBufferBytes);
  for (;;) {
    const ssize_t n = ::read(fd, buf.get(), kBufferBytes);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Error{path + ": read error: " + std::strerror(errno)};
    if (n == 0) break;
    digest.update(std::span<const uint8_t>(buf.get(), static_cast<size_t>(n)));
  }
  return digest.hex();
}

}  // namespace kickscope::analysis
