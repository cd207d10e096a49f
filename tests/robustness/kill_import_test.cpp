// An import is atomic per match: `kickscope import` killed with SIGKILL at random moments leaves a consistent
// database with no partial match, a rerun completes it, and readers can query while an import runs (they read
// the committed matches; an import's pages reach the file only at its commit).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/run.h"
#include "support/sql_rows.h"
#include "support/temp_dir.h"

namespace kickscope {
namespace {

using testing::run_kickscope;
using testing::sql_rows;
using testing::TempDir;
using Clock = std::chrono::steady_clock;

/// Starts `kickscope import LOGS... --db DB` as a child process (output discarded); returns its pid.
pid_t spawn_import(const std::vector<std::string>& logs, const std::string& db) {
  std::vector<std::string> args{KICKSCOPE_EXE, "import"};
  for (const auto& l : logs) args.push_back(l);
  args.push_back("--db");
  args.push_back(db);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::FILE* null_out = std::freopen("/dev/null", "w", stdout);
    std::FILE* null_err = std::freopen("/dev/null", "w", stderr);
    (void)null_out;
    (void)null_err;
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

/// A reader of the database: read-only, or read-write and query-only as `kickscope report` opens it. Only the
/// latter can roll back the journal that a killed import leaves (a read-only connection refuses such a file with
/// "attempt to write a readonly database" until a read-write one has opened it).
enum class Access { kReadOnly, kQueryOnly };

std::optional<analysis::Connection> open_reader(const std::string& path, Access access = Access::kReadOnly) {
  auto db = analysis::Connection::open(
      path, access == Access::kReadOnly ? analysis::OpenMode::kReadOnly : analysis::OpenMode::kReadWrite);
  if (!db) return std::nullopt;
  db->set_busy_timeout(2000);
  if (access == Access::kQueryOnly && !db->exec("PRAGMA query_only = 1")) return std::nullopt;
  return std::move(*db);
}

/// What the database holds per match file: the match row's analysis columns and the number of rows every table
/// with a match_id column has for it. Equal fingerprints mean the same complete content.
using Fingerprint = std::map<std::string, std::map<std::string, std::string>>;

Fingerprint fingerprint(analysis::Connection& db) {
  Fingerprint fp;
  // One read transaction: a consistent snapshot even while an import commits (ended when `read` goes).
  auto read = analysis::Transaction::begin(db);
  if (sql_rows(db, "SELECT count(*) FROM sqlite_master WHERE name = 'matches'").at(0) == "0")
    return fp;  // no schema yet
  const auto tables = sql_rows(db,
                               "SELECT m.name FROM sqlite_master m WHERE m.type = 'table' AND EXISTS (SELECT 1 FROM "
                               "pragma_table_info(m.name) WHERE name = 'match_id') ORDER BY m.name");
  for (const auto& match : sql_rows(db,
                                    "SELECT id, file_name, division, yellow_score, blue_score, duration_s FROM "
                                    "matches ORDER BY id")) {
    const std::string id = match.substr(0, match.find('|'));
    const std::string rest = match.substr(match.find('|') + 1);
    const std::string file = rest.substr(0, rest.find('|'));
    auto& entry = fp[file];
    entry["matches"] = rest;
    for (const auto& t : tables) {
      entry[t] = sql_rows(db, "SELECT count(*) FROM " + t + " WHERE match_id = " + id).at(0);
    }
  }
  return fp;
}

/// Fingerprint of a database that must pass SQLite's integrity check and hold no row without its match.
Fingerprint checked_fingerprint(const std::string& path) {
  auto db = open_reader(path, Access::kQueryOnly);
  if (!db) return {};  // killed before the file was created
  EXPECT_EQ(sql_rows(*db, "PRAGMA integrity_check"), std::vector<std::string>{"ok"}) << path;
  const auto tables = sql_rows(*db,
                               "SELECT m.name FROM sqlite_master m WHERE m.type = 'table' AND EXISTS (SELECT 1 FROM "
                               "pragma_table_info(m.name) WHERE name = 'match_id')");
  for (const auto& t : tables) {
    EXPECT_EQ(sql_rows(*db, "SELECT count(*) FROM " + t + " WHERE match_id NOT IN (SELECT id FROM matches)"),
              std::vector<std::string>{"0"})
        << t << " has rows of no match";
  }
  return fingerprint(*db);
}

/// Two simulated logs (with telemetry, so velocity tracking is stored too) and a complete import of both, made
/// once for all tests of the suite.
class KillImportTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    for (int i = 0; i < 2; ++i) {
      logs_.push_back(dir_->file("m" + std::to_string(i) + ".log.gz"));
      auto r = run_kickscope("sim --division B --players 4 --seed " + std::to_string(21 + i) +
                             " --duration 60 --out '" + logs_.back() + "'");
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const std::string reference_db = dir_->file("reference.db");
    const auto t0 = Clock::now();
    ASSERT_EQ(wait_exit(spawn_import(logs_, reference_db)), 0);
    import_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
    reference_ = checked_fingerprint(reference_db);
  }
  static void TearDownTestSuite() { dir_.reset(); }

  void SetUp() override {
    ASSERT_EQ(reference_.size(), 2u);
    for (const auto& [file, tables] : reference_) {
      ASSERT_NE(tables.at("kicks"), "0") << file;
      ASSERT_NE(tables.at("referee_phases"), "0") << file << ": referee statistics missing";
      ASSERT_NE(tables.at("velocity_tracking"), "0") << file << ": velocity tracking missing";
    }
  }

  /// Kills an import of both logs into `db` after a random delay, `kills` times, checking after each kill that
  /// every match present is complete; returns how many kills happened before the import had finished.
  int kill_repeatedly(const std::string& db, int kills, uint32_t seed, const Fingerprint* before) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> delay_s(0.0, import_s_);
    int interrupted = 0;
    for (int k = 0; k < kills; ++k) {
      const pid_t pid = spawn_import(logs_, db);
      std::this_thread::sleep_for(std::chrono::duration<double>(delay_s(rng)));
      ::kill(pid, SIGKILL);
      if (wait_exit(pid) == 128 + SIGKILL) ++interrupted;
      const Fingerprint now = checked_fingerprint(db);
      for (const auto& [file, tables] : now) {
        EXPECT_EQ(tables, reference_.at(file)) << "kill " << k << ": " << file << " is stored incompletely";
      }
      if (before != nullptr) {
        EXPECT_EQ(now, *before) << "kill " << k << ": a killed re-import must leave the stored matches as they were";
      }
    }
    return interrupted;
  }

  static inline std::unique_ptr<TempDir> dir_;
  static inline std::vector<std::string> logs_;
  static inline double import_s_ = 0.0;
  static inline Fingerprint reference_;
};

TEST_F(KillImportTest, sigkill_into_an_empty_database_leaves_only_complete_matches_and_a_rerun_completes) {
  const std::string db = dir_->file("fresh.db");
  const int interrupted = kill_repeatedly(db, 24, 7, nullptr);
  EXPECT_GE(interrupted, 12) << "most kills must land while the import runs (import took " << import_s_ << " s)";
  ASSERT_EQ(wait_exit(spawn_import(logs_, db)), 0);
  EXPECT_EQ(checked_fingerprint(db), reference_);
}

TEST_F(KillImportTest, sigkill_during_a_reimport_keeps_the_stored_matches) {
  const std::string db = dir_->file("again.db");
  ASSERT_EQ(wait_exit(spawn_import(logs_, db)), 0);
  const Fingerprint before = checked_fingerprint(db);
  ASSERT_EQ(before, reference_);
  const int interrupted = kill_repeatedly(db, 20, 11, &before);
  EXPECT_GE(interrupted, 10) << "most kills must land while the import runs (import took " << import_s_ << " s";
  ASSERT_EQ(wait_exit(spawn_import(logs_, db)), 0);
  EXPECT_EQ(checked_fingerprint(db), reference_);
}

TEST_F(KillImportTest, readers_query_while_an_import_runs) {
  const std::string db = dir_->file("shared.db");
  const pid_t pid = spawn_import(logs_, db);
  int queries_during_import = 0;
  size_t most_matches_seen_early = 2;
  for (;;) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
      break;
    }
    auto reader = open_reader(db);
    if (!reader) continue;
    // A reader sees complete matches only, and never waits for the writer's transaction.
    const auto t0 = Clock::now();
    const Fingerprint seen = fingerprint(*reader);
    const double took_s = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_LT(took_s, 1.0) << "a reader was blocked by the import";
    for (const auto& [file, tables] : seen) EXPECT_EQ(tables, reference_.at(file)) << file;
    if (queries_during_import == 0) most_matches_seen_early = seen.size();
    ++queries_during_import;
  }
  EXPECT_GE(queries_during_import, 3);
  EXPECT_LT(most_matches_seen_early, 2u) << "the first query should run while the import was still going";
  auto r = run_kickscope("analyze --db '" + db + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(checked_fingerprint(db), reference_);
}

}  // namespace
}  // namespace kickscope
