// CSV datasets: overlapping windows read as one time axis (each row once, a gap where windows do not overlap),
// RobôCIn game states as referee commands, bad rows and missing columns named and left out, gzip read directly,
// and dataset files (JSON) with their errors.
#include "kickscope/importers/csv_dataset.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <string>
#include <vector>

#include "support/temp_dir.h"

namespace kickscope::csv {
namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

void write_gz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
}

/// Ball rows every 0.1 s from `from` to `to` (inclusive, in tenths of a second), x in mm = 10 * tenth.
std::string ball_rows(int from, int to) {
  std::string s = "timestamp,position_x,position_y\n";
  for (int k = from; k <= to; ++k) s += std::to_string(k / 10.0) + "," + std::to_string(10 * k) + ",0\n";
  return s;
}

struct Read {
  std::vector<DatasetRecord> records;
  std::vector<std::string> problems;
  double covered_s = 0.0;
};

Read read_all(const DatasetSpec& spec) {
  Read out;
  auto reader = DatasetReader::open(spec);
  EXPECT_TRUE(reader.ok()) << (reader.ok() ? "" : reader.error().message);
  if (!reader.ok()) return out;
  for (DatasetRecord r; reader->next(r);) out.records.push_back(r);
  out.problems = reader->problems();
  out.covered_s = reader->covered_s();
  return out;
}

DatasetSpec spec_for(const kickscope::testing::TempDir& dir) {
  auto spec = detect_preset(dir.path().string());
  EXPECT_TRUE(spec.has_value());
  return spec.value_or(DatasetSpec{});
}

TEST(csv_dataset, overlapping_windows_give_each_row_once_and_a_gap_where_they_do_not_overlap) {
  kickscope::testing::TempDir dir;
  write(dir.file("kickEvent0_raw_ball.csv"), ball_rows(10, 30));          // 1.0 .. 3.0 s
  write(dir.file("kickEvent1_raw_ball.csv"), ball_rows(20, 40));          // 2.0 .. 4.0 s: overlaps
  write_gz(dir.file("kickEvent2_raw_ball.csv.gz"), ball_rows(100, 110));  // 10.0 .. 11.0 s: after a gap
  const Read r = read_all(spec_for(dir));
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  std::vector<double> times;
  int gaps = 0;
  for (const auto& rec : r.records) {
    if (rec.kind == DatasetRecord::Kind::kGap) {
      ++gaps;
      EXPECT_NEAR(rec.gap_from_s, 4.0, 1e-9);
      EXPECT_NEAR(rec.t_s, 10.0, 1e-9);
      continue;
    }
    ASSERT_EQ(rec.kind, DatasetRecord::Kind::kDetection);
    ASSERT_EQ(rec.frame.balls.size(), 1u);
    EXPECT_NEAR(rec.frame.balls[0].pos_m.x(), 0.1 * rec.t_s, 1e-9);
    times.push_back(rec.t_s);
  }
  EXPECT_EQ(gaps, 1);
  ASSERT_EQ(times.size(), 31u + 11u);  // 1.0 .. 4.0 once, 10.0 .. 11.0
  for (size_t i = 1; i < times.size(); ++i) EXPECT_LT(times[i - 1], times[i]);
  EXPECT_NEAR(r.covered_s, 3.0 + 1.0, 1e-9);
}

TEST(csv_dataset, robots_and_ball_of_one_time_make_one_frame_and_states_become_commands) {
  kickscope::testing::TempDir dir;
  write(dir.file("kickEvent0_raw_ball.csv"), "timestamp,position_x,position_y\n1.0,100,200\n1.1,110,200\n");
  write(dir.file("kickEvent0_raw_robots.csv"),
        "timestamp,team,robot_id,position_x,position_y,position_w\n1.0,robots_blue,3,-1000,0,3.1\n"
        "1.0,robots_yellow,1,1000,0,0.5\n1.1,robots_yellow,1,1010,0,0.5\n");
  write(dir.file("kickEvent0_referee.csv"),
        "timestamp,game_state_name\n1.0,Stop\n1.05,BallPlacementEnemy\n1.1,BallPlacementEnemy\n");
  const Read r = read_all(spec_for(dir));
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  ASSERT_EQ(r.records.size(), 5u);
  EXPECT_EQ(r.records[0].kind, DatasetRecord::Kind::kDetection);
  ASSERT_EQ(r.records[0].frame.robots.size(), 2u);
  EXPECT_EQ(r.records[0].frame.robots[0].team, TeamColor::kYellow);  // yellow before blue
  EXPECT_NEAR(r.records[0].frame.robots[0].pos_m.x(), 1.0, 1e-12);
  EXPECT_EQ(r.records[1].kind, DatasetRecord::Kind::kReferee);
  EXPECT_EQ(r.records[1].referee.command, Command::kStop);
  EXPECT_EQ(r.records[2].referee.command, Command::kBallPlacementBlue);  // the ally is yellow
  EXPECT_EQ(r.records[2].referee.command_counter, r.records[1].referee.command_counter + 1);
  EXPECT_EQ(r.records[3].kind, DatasetRecord::Kind::kDetection);
  EXPECT_EQ(r.records[4].referee.command_counter, r.records[2].referee.command_counter);  // the same state
  EXPECT_EQ(r.records[4].referee.command_t_s, 1.05);
}

TEST(csv_dataset, bad_rows_and_missing_columns_are_named_and_the_rest_is_kept) {
  kickscope::testing::TempDir dir;
  write(dir.file("kickEvent0_raw_ball.csv"), "timestamp,position_x,position_y\n1.0,100,200\n1.1,abc,200\n1.2,5,5\n");
  write(dir.file("kickEvent0_raw_robots.csv"), "timestamp,team,robot_id,position_x\n1.0,robots_blue,3,0\n");
  write(dir.file("kickEvent0_commands.csv"), "timestamp,robot_id,move_x,move_y,move_w\n1.0,2,0.5,0,0\n1.1,2,0.5,0\n");
  const Read r = read_all(spec_for(dir));
  ASSERT_EQ(r.problems.size(), 3u);
  EXPECT_EQ(r.problems[0],
            dir.file("kickEvent0_raw_robots.csv") + ":1: no column 'position_y' (the robots file is left out)");
  EXPECT_EQ(r.problems[1], dir.file("kickEvent0_raw_ball.csv") + ":3: column 'position_x': not a number: 'abc'");
  EXPECT_EQ(r.problems[2], dir.file("kickEvent0_commands.csv") + ":3: expected 5 fields, found 4");
  size_t frames = 0, commands = 0;
  for (const auto& rec : r.records) {
    frames += rec.kind == DatasetRecord::Kind::kDetection ? 1 : 0;
    commands += rec.kind == DatasetRecord::Kind::kCommand ? 1 : 0;
  }
  EXPECT_EQ(frames, 2u);
  EXPECT_EQ(commands, 1u);
}

TEST(csv_dataset, a_folder_without_tracking_files_is_an_error_naming_it) {
  kickscope::testing::TempDir dir;
  write(dir.file("kickEvent0_raw_ball.csv"), "timestamp,position_x,position_y\n");
  auto reader = DatasetReader::open(spec_for(dir));
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.error().message.find(dir.path().string() + ": no tracking file"), std::string::npos)
      << reader.error().message;
}

TEST(csv_dataset, game_states_map_to_the_commands_of_the_right_team) {
  EXPECT_EQ(command_of_state("GameRunning", TeamColor::kYellow), Command::kNormalStart);
  EXPECT_EQ(command_of_state("Halt", TeamColor::kBlue), Command::kHalt);
  EXPECT_EQ(command_of_state("DirectAlly", TeamColor::kBlue), Command::kDirectFreeBlue);
  EXPECT_EQ(command_of_state("DefendFreeKick", TeamColor::kYellow), Command::kDirectFreeBlue);
  EXPECT_EQ(command_of_state("AttackKickOff", TeamColor::kYellow), Command::kPrepareKickoffYellow);
  EXPECT_EQ(command_of_state("DefendKickOff", TeamColor::kYellow), Command::kPrepareKickoffBlue);
  EXPECT_EQ(command_of_state("BallPlacementAlly", TeamColor::kBlue), Command::kBallPlacementBlue);
  EXPECT_EQ(command_of_state("AttackPenalty", TeamColor::kBlue), Command::kPreparePenaltyBlue);
  EXPECT_EQ(command_of_state("Dance", TeamColor::kYellow), std::nullopt);
}

TEST(csv_dataset, a_dataset_file_describes_another_layout) {
  kickscope::testing::TempDir dir;
  write(dir.file("track.csv"), "t_ms,bx,by\n1000,1.0,2.0\n1100,1.5,2.0\n");
  write(dir.file("set.json"), R"({"files": {"ball": "track.csv"}, "columns": {"time": "t_ms", "x": "bx", "y": "by"},
    "length_unit_m": 1.0, "time_unit_s": 0.001, "division": "ssl-div-b", "names": {"yellow": "Y", "blue": "B"}})");
  auto spec = load_dataset_spec(dir.file("set.json"));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->division, FieldKind::kSslDivisionB);
  EXPECT_EQ(spec->yellow_name, "Y");
  const Read r = read_all(*spec);
  ASSERT_EQ(r.records.size(), 2u);
  EXPECT_NEAR(r.records[1].t_s, 1.1, 1e-12);
  EXPECT_NEAR(r.records[1].frame.balls.at(0).pos_m.x(), 1.5, 1e-12);

  write(dir.file("bad.json"), R"({"files": {"ball": "a*b*.csv"}})");
  EXPECT_EQ(load_dataset_spec(dir.file("bad.json")).error().message,
            dir.file("bad.json") + ": files.ball: may hold one '*' (the window), not more");
  write(dir.file("bad2.json"), R"({"ally": "green"})");
  EXPECT_EQ(load_dataset_spec(dir.file("bad2.json")).error().message,
            dir.file("bad2.json") + ": ally: expected yellow, blue or auto, got 'green'");
  write(dir.file("bad3.json"), R"({"colums": {}})");
  EXPECT_EQ(load_dataset_spec(dir.file("bad3.json")).error().message, dir.file("bad3.json") + ": colums: unknown key");
}

}  // namespace
}  // namespace kickscope::csv
