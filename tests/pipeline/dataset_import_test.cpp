// The real RobôCIn vs TIGERs dataset through the command line: imported as one match, analysed, velocity-tracked
// and reported; and the same windows with the team colours swapped give the same events with the teams swapped
// (the commanding team is found from the data, not assumed).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/run.h"
#include "support/sanitized.h"
#include "support/sql_rows.h"
#include "support/temp_dir.h"

namespace kickscope::pipeline {
namespace {

using kickscope::testing::sql_rows;

namespace fs = std::filesystem;

const fs::path kDataset = fs::path(KICKSCOPE_SHARED_DIR) / "data" / "real" / "robocin-div-a" / "robocin-vs-tigers";

long long count(const std::string& db_path, const std::string& sql) {
  return std::stoll(sql_rows(db_path, sql).at(0));
}

TEST(dataset_import, the_real_dataset_is_imported_analysed_and_reported_from_the_command_line) {
  if (!fs::exists(kDataset)) GTEST_SKIP() << "real data not available: " << kDataset;
  kickscope::testing::TempDir dir;
  const std::string db = dir.file("real.db");
  const auto imported = kickscope::testing::run_kickscope("import '" + kDataset.string() + "' --db '" + db + "'");
  ASSERT_EQ(imported.exit_code, 0) << imported.err;
  EXPECT_NE(imported.out.find("commands for the yellow robots, in the robot frame"), std::string::npos) << imported.out;
  EXPECT_NE(imported.out.find(": match 1: "), std::string::npos) << imported.out;
  EXPECT_GT(count(db, "SELECT count(*) FROM kicks"), 100);
  EXPECT_GT(count(db, "SELECT count(*) FROM passes"), 30);
  // Times are the dataset's own.
  EXPECT_LT(count(db, "SELECT CAST(min(t_s) AS INTEGER) FROM kicks"), 60);
  // Velocity tracking of the commanding team's robots, none of the other team's.
  EXPECT_GE(count(db, "SELECT count(DISTINCT robot_id) FROM velocity_tracking WHERE team = 'yellow'"), 6);
  EXPECT_EQ(count(db, "SELECT count(*) FROM velocity_tracking WHERE team = 'blue'"), 0);
  EXPECT_GT(count(db, "SELECT count(*) FROM robot_commands WHERE team = 'yellow'"), 100000);
  // The referee statistics count the covered time only (about 15 of the recording's 45 minutes).
  const auto covered = count(db, "SELECT CAST(duration_s AS INTEGER) FROM referee_match");
  EXPECT_GT(covered, 600);
  EXPECT_LT(covered, 1200);

  for (const char* command : {"analyze --db", "velocity --db"}) {
    const auto r = kickscope::testing::run_kickscope(std::string(command) + " '" + db + "'");
    EXPECT_EQ(r.exit_code, 0) << command << ": " << r.err;
  }
  const auto report = kickscope::testing::run_kickscope("report --db '" + db + "' --out '" + dir.file("r") + "'");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  for (const char* figure :
       {"index.html", "match1_shot_map.png", "match1_velocity_tracking.png", "match1_phases.png"}) {
    EXPECT_TRUE(fs::exists(dir.file("r") + "/" + figure)) << figure;
  }
}

/// Copies the first `windows` windows of the dataset, with the robots' team labels swapped when `swap`.
void copy_windows(const fs::path& to, int windows, bool swap) {
  fs::create_directories(to);
  for (int n = 0; n < windows; ++n) {
    for (const char* kind : {"raw_ball", "raw_robots", "referee", "commands"}) {
      const std::string name = "kickEvent" + std::to_string(n) + "_" + kind + ".csv";
      std::ifstream in(kDataset / name);
      std::ofstream out(to / name);
      for (std::string line; std::getline(in, line);) {
        if (swap) {
          if (auto p = line.find("robots_yellow"); p != std::string::npos) {
            line.replace(p, 13, "robots_blue");
          } else if (p = line.find("robots_blue"); p != std::string::npos) {
            line.replace(p, 11, "robots_yellow");
          }
        }
        out << line << "\n";
      }
    }
  }
}

TEST(dataset_import, swapping_the_colours_swaps_the_teams_of_every_event) {
  if (!fs::exists(kDataset)) GTEST_SKIP() << "real data not available: " << kDataset;
  // A property of the analysis; under the sanitizers the other test runs the same import path on the whole set.
  if (kickscope::testing::kSanitized) GTEST_SKIP() << "a property of the analysis: the normal build runs it";
  kickscope::testing::TempDir dir;
  copy_windows(dir.file("as_recorded"), 30, false);
  copy_windows(dir.file("swapped"), 30, true);
  for (const char* name : {"as_recorded", "swapped"}) {
    const auto r =
        kickscope::testing::run_kickscope("import '" + dir.file(name) + "' --db '" + dir.file(name) + ".db'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const std::string colour = std::string(name) == "swapped" ? "blue" : "yellow";
    EXPECT_NE(r.out.find("commands for the " + colour + " robots, in the robot frame"), std::string::npos) << r.out;
  }
  const std::string a = dir.file("as_recorded.db"), b = dir.file("swapped.db");
  const std::string swap_team = "CASE team WHEN 'yellow' THEN 'blue' WHEN 'blue' THEN 'yellow' ELSE team END";
  for (const std::string table : {"kicks", "passes", "shots", "possessions"}) {
    const std::string t = table == "possessions" ? "t_start_s" : table == "passes" ? "kick_idx" : "t_s";
    const std::string cols = "printf('%.6f', " + t + ")" + (table == "kicks" ? ", robot_id" : "") +
                             (table == "passes" ? ", kicker_id, outcome" : "");
    const auto original = sql_rows(a, "SELECT " + cols + ", " + swap_team + " FROM " + table + " ORDER BY " + t);
    const auto swapped = sql_rows(b, "SELECT " + cols + ", team FROM " + table + " ORDER BY " + t);
    EXPECT_GT(original.size(), 3u) << table;
    EXPECT_EQ(original, swapped) << table;
  }
  const std::string metrics = "SELECT robot_id, axis, printf('%.9f|%.9f', rmse, latency_s) FROM velocity_tracking";
  EXPECT_EQ(sql_rows(a, metrics + " WHERE team = 'yellow' ORDER BY 1, 2"),
            sql_rows(b, metrics + " WHERE team = 'blue' ORDER BY 1, 2"));
}

}  // namespace
}  // namespace kickscope::pipeline
