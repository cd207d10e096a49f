// Match database: round trip, re-import without duplicates, a failed import leaves nothing, summaries, the
// journal mode.
#include <gtest/gtest.h>

#include <sys/inotify.h>
#include <unistd.h>

#include <cstdio>

#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/sqlite.h"
#include "kickscope/analyzer/summary.h"
#include "scenario.h"
#include "support/sql_rows.h"

namespace kickscope::analysis {
namespace {

namespace fs = std::filesystem;
using scenario::short_match;

class db_test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "analyzer_db" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string db_path() const { return (dir_ / "matches.db").string(); }
  fs::path dir_;
};

int64_t count(MatchDatabase& db, const std::string& table) {
  auto n = db.query_int("SELECT COUNT(*) FROM " + table);
  EXPECT_TRUE(n.ok()) << (n.ok() ? "" : n.error().message);
  return n.ok() ? *n : -1;
}

TEST_F(db_test, round_trip_and_reimport_replaces) {
  const MatchResult r = short_match();
  ASSERT_EQ(r.goals.size(), 1u);
  ASSERT_EQ(r.shots.size(), 2u);
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  auto id = db->store(MatchSource{"a.log.gz", "abc123", "0.1.0"}, r);
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(count(*db, "matches"), 1);
  EXPECT_EQ(count(*db, "kicks"), static_cast<int64_t>(r.kicks.size()));
  EXPECT_EQ(count(*db, "shots"), 2);
  EXPECT_EQ(count(*db, "goals"), 1);
  EXPECT_EQ(count(*db, "passes"), static_cast<int64_t>(r.passes.size()));
  EXPECT_EQ(count(*db, "attack_starts"), static_cast<int64_t>(r.attack_starts.size()));
  EXPECT_EQ(count(*db, "referee_commands"), static_cast<int64_t>(r.commands.size()));
  EXPECT_EQ(count(*db, "tracked_samples"), static_cast<int64_t>(r.tracked.size()));
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM shots WHERE outcome = 'goal' AND zone = 'AT-Near-Right'"), 1);
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM shots WHERE outcome = 'saved' AND team = 'blue'"), 1);
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM passes WHERE outcome = 'completed' AND receiver_id = 2 AND "
                           "intended_receiver_id = 2"),
            1);

  // The same content again (same SHA-256, another name): replaced, not duplicated.
  auto id2 = db->store(MatchSource{"copy.log.gz", "abc123", "0.1.0"}, r);
  ASSERT_TRUE(id2.ok());
  EXPECT_EQ(count(*db, "matches"), 1);
  EXPECT_EQ(count(*db, "shots"), 2);
  EXPECT_EQ(count(*db, "kicks"), static_cast<int64_t>(r.kicks.size()));
  auto rows = db->matches();
  ASSERT_TRUE(rows.ok());
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].file_name, "copy.log.gz");
  EXPECT_EQ((*rows)[0].yellow_team, "Yellows");
  EXPECT_EQ((*rows)[0].yellow_score, 1);
  EXPECT_EQ((*rows)[0].division, "ssl-div-b");

  // Other content: a second match.
  ASSERT_TRUE(db->store(MatchSource{"b.log.gz", "def456", "0.1.0"}, r).ok());
  EXPECT_EQ(count(*db, "matches"), 2);
  EXPECT_EQ(count(*db, "shots"), 4);
}

TEST_F(db_test, failed_import_leaves_nothing) {
  const MatchResult r = short_match();
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(db->store(MatchSource{"a.log.gz", "aaa", "0.1.0"}, r).ok());
  // A failure in the middle of the store (after matches, kicks, passes were written).
  ASSERT_TRUE(
      db->exec("CREATE TRIGGER fail_shots BEFORE INSERT ON shots BEGIN SELECT RAISE(ABORT, 'disk on fire'); END").ok());
  auto bad = db->store(MatchSource{"b.log.gz", "bbb", "0.1.0"}, r);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, db_path() + ": cannot store the match (shots): disk on fire");
  EXPECT_EQ(count(*db, "matches"), 1);
  EXPECT_EQ(count(*db, "kicks"), static_cast<int64_t>(r.kicks.size()));
  // Replacing existing content that then fails keeps the old copy.
  ASSERT_FALSE(db->store(MatchSource{"a2.log.gz", "aaa", "0.1.0"}, r).ok());
  auto rows = db->matches();
  ASSERT_EQ(rows->size(), 1u);
  EXPECT_EQ((*rows)[0].file_name, "a.log.gz");
  EXPECT_EQ(count(*db, "shots"), 2);
}

TEST_F(db_test, streamed_samples_and_abandoned_writer) {
  MatchResult r = short_match();
  const std::vector<TrackedSample> samples = std::move(r.tracked);
  r.tracked.clear();
  ASSERT_FALSE(samples.empty());
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok());
  {
    auto w = db->begin_match(MatchSource{"a.log", "aaa", "0.1.0"});
    ASSERT_TRUE(w.ok());
    for (const auto& s : samples) ASSERT_TRUE(w->add_tracked(s).ok());
    // Destroyed unfinished (the log turned out unreadable): rolled back.
  }
  EXPECT_EQ(count(*db, "matches"), 0);
  EXPECT_EQ(count(*db, "tracked_samples"), 0);
  auto w = db->begin_match(MatchSource{"a.log", "aaa", "0.1.0"});
  ASSERT_TRUE(w.ok());
  for (const auto& s : samples) ASSERT_TRUE(w->add_tracked(s).ok());
  auto id = w->finish(r);
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(count(*db, "matches"), 1);
  EXPECT_EQ(count(*db, "tracked_samples"), static_cast<int64_t>(samples.size()));
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM matches WHERE yellow_team = 'Yellows' AND yellow_score = 1"), 1);
  auto again = w->finish(r);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().message, db_path() + ": cannot store the match (closed)");
}

namespace {

/// Every insert into `table` fails on the writer's background thread, as on a full disk; `add(writer, i)`
/// streams sample i. Far more than one batch goes in, so the thread's error must reach a later add or finish(),
/// and the match must be rolled back.
template <class Add>
void expect_a_failing_stream_to_store_nothing(const std::string& db_path, const std::string& table, Add add) {
  MatchResult r = short_match();
  r.tracked.clear();
  r.offside_samples.clear();
  auto db = MatchDatabase::open(db_path);
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(db->exec("CREATE TRIGGER no_room BEFORE INSERT ON " + table +
                       " BEGIN SELECT RAISE(ABORT, 'database or disk is full'); END")
                  .ok());
  auto w = db->begin_match(MatchSource{"a.log", "", "0.1.0"});
  ASSERT_TRUE(w.ok());
  Status last = Ok{};
  for (int i = 0; i < 40000 && last.ok(); ++i) last = add(*w, i);
  const std::string expected = db_path + ": cannot store the match (" + table + "): database or disk is full";
  if (last.ok()) {
    w->set_sha256("aaa");
    auto id = w->finish(r);
    ASSERT_FALSE(id.ok());
    EXPECT_EQ(id.error().message, expected);
  } else {
    EXPECT_EQ(last.error().message, expected);
  }
  EXPECT_EQ(count(*db, "matches"), 0);
  EXPECT_EQ(count(*db, table), 0);
}

}  // namespace

TEST_F(db_test, an_insert_error_on_the_sample_thread_fails_the_match_and_stores_nothing) {
  expect_a_failing_stream_to_store_nothing(db_path(), "tracked_samples", [](MatchWriter& w, int i) {
    TrackedSample sample;
    sample.team = TeamColor::kYellow;
    sample.t_s = 0.01 * i;
    return w.add_tracked(sample);
  });
  expect_a_failing_stream_to_store_nothing(db_path() + "-offside", "offside_samples", [](MatchWriter& w, int i) {
    return w.add_offside({0.01 * i, TeamColor::kBlue, 1.0});
  });
}

TEST_F(db_test, streamed_offside_samples_are_stored_like_those_of_the_result) {
  MatchResult r = short_match();
  for (int i = 0; i < 5000; ++i) {  // more than one batch of the writer's thread
    r.offside_samples.push_back({0.1 * i, i % 2 == 0 ? TeamColor::kYellow : TeamColor::kBlue, 0.001 * i});
  }
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(db->store(MatchSource{"a.log", "aaa", "0.1.0"}, r).ok());
  const std::vector<OffsideSample> offside = std::move(r.offside_samples);
  r.offside_samples.clear();
  auto w = db->begin_match(MatchSource{"b.log", "bbb", "0.1.0"});
  ASSERT_TRUE(w.ok());
  for (const auto& o : offside) ASSERT_TRUE(w->add_offside(o).ok());
  ASSERT_TRUE(w->finish(r).ok());
  const char* per_match =
      "SELECT COUNT(*) FROM (SELECT t_s, defending_team, line_x_m FROM offside_samples WHERE match_id = %d "
      "EXCEPT SELECT t_s, defending_team, line_x_m FROM offside_samples WHERE match_id = %d)";
  char sql[300];
  std::snprintf(sql, sizeof sql, per_match, 1, 2);
  EXPECT_EQ(*db->query_int(sql), 0);
  std::snprintf(sql, sizeof sql, per_match, 2, 1);
  EXPECT_EQ(*db->query_int(sql), 0);
  const auto n = static_cast<int64_t>(offside.size());
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM offside_samples WHERE match_id = 2"), n);
  // Rolled back with the match when the writer is abandoned.
  {
    auto abandoned = db->begin_match(MatchSource{"c.log", "ccc", "0.1.0"});
    ASSERT_TRUE(abandoned.ok());
    for (const auto& o : offside) ASSERT_TRUE(abandoned->add_offside(o).ok());
  }
  EXPECT_EQ(count(*db, "offside_samples"), 2 * n);
}

TEST_F(db_test, summary_tables) {
  const MatchResult r = short_match();
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok());
  auto id = db->store(MatchSource{"a.log.gz", "aaa", "0.1.0"}, r);
  ASSERT_TRUE(id.ok());
  auto s = summarize(*db, *id);
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->goals.size(), 2u);
  EXPECT_EQ(s->goals[0].team, "Blues");
  EXPECT_EQ(s->goals[0].count, 0);
  EXPECT_EQ(s->goals[1].team, "Yellows");
  EXPECT_EQ(s->goals[1].count, 1);
  ASSERT_EQ(s->shots.size(), 2u);
  EXPECT_EQ(s->shots[0].team, "Blues");
  EXPECT_EQ(s->shots[1].team, "Yellows");
  EXPECT_EQ(s->shots[1].zone, "AT-Near-Right");
  EXPECT_DOUBLE_EQ(s->shots[1].success_rate, 1.0);
  EXPECT_DOUBLE_EQ(s->shots[1].percent, 100.0);
  EXPECT_DOUBLE_EQ(s->shots[0].success_rate, 0.0);
  EXPECT_NE(to_text(*s).find("AT-Near-Right"), std::string::npos);
  EXPECT_NE(to_json(*s).find("\"success_rate\": 1.0"), std::string::npos);

  // A wide shot counts as a shot and in the wide column, and is an unsuccessful one.
  MatchResult wide = short_match();
  for (Shot& shot : wide.shots) {
    if (shot.outcome != ShotOutcome::kGoal) shot.outcome = ShotOutcome::kWide;
  }
  auto wide_id = db->store(MatchSource{"b.log.gz", "bbb", "0.1.0"}, wide);
  ASSERT_TRUE(wide_id.ok());
  auto w = summarize(*db, *wide_id);
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_EQ(w->shots.size(), 2u);
  EXPECT_EQ(w->shots[0].wide, 1);
  EXPECT_EQ(w->shots[0].shots, 1);
  EXPECT_DOUBLE_EQ(w->shots[0].success_rate, 0.0);
  EXPECT_EQ(w->shots[1].wide, 0);
  EXPECT_NE(to_text(*w).find("goals   wide  success"), std::string::npos) << to_text(*w);
  EXPECT_NE(to_json(*w).find("\"wide\": 1"), std::string::npos);

  auto missing = summarize(*db, 99);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, db_path() + ": no match with id 99");
}

/// The first row of `sql` on `db` as text ("" without a row).
std::string query_text(const Connection& db, const char* sql) {
  const auto rows = kickscope::testing::sql_rows(db, sql);
  return rows.empty() ? std::string() : rows.front();
}

/// The matches table of an earlier kickscope (what makes a file a kickscope match database).
constexpr const char* kEarlierMatchesTable =
    "CREATE TABLE IF NOT EXISTS matches (id INTEGER PRIMARY KEY, file_name TEXT NOT NULL, sha256 TEXT NOT NULL "
    "UNIQUE, division TEXT NOT NULL, yellow_team TEXT NOT NULL, blue_team TEXT NOT NULL, "
    "yellow_score INTEGER NOT NULL, blue_score INTEGER NOT NULL, t_start_s REAL NOT NULL, "
    "duration_s REAL NOT NULL, kickscope_version TEXT NOT NULL, imported_at TEXT NOT NULL "
    "DEFAULT (datetime('now')));";

/// A database as an earlier kickscope left it: in WAL mode, its matches table (no match yet) and one row in a
/// table of its own.
std::optional<Connection> open_wal_database(const std::string& path) {
  auto db = Connection::open(path, OpenMode::kReadWriteCreate);
  EXPECT_TRUE(db.ok()) << db.error().message;
  if (!db) return std::nullopt;
  EXPECT_TRUE(db->exec(std::string("PRAGMA journal_mode=WAL; ") + kEarlierMatchesTable +
                       "CREATE TABLE IF NOT EXISTS note (x); INSERT INTO note VALUES (1)")
                  .ok());
  EXPECT_EQ(query_text(*db, "PRAGMA journal_mode"), "wal");
  return std::move(*db);
}

TEST_F(db_test, a_new_database_has_a_rollback_journal_and_16_kib_pages) {
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  EXPECT_EQ(query_text(db->connection(), "PRAGMA journal_mode"), "delete");
  EXPECT_EQ(query_text(db->connection(), "PRAGMA page_size"), "16384");
  EXPECT_EQ(query_text(db->connection(), "PRAGMA foreign_keys"), "1");
}

TEST_F(db_test, a_database_left_in_wal_mode_gets_a_rollback_journal_and_keeps_its_content) {
  open_wal_database(db_path()).reset();
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  EXPECT_EQ(query_text(db->connection(), "PRAGMA journal_mode"), "delete");
  EXPECT_EQ(query_text(db->connection(), "PRAGMA page_size"), "4096") << "an existing file keeps its page size";
  ASSERT_TRUE(db->store(MatchSource{"a.log.gz", "abc123", "0.1.0"}, short_match()).ok());
  EXPECT_EQ(count(*db, "note"), 1);
  EXPECT_EQ(count(*db, "matches"), 1);
  EXPECT_FALSE(fs::exists(db_path() + "-wal"));
  EXPECT_FALSE(fs::exists(db_path() + "-journal")) << "no journal outlives its commit";
}

TEST_F(db_test, a_wal_database_that_another_connection_reads_stays_wal_and_takes_matches) {
  auto other = open_wal_database(db_path());
  ASSERT_TRUE(other.has_value());
  ASSERT_TRUE(other->exec("BEGIN; SELECT count(*) FROM note").ok());
  {
    auto db = MatchDatabase::open(db_path());
    ASSERT_TRUE(db.ok()) << db.error().message;
    EXPECT_EQ(query_text(db->connection(), "PRAGMA journal_mode"), "wal");
    ASSERT_TRUE(db->store(MatchSource{"a.log.gz", "abc123", "0.1.0"}, short_match()).ok());
    EXPECT_EQ(count(*db, "matches"), 1);
  }
  EXPECT_EQ(query_text(*other, "SELECT count(*) FROM sqlite_master WHERE name = 'kicks'"), "0")
      << "the reader keeps the snapshot it began with";
  EXPECT_EQ(query_text(*other, "SELECT count(*) FROM matches"), "0");
  ASSERT_TRUE(other->exec("COMMIT").ok());
  EXPECT_EQ(query_text(*other, "SELECT count(*) FROM matches"), "1");
  other.reset();
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  EXPECT_EQ(query_text(db->connection(), "PRAGMA journal_mode"), "delete") << "converted once nobody else has it open";
  EXPECT_EQ(count(*db, "matches"), 1);
}

namespace {

/// `count` tracked samples of 23 objects at 10 Hz, as the analysis streams them.
std::vector<TrackedSample> many_samples(int count) {
  std::vector<TrackedSample> samples;
  for (int i = 0; i < count; ++i) {
    TrackedSample s;
    s.t_s = 0.1 * (i / 23);
    s.team = i % 23 == 22 ? TeamColor::kUnknown : (i % 23 < 11 ? TeamColor::kYellow : TeamColor::kBlue);
    s.id = static_cast<uint32_t>(i % 11);
    s.pos_m = Vec2(0.001 * i, -0.002 * i);
    s.vel_mps = Vec2(1.0, 0.5);
    samples.push_back(s);
  }
  return samples;
}

/// Streams `samples` into a new match of `db` and finishes it.
Result<int64_t> store_streamed(MatchDatabase& db, const std::vector<TrackedSample>& samples) {
  MatchResult r = short_match();
  r.tracked.clear();
  auto w = db.begin_match(MatchSource{"a.log", "aaa", "0.1.0"});
  if (!w.ok()) return w.error();
  for (const auto& s : samples) {
    if (Status st = w->add_tracked(s); !st.ok()) return st.error();
  }
  return w->finish(r);
}

/// Points SQLite's temporary files at an empty directory of its own while alive and counts the files created
/// there (SQLite removes each right after opening it, so only inotify sees them).
class TemporaryFileWatch {
 public:
  explicit TemporaryFileWatch(const fs::path& dir) : saved_(sqlite_temp_directory()), fd_(inotify_init1(IN_NONBLOCK)) {
    fs::create_directories(dir);
    set_sqlite_temp_directory(dir.string());
    EXPECT_GE(fd_, 0);
    EXPECT_GE(inotify_add_watch(fd_, dir.c_str(), IN_CREATE), 0);
  }
  ~TemporaryFileWatch() {
    set_sqlite_temp_directory(saved_);
    ::close(fd_);
  }
  TemporaryFileWatch(const TemporaryFileWatch&) = delete;
  TemporaryFileWatch& operator=(const TemporaryFileWatch&) = delete;

  int created() const {
    int n = 0;
    alignas(inotify_event) char buf[4096];
    for (ssize_t got; (got = ::read(fd_, buf, sizeof buf)) > 0;) {
      for (ssize_t at = 0; at < got;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
        n += (e->mask & IN_CREATE) != 0 ? 1 : 0;
        at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
      }
    }
    return n;
  }

 private:
  std::string saved_;
  int fd_;
};

}  // namespace

TEST_F(db_test, streaming_a_matchs_samples_writes_no_temporary_file) {
  // A multi-row INSERT that might abort half-way keeps a statement journal, which SQLite spills into a
  // temporary file once a statement has touched 64 KiB of pages: about 750 MB of writes for a 30-minute match.
  // The samples' inserts must not need one.
  const auto samples = many_samples(50000);
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  const TemporaryFileWatch tmp(dir_ / "tmp");
  auto id = store_streamed(*db, samples);
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(count(*db, "tracked_samples"), 50000);
  EXPECT_EQ(tmp.created(), 0) << "a statement journal was spilled";
}

TEST_F(db_test, a_database_whose_samples_have_an_immediate_foreign_key_takes_matches_as_before) {
  // Databases created before session 7 tie tracked_samples to matches by a foreign key, not by a trigger.
  {
    auto old = Connection::open(db_path(), OpenMode::kReadWriteCreate);
    ASSERT_TRUE(old.ok()) << old.error().message;
    ASSERT_TRUE(old->exec("CREATE TABLE matches (id INTEGER PRIMARY KEY, file_name TEXT NOT NULL, sha256 TEXT NOT NULL "
                          "UNIQUE, division TEXT NOT NULL, yellow_team TEXT NOT NULL, blue_team TEXT NOT NULL, "
                          "yellow_score INTEGER NOT NULL, blue_score INTEGER NOT NULL, t_start_s REAL NOT NULL, "
                          "duration_s REAL NOT NULL, kickscope_version TEXT NOT NULL, imported_at TEXT NOT NULL "
                          "DEFAULT (datetime('now')));"
                          "CREATE TABLE tracked_samples (match_id INTEGER NOT NULL REFERENCES matches(id) ON DELETE "
                          "CASCADE, t_s REAL NOT NULL, object TEXT NOT NULL, robot_id INTEGER, x_m REAL NOT NULL, "
                          "y_m REAL NOT NULL, vx_mps REAL NOT NULL, vy_mps REAL NOT NULL);")
                    .ok());
  }
  const auto samples = many_samples(50000);
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  auto id = store_streamed(*db, samples);
  ASSERT_TRUE(id.ok()) << id.error().message;
  EXPECT_EQ(count(*db, "tracked_samples"), 50000);
  EXPECT_EQ(query_text(db->connection(),
                       "SELECT object || ' ' || robot_id || ' ' || x_m FROM tracked_samples "
                       "WHERE rowid = 100"),
            "yellow 0 0.099");
  ASSERT_TRUE(db->exec("DELETE FROM matches").ok());
  EXPECT_EQ(count(*db, "tracked_samples"), 0) << "the cascade still holds";
}

TEST_F(db_test, deleting_a_match_deletes_its_samples_also_without_foreign_keys) {
  // tracked_samples goes with its match by a trigger: also for a connection that leaves foreign keys off, as the
  // sqlite3 shell does by default. Another match's samples stay.
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  ASSERT_TRUE(store_streamed(*db, many_samples(1000)).ok());
  MatchResult other = short_match();
  ASSERT_TRUE(db->store(MatchSource{"b.log", "bbb", "0.1.0"}, other).ok());
  const int64_t other_samples = static_cast<int64_t>(other.tracked.size());
  ASSERT_EQ(count(*db, "tracked_samples"), 1000 + other_samples);
  ASSERT_TRUE(db->exec("PRAGMA foreign_keys=OFF").ok());
  ASSERT_TRUE(db->exec("DELETE FROM matches WHERE sha256 = 'aaa'").ok());
  EXPECT_EQ(count(*db, "tracked_samples"), other_samples);
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM tracked_samples WHERE match_id NOT IN (SELECT id FROM matches)"), 0);
}

TEST_F(db_test, a_commit_that_a_reader_blocks_fails_with_a_message_saying_what_holds_the_lock) {
  auto db = MatchDatabase::open(db_path());
  ASSERT_TRUE(db.ok()) << db.error().message;
  ASSERT_TRUE(db->store(MatchSource{"a.log", "aaa", "0.1.0"}, short_match()).ok());
  auto reader = Connection::open(db_path(), OpenMode::kReadOnly);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  ASSERT_TRUE(reader->exec("BEGIN; SELECT count(*) FROM matches").ok());
  db->connection().set_busy_timeout(50);  // instead of 60 s
  auto id = db->store(MatchSource{"b.log", "bbb", "0.1.0"}, short_match());
  ASSERT_FALSE(id.ok());
  EXPECT_EQ(id.error().message, db_path() +
                                    ": cannot store the match (commit): database is locked (another connection holds "
                                    "it: a read transaction left open, e.g. after BEGIN in a sqlite3 shell, or another "
                                    "import that is committing; kickscope waits up to 60 s)");
  ASSERT_TRUE(reader->exec("COMMIT").ok());
  EXPECT_EQ(count(*db, "matches"), 1) << "the failed match left nothing";
  ASSERT_TRUE(db->store(MatchSource{"b.log", "bbb", "0.1.0"}, short_match()).ok()) << "and the next one goes in";
  EXPECT_EQ(count(*db, "matches"), 2);
}

TEST_F(db_test, sha256_of_a_file) {
  const std::string path = (dir_ / "abc.txt").string();
  std::ofstream(path) << "abc";
  auto h = sha256_file(path);
  ASSERT_TRUE(h.ok());
  EXPECT_EQ(*h, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2 example
  auto missing = sha256_file((dir_ / "nope").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, (dir_ / "nope").string() + ": cannot open the file");
}

}  // namespace
}  // namespace kickscope::analysis
