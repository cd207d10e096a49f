// `kickscope report` into a folder that holds a previous report: a report that fails half-way leaves the previous
// report's files byte for byte and no temporary file; one that succeeds replaces them.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fixture.h"
#include "kickscope/analyzer/sqlite.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;
using kickscope::testing::read_bytes;
using kickscope::testing::run_kickscope;
using kickscope::testing::TempDir;

/// Every entry of `dir` by name: a file's bytes, or "<folder>" for a folder.
std::map<std::string, std::vector<uint8_t>> contents(const fs::path& dir) {
  std::map<std::string, std::vector<uint8_t>> out;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string folder = "<folder>";
    out[e.path().filename().string()] =
        e.is_directory() ? std::vector<uint8_t>(folder.begin(), folder.end()) : read_bytes(e.path().string());
  }
  return out;
}

TEST(report_atomic_test, a_failed_report_leaves_the_previous_one_and_no_temporary_file) {
  TempDir dir;
  const std::string db = dir.file("m.db");
  fixture::write_sample_db(db);
  const fs::path out = dir.file("report");
  const std::string report = "report --db '" + db + "' --out '" + out.string() + "'";
  auto first = run_kickscope(report);
  ASSERT_EQ(first.exit_code, 0) << first.err;

  // The match changed (its shots mirrored: another shot map), and a folder where a later figure goes.
  {
    auto conn = analysis::Connection::open(db, analysis::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(conn.ok()) << conn.error().message;
    ASSERT_TRUE(conn->exec("UPDATE shots SET x_m = -x_m, y_m = -y_m").ok());
  }
  const fs::path blocked = out / "match1_possession.png";
  ASSERT_TRUE(fs::remove(blocked));
  fs::create_directory(blocked);
  const auto previous = contents(out);
  ASSERT_TRUE(previous.count("match1_shot_map.png"));
  ASSERT_TRUE(previous.count("index.html"));

  auto failed = run_kickscope(report);
  EXPECT_NE(failed.exit_code, 0);
  EXPECT_EQ(failed.err, blocked.string() + ": cannot write: a folder of that name is in the way\n");
  EXPECT_TRUE(contents(out) == previous) << "the previous report's files were changed, or temporaries left";

  // Without the folder in the way the report replaces the previous one, and leaves no temporary file either.
  fs::remove(blocked);
  auto second = run_kickscope(report);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  const auto now = contents(out);
  EXPECT_NE(now.at("match1_shot_map.png"), previous.at("match1_shot_map.png"));
  EXPECT_TRUE(fs::is_regular_file(blocked));
  for (const auto& [name, bytes] : now) {
    EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
    EXPECT_TRUE(previous.count(name)) << name;
  }
}

}  // namespace
}  // namespace kickscope::reports
