// The SQLite match database: one row per imported match and its events (schema: docs/analysis.md).
//
// A match is stored in one transaction; storing content whose SHA-256 is already present replaces that
// match (never a duplicate), and a failed store leaves the database as it was.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "kickscope/analyzer/events.h"
#include "kickscope/analyzer/schema.h"
#include "kickscope/analyzer/sqlite.h"
#include "kickscope/core/result.h"

namespace kickscope::analysis {

/// Where a match came from.
struct MatchSource {
  std::string file_name;
  std::string sha256;  ///< hex digest of the file content
  std::string kickscope_version;
};

class MatchDatabase;
class TrackedSampleWriter;

/// How a command uses the match database (see MatchDatabase::open).
enum class DbAccess {
  kWrite,  ///< import: creates the file and its schema if absent, sets the version of a version-0 database
  kRead,   ///< analyze, velocity, report, export: the file must exist and pass `PRAGMA quick_check`; never written
};

/// One match being stored: the transaction is open from MatchDatabase::begin_match() until finish();
/// destroying an unfinished writer rolls everything back. The database must outlive it and stay in place.
class MatchWriter {
 public:
  MatchWriter(MatchWriter&& o) noexcept;
  MatchWriter& operator=(MatchWriter&&) = delete;
  MatchWriter(const MatchWriter&) = delete;
  MatchWriter& operator=(const MatchWriter&) = delete;
  ~MatchWriter();

  /// Streams one tracked sample into the match (so that samples need not be held in memory). Samples are
  /// inserted in batches by a background thread, so the caller's analysis and SQLite run at the same time; an
  /// insert error is returned by a later add_tracked() or by finish().
  Status add_tracked(const TrackedSample& sample);
  /// The same for one offside-line sample.
  Status add_offside(const OffsideSample& sample);
  /// Runs inside the match's transaction just before the commit, with the match id; an error rolls the whole
  /// match back (so results stored next to the match, like referee statistics, are atomic with it).
  using BeforeCommit = std::function<Status(int64_t match_id)>;
  /// Stores the events of `result` (and its tracked samples, if any), fills in the match row, runs
  /// `before_commit` and commits.
  Result<int64_t> finish(const MatchResult& result, const BeforeCommit& before_commit = {});
  int64_t id() const { return id_; }
  /// The file's digest when begin_match() was given none (it was computed while the match was analysed):
  /// finish() stores it and replaces any older match with the same digest, in the same transaction.
  void set_sha256(std::string sha256) { pending_sha256_ = std::move(sha256); }

 private:
  friend class MatchDatabase;
  MatchWriter(MatchDatabase* db, Transaction transaction, int64_t id, std::unique_ptr<TrackedSampleWriter> tracked);
  Result<int64_t> finish_events(const MatchResult& result, const BeforeCommit& before_commit);
  Status store_pending_sha256();
  template <class Sample>
  Status add_streamed(const Sample& sample);
  void rollback();

  MatchDatabase* db_ = nullptr;
  Transaction transaction_;  ///< active until finish() commits or the writer rolls back
  int64_t id_ = 0;
  std::unique_ptr<TrackedSampleWriter> tracked_;
  std::optional<std::string> pending_sha256_;
};

class MatchDatabase {
 public:
  /// Opens the database at `path`. Before anything is written it checks that the file is SQLite, not cut short,
  /// either empty or holding kickscope's tables, and of a schema version this code knows; otherwise nothing is
  /// written and the error is one line, `path: what is wrong` ("not a SQLite database", "not a kickscope match
  /// database (its tables: t)", "the match database is damaged (...)", "schema version N is newer ..."). With
  /// kWrite a missing or empty file becomes a new database (rollback journal, see match_db.cpp, and the schema);
  /// with kRead the whole file is checked too (`PRAGMA quick_check`, time linear in its size) and the connection
  /// is query-only.
  static Result<MatchDatabase> open(const std::string& path, DbAccess access = DbAccess::kWrite);
  /// True when the error of a failed read or write of the database at `path` came from the file itself: it no
  /// longer passes the checks of open(path, kRead) (SQLite found a damaged page only when a query read it).
  static bool damaged(const std::string& path);

  MatchDatabase(MatchDatabase&&) noexcept = default;
  MatchDatabase& operator=(MatchDatabase&&) noexcept = default;

  /// Stores a match in one transaction, replacing any match with the same SHA-256; returns its id.
  Result<int64_t> store(const MatchSource& source, const MatchResult& result);
  /// Opens the transaction of one match (replacing any match with the same SHA-256) for streaming. An empty
  /// source.sha256 defers the replacement to MatchWriter::set_sha256.
  Result<MatchWriter> begin_match(const MatchSource& source);
  Result<std::vector<MatchRow>> matches();
  /// Runs SQL that returns nothing (tests, maintenance).
  Status exec(const std::string& sql);
  /// Prepares a statement; errors as "path: sqlite: message".
  Result<Statement> prepare(const std::string& sql);
  /// The first column of the first row of a query, as an integer (counts in tests and summaries).
  Result<int64_t> query_int(const std::string& sql);

  const std::string& path() const { return db_.path(); }
  /// The connection, for queries of other modules (velocity and referee tables, summaries, tests).
  Connection& connection() { return db_; }

 private:
  friend class MatchWriter;
  explicit MatchDatabase(Connection db) : db_(std::move(db)) {}

  Connection db_;
};

/// SHA-256 fed piece by piece (OpenSSL), e.g. with a file's bytes as a reader reads them.
class Sha256 {
 public:
  Sha256();
  void update(std::span<const uint8_t> bytes);
  /// Bytes fed so far.
  uint64_t size() const { return size_; }
  /// The digest in lower-case hex; ends the feeding.
  std::string hex();

 private:
  struct Free {
    void operator()(void* ctx) const;
  };
  std::unique_ptr<void, Free> ctx_;
  uint64_t size_ = 0;
};

/// Hex SHA-256 of a file's bytes; "path: message" when it cannot be read.
Result<std::string> sha256_file(const std::string& path);
/// Feeds `digest` the bytes of `path` from byte `digest.size()` to the end (a digest begun while the file was
/// read by something that stopped early) and returns it in hex.
Result<std::string> sha256_file_rest(const std::string& path, Sha256& digest);

}  // namespace kickscope::analysis
