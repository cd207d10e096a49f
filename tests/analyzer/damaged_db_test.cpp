// Every command that opens a match database, run as the real executable on files that are not a usable match
// database (cut short, damaged pages, another program's SQLite file, not SQLite, a newer schema): one line
// `path: what is wrong`, exit 3, and the file left as it was; a database of the current schema written before
// versions were kept (user_version 0) is read as it is and given its version by an import.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "kickscope/analyzer/match_db.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope::analysis {
namespace {

using testing::read_bytes;
using testing::run_kickscope;
using testing::RunResult;
using testing::TempDir;
using testing::write_bytes;

/// Runs `sql` on the database at `path` (a connection of this test, not kickscope's); false on an error.
bool sql(const std::string& path, const std::string& statements) {
  auto db = Connection::open(path, OpenMode::kReadWriteCreate);
  return db.ok() && db->exec(statements).ok();
}

/// The first column of the first row of `query` as an integer, or -1 on an error.
int64_t sql_int(const std::string& path, const std::string& query) {
  auto db = Connection::open(path, OpenMode::kReadOnly);
  if (!db) return -1;
  auto stmt = db->prepare(query);
  if (!stmt) return -1;
  return stmt->step() == StepResult::kRow ? stmt->integer(0) : -1;
}

/// A short simulated match and its match database, made once for all tests here.
class damaged_db_test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<TempDir>();
    log_ = dir_->file("m.log");
    good_ = dir_->file("good.db");
    auto sim = run_kickscope("sim --division B --players 3 --seed 5 --duration 20 --out '" + log_ + "'");
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    auto import = run_kickscope("import '" + log_ + "' --db '" + good_ + "'");
    ASSERT_EQ(import.exit_code, 0) << import.err;
  }
  static void TearDownTestSuite() { dir_.reset(); }

  /// The commands that open a database, each with `db`.
  static std::vector<std::string> commands(const std::string& db) {
    return {"import '" + log_ + "' --db '" + db + "'", "analyze --db '" + db + "'", "velocity --db '" + db + "'",
            "report --db '" + db + "' --out '" + dir_->file("report") + "'",
            "export --db '" + db + "' --table shots --format csv"};
  }

  /// Runs every command on the file `db` and expects exit 3, one line on stderr starting with `db` and containing
  /// `what`, and the file's bytes unchanged. With `import_what`, the import's line only has `db` and that text.
  static void expect_refused_by_every_command(const std::string& db, const std::string& what,
                                              const std::string& import_what = "") {
    const std::vector<uint8_t> before = read_bytes(db);
    for (const std::string& command : commands(db)) {
      SCOPED_TRACE(command);
      const RunResult r = run_kickscope(command);
      EXPECT_EQ(r.exit_code, 3) << r.err;
      if (command.rfind("import ", 0) == 0 && !import_what.empty()) {
        EXPECT_NE(r.err.find(db + ": "), std::string::npos) << r.err;
        EXPECT_NE(r.err.find(import_what), std::string::npos) << r.err;
      } else {
        EXPECT_EQ(r.err.rfind(db + ": ", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(what), std::string::npos) << r.err;
      }
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_TRUE(read_bytes(db) == before) << "the file was written to";
    }
  }

  static std::unique_ptr<TempDir> dir_;
  static std::string log_;
  static std::string good_;
};

std::unique_ptr<TempDir> damaged_db_test::dir_;
std::string damaged_db_test::log_;
std::string damaged_db_test::good_;

TEST_F(damaged_db_test, a_new_database_gets_the_schema_version) {
  EXPECT_EQ(sql_int(good_, "PRAGMA user_version"), kSchemaVersion);
}

TEST_F(damaged_db_test, a_database_cut_short_is_refused_as_damaged) {
  std::vector<uint8_t> bytes = read_bytes(good_);
  ASSERT_GT(bytes.size(), 65536u);
  bytes.resize(bytes.size() / 2);
  const std::string db = dir_->file("truncated.db");
  write_bytes(db, bytes);
  expect_refused_by_every_command(db, "the match database is damaged (cut short: ");
}

TEST_F(damaged_db_test, a_database_with_a_damaged_page_is_refused_as_damaged) {
  // The header of the page in the middle of the file (its b-tree page type, cell count and cell pointers)
  // inverted: a reader's quick check finds it on open; the import (no full check) when replacing the same log's
  // match reads that page, and its store fails ("...: flipped.db: sqlite: database disk image is malformed").
  std::vector<uint8_t> bytes = read_bytes(good_);
  const int64_t page_size = sql_int(good_, "PRAGMA page_size");
  ASSERT_GT(page_size, 0);
  const size_t pages = bytes.size() / static_cast<size_t>(page_size);
  ASSERT_GT(pages, 4u);
  const size_t at = pages / 2 * static_cast<size_t>(page_size);
  for (size_t i = at; i < at + 32; ++i) bytes[i] ^= 0xff;
  const std::string db = dir_->file("flipped.db");
  write_bytes(db, bytes);
  expect_refused_by_every_command(db, "the match database is damaged (quick_check: Page ", "malformed");
}

TEST_F(damaged_db_test, another_programs_sqlite_file_is_refused_and_left_as_it_was) {
  const std::string db = dir_->file("other.db");
  ASSERT_TRUE(sql(db, "CREATE TABLE t(x); INSERT INTO t VALUES (42);"));
  expect_refused_by_every_command(db, "not a kickscope match database (its tables: t)");
  EXPECT_EQ(sql_int(db, "SELECT count(*) FROM sqlite_master"), 1);
}

TEST_F(damaged_db_test, a_file_that_is_not_sqlite_is_refused) {
  const std::string db = dir_->file("text.db");
  std::string text;
  while (text.size() < 8192) text += "kickscope: this file is not a database, just text.\n";
  write_bytes(db, std::vector<uint8_t>(text.begin(), text.end()));
  expect_refused_by_every_command(db, "not a SQLite database (file is not a database)");
}

TEST_F(damaged_db_test, a_database_of_a_newer_schema_version_is_refused) {
  const std::string db = dir_->file("newer.db");
  write_bytes(db, read_bytes(good_));
  ASSERT_TRUE(sql(db, "PRAGMA user_version = " + std::to_string(kSchemaVersion + 1)));
  expect_refused_by_every_command(db, "match database schema version " + std::to_string(kSchemaVersion + 1) +
                                          " is newer than this kickscope knows (" + std::to_string(kSchemaVersion) +
                                          ")");
}

TEST_F(damaged_db_test, a_version_0_database_is_read_as_it_is_and_an_import_sets_its_version) {
  // The schema of before versions were kept: the same tables, user_version 0.
  const std::string db = dir_->file("v0.db");
  write_bytes(db, read_bytes(good_));
  ASSERT_TRUE(sql(db, "PRAGMA user_version = 0"));
  const std::vector<uint8_t> before = read_bytes(db);
  const std::vector<std::string> all = commands(db);
  for (size_t i = 1; i < all.size(); ++i) {
    SCOPED_TRACE(all[i]);
    const RunResult r = run_kickscope(all[i]);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(read_bytes(db) == before) << "a reader wrote to the database";
  }
  const int64_t kicks = sql_int(db, "SELECT count(*) FROM kicks");
  ASSERT_GT(kicks, 0);
  const RunResult r = run_kickscope(all[0]);  // the same log again: replaces its match
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(sql_int(db, "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(sql_int(db, "SELECT count(*) FROM matches"), 1);
  EXPECT_EQ(sql_int(db, "SELECT count(*) FROM kicks"), kicks);
}

TEST_F(damaged_db_test, an_empty_file_becomes_a_new_database_and_a_reader_refuses_it) {
  const std::string db = dir_->file("empty.db");
  write_bytes(db, {});
  const RunResult analyze = run_kickscope("analyze --db '" + db + "'");
  EXPECT_EQ(analyze.exit_code, 3);
  EXPECT_EQ(analyze.err, db + ": not a kickscope match database (an empty database)\n");
  EXPECT_TRUE(read_bytes(db).empty());
  const RunResult import = run_kickscope("import '" + log_ + "' --db '" + db + "'");
  EXPECT_EQ(import.exit_code, 0) << import.err;
  EXPECT_EQ(sql_int(db, "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(sql_int(db, "SELECT count(*) FROM matches"), 1);
}

TEST_F(damaged_db_test, damaged_is_true_only_for_a_file_that_fails_the_read_checks) {
  EXPECT_FALSE(MatchDatabase::damaged(good_));
  const std::string db = dir_->file("other2.db");
  ASSERT_TRUE(sql(db, "CREATE TABLE t(x);"));
  EXPECT_TRUE(MatchDatabase::damaged(db));
  auto opened = MatchDatabase::open(db);
  ASSERT_FALSE(opened.ok());
  EXPECT_EQ(opened.error().message, db + ": not a kickscope match database (its tables: t)");
}

// A fuzzer find: a referee phase whose text is not UTF-8 made `analyze --json` stop with nlohmann's exception
// (exit 4). Text from a database is the file's bytes; JSON output replaces invalid UTF-8 (U+FFFD).
TEST(damaged_db_text, text_that_is_not_utf8_is_replaced_in_json_output) {
  const std::string db = std::string(KICKSCOPE_DATA_DIR) + "/fuzz/db/invalid_utf8_text.db";
  const auto r = run_kickscope("analyze --json --db '" + db + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\xEF\xBF\xBD"), std::string::npos) << r.out.substr(0, 400);
  EXPECT_EQ(r.out.find("json.exception"), std::string::npos);
}

}  // namespace
}  // namespace kickscope::analysis
