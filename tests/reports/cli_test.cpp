// `kickscope report` and `kickscope export` through the real executable: outputs, exit codes, and no progress
// bar when stderr is not a terminal.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fixture.h"
#include "kickscope/reports/export.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int rc = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs the kickscope executable with stdout and stderr redirected to files (so neither is a terminal).
CommandRun kickscope(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(KICKSCOPE_EXE) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CommandRun r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

class cli_test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_cli" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "matches.db").string();
    fixture::write_sample_db(db_);
  }
  fs::path dir_;
  std::string db_;
};

TEST_F(cli_test, report_prints_the_index_path_and_nothing_else) {
  const fs::path out = dir_ / "report";
  const CommandRun r = kickscope(dir_, "report --db " + db_ + " --out " + out.string());
  EXPECT_EQ(r.rc, 0);
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out,
            "note: Match 1: no velocity time-series figures: the database has no velocity table (velocity-tracking "
            "analysis not run)\n" +
                (out / "index.html").string() + "\n");
  EXPECT_TRUE(fs::is_regular_file(out / "match1_shot_map.png"));
}

TEST_F(cli_test, report_exit_codes) {
  EXPECT_EQ(kickscope(dir_, "report --db " + db_).rc, 2);
  const CommandRun missing = kickscope(dir_, "report --db " + (dir_ / "none.db").string() + " --out " + dir_.string());
  EXPECT_EQ(missing.rc, 3);
  EXPECT_EQ(missing.err, (dir_ / "none.db").string() + ": no such database\n");
  const CommandRun no_match = kickscope(dir_, "report --db " + db_ + " --match 5 --out " + (dir_ / "r").string());
  EXPECT_EQ(no_match.rc, 2);
  EXPECT_EQ(no_match.err, db_ + ": no match 5\n");
}

TEST_F(cli_test, export_writes_what_the_library_exports) {
  const CommandRun csv = kickscope(dir_, "export --db " + db_ + " --table shots --format csv");
  EXPECT_EQ(csv.rc, 0);
  EXPECT_EQ(csv.err, "");
  EXPECT_EQ(csv.out, *export_table(db_, "shots", ExportFormat::kCsv));
  const fs::path file = dir_ / "starts.json";
  const CommandRun json =
      kickscope(dir_, "export --db " + db_ + " --table attack_starts --format json --match 1 --out " + file.string());
  EXPECT_EQ(json.rc, 0);
  EXPECT_EQ(json.out, "");
  EXPECT_EQ(slurp(file), *export_table(db_, "attack_starts", ExportFormat::kJson, 1));
  const CommandRun bad = kickscope(dir_, "export --db " + db_ + " --table kicks");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_EQ(
      bad.err,
      "kickscope export: table: unknown 'kicks' (shots, passes, possessions, attack_starts, offside, velocity)\n");
}

}  // namespace
}  // namespace kickscope::reports
