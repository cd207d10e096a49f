// CSV tracking import: column mapping, units, frame merging, file:line errors, and the real RobôCIn export.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kickscope/importers/csv_tracking.h"

namespace kickscope::csv {
namespace {

namespace fs = std::filesystem;

class csv_tracking_test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "csv_tracking" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

TEST_F(csv_tracking_test, merges_ball_and_robot_rows_by_time) {
  const auto ball = write("ball.csv", "timestamp,position_x,position_y\n1.5,100,-200\n1.5,900,900\n1.6,110,-210\n");
  const auto robots = write("robots.csv",
                            "timestamp,team,robot_id,position_x,position_y,position_w\n"
                            "1.5,robots_blue,3,1000,500,0.5\n"
                            "1.5,robots_yellow,1,-1000,0,-3.0\n"
                            "1.7,robots_blue,3,1010,500,0.6\n");
  auto frames = read_tracking_csv(ball, robots);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames->size(), 3u);
  const DetectionFrame& f0 = (*frames)[0];
  EXPECT_DOUBLE_EQ(f0.t_capture_s, 1.5);
  ASSERT_EQ(f0.balls.size(), 2u);
  EXPECT_DOUBLE_EQ(f0.balls[0].pos_m.x(), 0.1);
  EXPECT_DOUBLE_EQ(f0.balls[0].pos_m.y(), -0.2);
  EXPECT_DOUBLE_EQ(f0.balls[0].confidence, 1.0);
  ASSERT_EQ(f0.robots.size(), 2u);
  EXPECT_EQ(f0.robots[0].team, TeamColor::kBlue);
  EXPECT_EQ(f0.robots[0].id, 3u);
  EXPECT_DOUBLE_EQ(*f0.robots[0].orientation_rad, 0.5);
  EXPECT_EQ(f0.robots[1].team, TeamColor::kYellow);
  EXPECT_EQ((*frames)[1].balls.size(), 1u);
  EXPECT_TRUE((*frames)[1].robots.empty());
  EXPECT_TRUE((*frames)[2].balls.empty());
  EXPECT_EQ((*frames)[2].robots.size(), 1u);
}

TEST_F(csv_tracking_test, column_mapping_and_units) {
  const auto ball = write("ball.csv", "t_ms,cam,bx,by,conf\n1500,1,1.0,2.0,0.5\n1500,2,1.1,2.0,0.7\n");
  CsvOptions o;
  o.ball.time = "t_ms";
  o.ball.x = "bx";
  o.ball.y = "by";
  o.ball.camera = "cam";
  o.ball.confidence = "conf";
  o.length_to_m = 1.0;
  o.time_to_s = 1e-3;
  auto frames = read_tracking_csv(ball, "", o);
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  ASSERT_EQ(frames->size(), 2u);  // one per camera
  EXPECT_EQ((*frames)[0].camera_id, 1u);
  EXPECT_EQ((*frames)[1].camera_id, 2u);
  EXPECT_DOUBLE_EQ((*frames)[0].t_capture_s, 1.5);
  EXPECT_DOUBLE_EQ((*frames)[0].balls[0].pos_m.x(), 1.0);
  EXPECT_DOUBLE_EQ((*frames)[1].balls[0].confidence, 0.7);
}

TEST_F(csv_tracking_test, errors_name_file_and_line) {
  const auto missing_col = write("a.csv", "timestamp,position_x\n1,2\n");
  auto r = read_tracking_csv(missing_col, "");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, missing_col + ":1: no column 'position_y'");

  const auto bad_number = write("b.csv", "timestamp,position_x,position_y\n1,2,3\n2,abc,3\n");
  r = read_tracking_csv(bad_number, "");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, bad_number + ":3: column 'position_x': not a number: 'abc'");

  const auto short_row = write("c.csv", "timestamp,position_x,position_y\n1,2\n");
  r = read_tracking_csv(short_row, "");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, short_row + ":2: expected 3 fields, found 2");

  const auto ball = write("ok.csv", "timestamp,position_x,position_y\n1,2,3\n");
  const auto bad_team = write("r.csv", "timestamp,team,robot_id,position_x,position_y,position_w\n1,allies,3,0,0,0\n");
  r = read_tracking_csv(ball, bad_team);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            bad_team + ":2: column 'team': unknown team 'allies' (expected 'robots_yellow' or 'robots_blue')");

  const auto bad_id =
      write("i.csv", "timestamp,team,robot_id,position_x,position_y,position_w\n1,robots_blue,-1,0,0,0\n");
  r = read_tracking_csv(ball, bad_id);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, bad_id + ":2: column 'robot_id': not a robot id: '-1'");

  r = read_tracking_csv((dir_ / "none.csv").string(), "");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, (dir_ / "none.csv").string() + ":0: cannot open the file");

  const auto empty = write("e.csv", "");
  r = read_tracking_csv(empty, "");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, empty + ":1: empty file (no header)");
}

TEST_F(csv_tracking_test, reads_the_real_robocin_export) {
  const fs::path dir = fs::path(KICKSCOPE_SHARED_DIR) / "data" / "real" / "robocin-div-a" / "robocin-vs-tigers";
  if (!fs::exists(dir)) GTEST_SKIP() << "real data not available: " << dir;
  auto frames =
      read_tracking_csv((dir / "kickEvent0_raw_ball.csv").string(), (dir / "kickEvent0_raw_robots.csv").string());
  ASSERT_TRUE(frames.ok()) << frames.error().message;
  size_t balls = 0, robots = 0;
  for (const auto& f : *frames) {
    balls += f.balls.size();
    robots += f.robots.size();
    for (const auto& b : f.balls) EXPECT_LT(b.pos_m.norm(), 8.0);  // inside a Division A field and its boundary
  }
  EXPECT_EQ(balls, 328u);  // data rows of kickEvent0_raw_ball.csv
  EXPECT_GT(robots, 2000u);
}

}  // namespace
}  // namespace kickscope::csv
