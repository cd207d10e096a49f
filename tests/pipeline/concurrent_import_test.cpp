// Two `kickscope import` processes into one database at the same moment: both finish, and each match is stored
// once (the same log imported twice at once is one match), many times over.
#include <gtest/gtest.h>

#include <string>
#include <thread>
#include <vector>

#include "support/run.h"
#include "support/sanitized.h"
#include "support/sql_rows.h"
#include "support/temp_dir.h"

namespace kickscope::pipeline {
namespace {

using kickscope::testing::sql_rows;

TEST(concurrent_import, two_imports_into_one_database_at_once_store_each_match_once) {
  kickscope::testing::TempDir dir;
  std::vector<std::string> logs;
  for (int i = 0; i < 2; ++i) {
    logs.push_back(dir.file("m" + std::to_string(i) + ".log"));
    const auto r = kickscope::testing::run_kickscope("sim --division B --players 2 --duration 6 --seed " +
                                                     std::to_string(80 + i) + " --out '" + logs.back() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const int rounds = kickscope::testing::kSanitized ? 3 : 10;
  for (int round = 0; round < rounds; ++round) {
    for (const bool same : {false, true}) {
      SCOPED_TRACE("round " + std::to_string(round) + (same ? ", the same log" : ", different logs"));
      const std::string db = dir.file("r" + std::to_string(round) + (same ? "same" : "diff") + ".db");
      kickscope::testing::RunResult a, b;
      std::thread first([&] { a = kickscope::testing::run_kickscope("import '" + logs[0] + "' --db '" + db + "'"); });
      std::thread second(
          [&] { b = kickscope::testing::run_kickscope("import '" + logs[same ? 0 : 1] + "' --db '" + db + "'"); });
      first.join();
      second.join();
      EXPECT_EQ(a.exit_code, 0) << a.err;
      EXPECT_EQ(b.exit_code, 0) << b.err;
      EXPECT_EQ(sql_rows(db, "SELECT count(*) FROM matches"), std::vector<std::string>{same ? "1" : "2"});
      EXPECT_EQ(sql_rows(db, "SELECT count(DISTINCT file_name) FROM matches"),
                std::vector<std::string>{same ? "1" : "2"});
      // Every stored match is whole: its samples are there and belong to a match that exists.
      EXPECT_EQ(sql_rows(db, "SELECT count(*) FROM tracked_samples WHERE match_id NOT IN (SELECT id FROM matches)"),
                std::vector<std::string>{"0"});
      EXPECT_EQ(sql_rows(db, "SELECT count(*) FROM matches WHERE id NOT IN (SELECT match_id FROM tracked_samples)"),
                std::vector<std::string>{"0"});
    }
  }
}

}  // namespace
}  // namespace kickscope::pipeline
