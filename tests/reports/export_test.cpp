// Table export: CSV and JSON of the stored rows, the match filter, the velocity table choice, the error texts.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "fixture.h"
#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/reports/export.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;

class export_test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_export" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "matches.db").string();
    fixture::write_sample_db(db_);
  }
  std::string run(std::string_view table, ExportFormat format, std::optional<int64_t> match = std::nullopt) {
    auto out = export_table(db_, table, format, match);
    EXPECT_TRUE(out.ok()) << out.error().message;
    return out.ok() ? *out : std::string();
  }
  fs::path dir_;
  std::string db_;
};

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  for (size_t nl; (nl = text.find('\n', start)) != std::string::npos; start = nl + 1) {
    out.push_back(text.substr(start, nl - start));
  }
  return out;
}

TEST_F(export_test, shots_as_csv) {
  const auto rows = lines(run("shots", ExportFormat::kCsv));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0].rfind("match_id,shot_idx,kick_idx,team,robot_id,t_s,x_m,y_m,speed_mps,outcome,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[1].rfind("1,0,0,blue,3,1010.0,3.5,0.5,5.0,goal,", 0), 0u) << rows[1];
  EXPECT_EQ(rows[2].rfind("1,1,1,yellow,3,1030.0,-3.0,-1.0,5.0,saved,", 0), 0u) << rows[2];
}

TEST_F(export_test, json_keeps_types_and_nulls) {
  const auto shots = nlohmann::json::parse(run("shots", ExportFormat::kJson));
  ASSERT_EQ(shots.size(), 4u);
  EXPECT_EQ(shots[0]["team"], "blue");
  EXPECT_EQ(shots[0]["x_m"], 3.5);
  EXPECT_EQ(shots[3]["outcome"], "blocked");
  const auto starts = nlohmann::json::parse(run("attack_starts", ExportFormat::kJson));
  ASSERT_EQ(starts.size(), 2u);
  EXPECT_EQ(starts[1]["cause"], "free_kick");
  const auto poss = nlohmann::json::parse(run("possessions", ExportFormat::kJson));
  ASSERT_EQ(poss.size(), 2u);
  EXPECT_EQ(poss[0]["t_end_s"], 1025.0);
  EXPECT_EQ(nlohmann::json::parse(run("passes", ExportFormat::kJson)), nlohmann::json::array());
  EXPECT_EQ(lines(run("offside", ExportFormat::kCsv)).size(), 1u);  // header only
}

TEST_F(export_test, match_filter_and_csv_quoting) {
  auto db = analysis::MatchDatabase::open(db_);
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(db->exec("CREATE TABLE velocity_tracking (match_id INTEGER, robot_id INTEGER, axis TEXT, note TEXT, "
                       "rmse REAL); INSERT INTO velocity_tracking VALUES (2, 1, 'forward', 'a \"b\", c', 0.125), "
                       "(1, 4, 'left', NULL, 0.5)")
                  .ok());
  EXPECT_EQ(run("velocity", ExportFormat::kCsv),
            "match_id,robot_id,axis,note,rmse\n1,4,left,,0.5\n2,1,forward,\"a \"\"b\"\", c\",0.125\n");
  EXPECT_EQ(run("velocity", ExportFormat::kCsv, 2),
            "match_id,robot_id,axis,note,rmse\n2,1,forward,\"a \"\"b\"\", c\",0.125\n");
  EXPECT_EQ(lines(run("shots", ExportFormat::kCsv, 2)).size(), 1u);
}

TEST_F(export_test, velocity_means_the_velocity_analysis_metrics) {
  auto db = analysis::MatchDatabase::open(db_);
  ASSERT_TRUE(db.ok());
  ASSERT_TRUE(analysis::ensure_velocity_tables(*db).ok());
  ASSERT_TRUE(db->exec("INSERT INTO velocity_tracking (match_id, team, robot_id, reference, signal, axis, samples) "
                       "VALUES (1, 'blue', 2, 'command', 'vision', 'forward', 10)")
                  .ok());
  const auto rows = nlohmann::json::parse(run("velocity", ExportFormat::kJson));
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0]["signal"], "vision");
  EXPECT_EQ(rows[0]["rmse"], nullptr);
}

TEST_F(export_test, errors) {
  auto unknown = export_table(db_, "kicks", ExportFormat::kCsv);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().message,
            "table: unknown 'kicks' (shots, passes, possessions, attack_starts, offside, velocity)");
  auto no_velocity = export_table(db_, "velocity", ExportFormat::kJson);
  ASSERT_FALSE(no_velocity.ok());
  EXPECT_EQ(no_velocity.error().message, db_ + ": no velocity table (run the velocity analysis first)");
  auto missing = export_table((dir_ / "none.db").string(), "shots", ExportFormat::kCsv);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, (dir_ / "none.db").string() + ": no such database");
  auto format = parse_export_format("xml");
  ASSERT_FALSE(format.ok());
  EXPECT_EQ(format.error().message, "format: unknown 'xml' (csv, json)");
  EXPECT_EQ(*parse_export_format("json"), ExportFormat::kJson);
}

}  // namespace
}  // namespace kickscope::reports
