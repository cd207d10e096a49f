// Report figures read back as pixels: markers where the shots were, field lines where the geometry says,
// determinism, the velocity note, and the error texts.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "fixture.h"
#include "kickscope/analyzer/sqlite.h"
#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/reports/field_view.h"
#include "kickscope/reports/image_io.h"
#include "kickscope/reports/report.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;

class report_test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "matches.db").string();
    fixture::write_sample_db(db_);
  }
  ReportFiles write(const std::string& sub) {
    auto files = write_report({db_, std::nullopt, (dir_ / sub).string()});
    EXPECT_TRUE(files.ok()) << files.error().message;
    return files.ok() ? *files : ReportFiles{};
  }
  cv::Mat image(const std::string& sub, const std::string& name) {
    auto img = reports::read_image((dir_ / sub / name).string());
    EXPECT_TRUE(img) << name << ": " << (img ? "" : img.error().message);
    return img ? *img : cv::Mat();
  }
  fs::path dir_;
  std::string db_;
};

/// BGR at a pixel.
cv::Vec3b at(const cv::Mat& img, Pixel p) {
  return img.at<cv::Vec3b>(p.y, p.x);
}

/// Every channel within `tol` of the expected BGR.
::testing::AssertionResult near_color(const cv::Mat& img, Pixel p, cv::Vec3b want, int tol = 6) {
  const cv::Vec3b got = at(img, p);
  for (int c = 0; c < 3; ++c) {
    if (std::abs(int{got[c]} - int{want[c]}) > tol) {
      return ::testing::AssertionFailure()
             << "pixel (" << p.x << ", " << p.y << ") is BGR(" << int{got[0]} << ", " << int{got[1]} << ", "
             << int{got[2]} << "), want BGR(" << int{want[0]} << ", " << int{want[1]} << ", " << int{want[2]} << ")";
    }
  }
  return ::testing::AssertionSuccess();
}

const cv::Vec3b kGrassBgr(46, 125, 50);
const cv::Vec3b kWhiteBgr(255, 255, 255);
const cv::Vec3b kBlueBgr(220, 110, 20);
const cv::Vec3b kYellowBgr(0, 215, 255);
const cv::Vec3b kGoalRedBgr(50, 40, 230);
const cv::Vec3b kOrangeBgr(0, 140, 255);

TEST(field_view_test, division_b_at_1600_px) {
  const FieldView v = make_field_view(ssl_2024::division_b());
  // Inside the walls 9 + 2 * 0.7 = 10.4 m across 1600 - 2 * 24 px.
  EXPECT_NEAR(v.px_per_m, 1552.0 / 10.4, 1e-9);
  EXPECT_EQ(v.to_px({0.0, 0.0}), (Pixel{800, 96 + (1104 + 48) / 2}));
  EXPECT_EQ(v.to_px({4.5, 0.0}).x, 800 + 672);            // goal line: 4.5 m * 149.23 px/m = 671.5 px
  EXPECT_EQ(v.to_px({0.0, 3.0}).y, 672 - 448);            // touch line: 3.0 m * 149.23 px/m = 447.7 px
  EXPECT_EQ(v.to_px({-5.2, 3.7}), (Pixel{24, 96 + 24}));  // the wall corner sits at the margins
  EXPECT_EQ(v.height_px, 96 + 1104 + 48 + 120);
}

TEST_F(report_test, reading_leaves_the_database_file_as_it_was_and_no_wal_files_behind) {
  {
    auto db = analysis::Connection::open(db_, analysis::OpenMode::kReadWriteCreate);
    ASSERT_TRUE(db.ok()) << db.error().message;
    ASSERT_TRUE(db->exec("PRAGMA journal_mode=WAL").ok());
  }
  auto bytes = [&] {
    std::ifstream in(db_, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  };
  const std::string before = bytes();
  write("out");
  EXPECT_EQ(bytes(), before);
  EXPECT_FALSE(fs::exists(db_ + "-wal"));
  EXPECT_FALSE(fs::exists(db_ + "-shm"));
}

TEST_F(report_test, shot_markers_paint_their_kick_positions) {
  write("out");
  const cv::Mat img = image("out", "match1_shot_map.png");
  const FieldView v = make_field_view(ssl_2024::division_b());
  ASSERT_EQ(img.cols, v.width_px);
  ASSERT_EQ(img.rows, v.height_px);
  // Goal (blue, from (3.5, 0.5)): a red star inside a blue ring.
  const Pixel goal = v.to_px({3.5, 0.5});
  EXPECT_TRUE(near_color(img, goal, kGoalRedBgr));
  EXPECT_TRUE(near_color(img, {goal.x, goal.y + 17}, kBlueBgr));
  // Saved (yellow, from (-3.0, -1.0)): orange centre in a yellow ring.
  const Pixel saved = v.to_px({-3.0, -1.0});
  EXPECT_TRUE(near_color(img, saved, kOrangeBgr));
  EXPECT_TRUE(near_color(img, {saved.x + 10, saved.y}, kYellowBgr));
  // Missed (blue): white centre; blocked (yellow): grey centre.
  EXPECT_TRUE(near_color(img, v.to_px({2.0, 2.2}), kWhiteBgr));
  EXPECT_TRUE(near_color(img, v.to_px({-1.0, 1.5}), cv::Vec3b(170, 170, 170)));
  // The saved shot's path: on the segment towards where the ball stopped, (-4.3, -0.2).
  EXPECT_TRUE(near_color(img, v.to_px({-3.65, -0.6}), kOrangeBgr, 40));
  // The blocked shot's path ends at the blocking robot's touch, (-1.2, 1.425), not where the ball went on to.
  const cv::Vec3b grey(170, 170, 170);
  EXPECT_TRUE(near_color(img, v.to_px({-1.15, 1.44375}), grey, 40));
  EXPECT_TRUE(near_color(img, v.to_px({-1.5, 1.3125}), kGrassBgr));
}

TEST_F(report_test, field_lines_sit_where_the_geometry_says) {
  write("out");
  const cv::Mat img = image("out", "match1_shot_map.png");
  const FieldView v = make_field_view(ssl_2024::division_b());
  EXPECT_TRUE(near_color(img, v.to_px({0.0, -1.5}), kWhiteBgr));               // halfway line
  EXPECT_TRUE(near_color(img, v.to_px({-4.5, -2.0}), kWhiteBgr));              // goal line
  EXPECT_TRUE(near_color(img, v.to_px({2.5, 3.0}), kWhiteBgr));                // touch line
  EXPECT_TRUE(near_color(img, v.to_px({3.5, -0.7}), kWhiteBgr));               // defense area front, 1.0 m deep
  EXPECT_TRUE(near_color(img, v.to_px({4.0, -1.0}), kWhiteBgr));               // defense area side, 2.0 m wide
  EXPECT_TRUE(near_color(img, v.to_px({0.5, 0.0}), kWhiteBgr));                // centre circle, radius 0.5 m
  EXPECT_TRUE(near_color(img, v.to_px({-4.59, 0.0}), cv::Vec3b(30, 30, 30)));  // inside the goal, 0.18 m deep
  EXPECT_TRUE(near_color(img, v.to_px({1.0, -1.5}), kGrassBgr));               // plain grass
  EXPECT_TRUE(near_color(img, v.to_px({-5.0, -3.5}), kGrassBgr));              // the boundary strip
  EXPECT_TRUE(near_color(img, {5, 5}, kWhiteBgr));                             // title band background
  // The attacking-third boundary at x = 1.5 m is dashed: light dashes and grass gaps along it.
  const int col = v.to_px({1.5, 0.0}).x;
  int dash = 0, grass = 0;
  for (int y = v.to_px({0.0, 2.9}).y; y <= v.to_px({0.0, -2.9}).y; ++y) {
    const cv::Vec3b c = img.at<cv::Vec3b>(y, col);
    if (c[0] > 200 && c[1] > 200 && c[2] > 200) ++dash;
    if (c == kGrassBgr) ++grass;
  }
  EXPECT_GT(dash, 300);
  EXPECT_GT(grass, 200);
}

TEST_F(report_test, attack_starts_offside_lines_and_heatmap) {
  write("out");
  const FieldView v = make_field_view(ssl_2024::division_b());
  const cv::Mat blue = image("out", "match1_attack_starts_blue.png");
  EXPECT_TRUE(near_color(blue, v.to_px({-1.0, -2.0}), kBlueBgr));
  EXPECT_TRUE(near_color(blue, v.to_px({1.0, 2.0}), kGrassBgr));  // yellow's start is not on blue's map
  const cv::Mat yellow = image("out", "match1_attack_starts_yellow.png");
  EXPECT_TRUE(near_color(yellow, v.to_px({1.0, 2.0}), kYellowBgr));
  // Blue's line at 2.0 m is drawn in front of the right goal, yellow's at 1.0 m in front of the left one.
  const cv::Mat off = image("out", "match1_offside_lines.png");
  EXPECT_TRUE(near_color(off, v.to_px({2.0, -1.0}), kBlueBgr));
  EXPECT_TRUE(near_color(off, v.to_px({-1.0, -1.0}), kYellowBgr));
  // The ball rested 20 s in the cell of (-2, -2), the brightest colour; it never was at (0, 2.5).
  const cv::Mat heat = image("out", "match1_ball_heatmap.png");
  const cv::Vec3b hot = at(heat, v.to_px({-2.1, -2.1}));
  EXPECT_GT(int{hot[2]}, 200) << "the hottest cell is bright";
  EXPECT_TRUE(near_color(heat, v.to_px({0.1, 2.4}), kGrassBgr));
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(report_test, same_database_same_bytes) {
  const ReportFiles a = write("a");
  const ReportFiles b = write("b");
  ASSERT_EQ(a.images.size(), 8u);
  ASSERT_EQ(a.images.size(), b.images.size());
  for (size_t i = 0; i < a.images.size(); ++i) {
    EXPECT_EQ(fs::path(a.images[i]).filename(), fs::path(b.images[i]).filename());
    EXPECT_EQ(read_text(a.images[i]), read_text(b.images[i])) << a.images[i];
  }
  EXPECT_EQ(read_text(a.index_html), read_text(b.index_html));
}

TEST_F(report_test, index_lists_every_image_and_the_missing_velocity_figures) {
  const ReportFiles f = write("out");
  const std::string html = read_text(f.index_html);
  for (const auto& img : f.images) {
    EXPECT_NE(html.find("<img src=\"" + fs::path(img).filename().string() + "\""), std::string::npos) << img;
  }
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_EQ(f.notes[0],
            "Match 1: no velocity time-series figures: the database has no velocity table (velocity-tracking analysis "
            "not run)");
  EXPECT_NE(html.find(f.notes[0]), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">1</td>"), std::string::npos);  // Beta's goal in the summary table
  EXPECT_EQ(html.find("http"), std::string::npos) << "no external assets";
}

TEST_F(report_test, velocity_figures_from_a_velocity_table) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->exec("CREATE TABLE velocity_samples (match_id INTEGER, team TEXT, robot_id INTEGER, t_s REAL, "
                         "cmd_vx_mps REAL, meas_vx_mps REAL, cmd_omega_radps REAL, meas_omega_radps REAL)")
                    .ok());
    std::string sql = "INSERT INTO velocity_samples VALUES ";
    for (int i = 0; i < 100; ++i) {
      const double t = 0.01 * i, cmd = t < 0.5 ? 2.0 * t : 1.0;
      sql += (i ? "," : "") + std::string("(1, 'blue', 4, ") + std::to_string(1000.0 + t) + ", " + std::to_string(cmd) +
             ", " + std::to_string(0.9 * cmd) + ", 0.0, NULL)";
    }
    ASSERT_TRUE(db->exec(sql).ok());
  }
  const ReportFiles f = write("out");
  EXPECT_TRUE(f.notes.empty());
  ASSERT_EQ(f.images.size(), 9u);
  EXPECT_EQ(fs::path(f.images.back()).filename(), "match1_velocity_blue_4.png");
  const cv::Mat img = image("out", "match1_velocity_blue_4.png");
  EXPECT_EQ(img.cols, 1600);
}

TEST_F(report_test, velocity_metrics_from_the_velocity_analysis) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(analysis::ensure_velocity_tables(*db).ok());
    ASSERT_TRUE(db->exec("INSERT INTO velocity_tracking (match_id, team, robot_id, reference, signal, axis, samples, "
                         "rmse, max_abs_error, latency_s, peak_correlation, rmse_aligned) VALUES "
                         "(1, 'blue', 2, 'command', 'vision', 'forward', 500, 0.12, 0.4, 0.04, 0.9, 0.05), "
                         "(1, 'blue', 2, 'command', 'vision', 'angular', 500, 0.3, 0.9, NULL, NULL, 0.3)")
                    .ok());
  }
  const ReportFiles f = write("out");
  ASSERT_EQ(f.images.size(), 9u);
  EXPECT_EQ(fs::path(f.images.back()).filename(), "match1_velocity_tracking.png");
  const std::string html = read_text(f.index_html);
  EXPECT_NE(html.find("<td class=\"n\">0.120</td><td class=\"n\">0.400</td><td class=\"n\">40</td>"),
            std::string::npos);
  ASSERT_EQ(f.notes.size(), 1u);  // metrics, but still no time series
  EXPECT_EQ(f.notes[0],
            "Match 1: no velocity time-series figures: the database has no velocity time series (a velocity_* table "
            "with match_id, robot_id, t_s and cmd_<axis> columns)");
}

TEST_F(report_test, every_match_or_one) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    analysis::MatchResult second = fixture::sample_match();
    second.info.yellow_name = "Gamma";
    auto id = db->store(analysis::MatchSource{"second.log.gz", "ffff", "test"}, second);
    ASSERT_TRUE(id.ok()) << id.error().message;
    ASSERT_EQ(*id, 2);
  }
  const ReportFiles all = write("all");
  ASSERT_EQ(all.images.size(), 16u);
  EXPECT_EQ(fs::path(all.images[8]).filename(), "match2_shot_map.png");
  const std::string html = read_text(all.index_html);
  EXPECT_NE(html.find("<a href=\"#match2\">Match 2: Gamma 0:1 Beta</a>"), std::string::npos);
  auto one = write_report({db_, 2, (dir_ / "one").string()});
  ASSERT_TRUE(one.ok()) << one.error().message;
  ASSERT_EQ(one->images.size(), 8u);
  EXPECT_EQ(fs::path(one->images[0]).filename(), "match2_shot_map.png");
  EXPECT_FALSE(fs::exists(dir_ / "one" / "match1_shot_map.png"));
}

TEST_F(report_test, the_logs_own_geometry_when_stored) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->exec("ALTER TABLE matches ADD COLUMN field_length_m REAL; ALTER TABLE matches ADD COLUMN "
                         "field_width_m REAL; ALTER TABLE matches ADD COLUMN goal_width_m REAL; UPDATE matches SET "
                         "field_length_m = 10.0, field_width_m = 7.0, goal_width_m = 1.2")
                    .ok());
  }
  write("out");
  const cv::Mat img = image("out", "match1_shot_map.png");
  FieldGeometry field = ssl_2024::division_b();
  field.length_m = 10.0;
  field.width_m = 7.0;
  field.goal_width_m = 1.2;
  field.boundary_goal_line_m = field.boundary_width_m;
  const FieldView v = make_field_view(field);
  ASSERT_EQ(img.rows, v.height_px);
  EXPECT_TRUE(near_color(img, v.to_px({-5.0, -2.0}), kWhiteBgr));               // goal line at 5.0 m
  EXPECT_TRUE(near_color(img, v.to_px({1.0, 3.5}), kWhiteBgr));                 // touch line at 3.5 m
  EXPECT_TRUE(near_color(img, v.to_px({-5.09, 0.55}), cv::Vec3b(30, 30, 30)));  // 1.2 m goal
}

TEST_F(report_test, rcj_field) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->exec("UPDATE matches SET division = 'rcj'").ok());
  }
  write("out");
  const cv::Mat img = image("out", "match1_attack_starts_blue.png");
  const FieldView v = make_field_view(rcj_2024::soccer_field());
  ASSERT_EQ(img.rows, v.height_px);
  const Rect play = v.field.playing_area();
  EXPECT_TRUE(near_color(img, v.to_px({play.min_m.x(), 0.8 * play.min_m.y()}), kWhiteBgr));
  EXPECT_TRUE(near_color(img, v.to_px({0.0, 0.7 * play.max_m.y()}), kWhiteBgr));
}

TEST_F(report_test, absent_event_tables_leave_empty_figures_and_a_note) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->exec("DROP TABLE offside_samples").ok());
  }
  const ReportFiles f = write("out");
  ASSERT_EQ(f.images.size(), 8u);
  ASSERT_EQ(f.notes.size(), 2u);
  EXPECT_EQ(f.notes[0], "Match 1: the database has no table offside_samples");
  const std::string html = read_text(f.index_html);
  EXPECT_NE(html.find(f.notes[0]), std::string::npos);
}

TEST_F(report_test, a_missing_column_is_an_error) {
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok());
    ASSERT_TRUE(db->exec("DROP INDEX shots_team_zone; ALTER TABLE shots DROP COLUMN zone").ok());
  }
  auto f = write_report({db_, std::nullopt, (dir_ / "out").string()});
  ASSERT_FALSE(f.ok());
  EXPECT_EQ(f.error().message, db_ + ": table shots has no column zone");
}

TEST_F(report_test, errors) {
  auto missing = write_report({(dir_ / "nope.db").string(), std::nullopt, (dir_ / "out").string()});
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, (dir_ / "nope.db").string() + ": no such database");
  auto no_match = write_report({db_, 7, (dir_ / "out").string()});
  ASSERT_FALSE(no_match.ok());
  EXPECT_EQ(no_match.error().message, db_ + ": no match 7");
  const fs::path not_db = dir_ / "text.db";
  std::ofstream(not_db) << "this is not a database, just text that is long enough to fill a header page\n";
  auto bad = write_report({not_db.string(), std::nullopt, (dir_ / "out").string()});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, not_db.string() + ": sqlite: file is not a database");
}

TEST_F(report_test, progress_counts_every_image) {
  std::vector<std::pair<size_t, size_t>> calls;
  auto f = write_report({db_, 1, (dir_ / "out").string()},
                        [&](size_t done, size_t total) { calls.emplace_back(done, total); });
  ASSERT_TRUE(f.ok());
  ASSERT_EQ(calls.size(), 8u);
  EXPECT_EQ(calls.front(), (std::pair<size_t, size_t>{1, 8}));
  EXPECT_EQ(calls.back(), (std::pair<size_t, size_t>{8, 8}));
}

}  // namespace
}  // namespace kickscope::reports
