// The replay in index.html without a browser: its embedded data (frames thinned to the replay's rate, positions in
// mm, gaps kept, the match's field), its timeline entries, the data budget of a 10-minute 11 v 11 match, a match
// without tracked samples, and the page's order (summary, replay, figures, folded tables).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "fixture.h"
#include "kickscope/reports/report.h"

namespace kickscope::reports {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The replay block of match `id` in index.html: from its <div> to the end of its data script.
std::string replay_block(const std::string& html, int id) {
  const size_t start = html.find("<div class=\"replay\" id=\"replay" + std::to_string(id) + "\"");
  if (start == std::string::npos) return {};
  const size_t end = html.find("</script>", html.find("class=\"rp-data\"", start));
  return end == std::string::npos ? std::string() : html.substr(start, end - start);
}

Json replay_data(const std::string& html, int id) {
  const std::string block = replay_block(html, id);
  const std::string tag = "<script type=\"application/json\" class=\"rp-data\">";
  const size_t at = block.find(tag);
  if (at == std::string::npos) return Json();
  return Json::parse(block.substr(at + tag.size()));
}

/// data-event -> data-t of every timeline entry of a replay block, in page order.
std::multimap<std::string, double> timeline(const std::string& block) {
  std::multimap<std::string, double> out;
  const std::regex re("data-event=\"([a-z]+)\" data-t=\"(-?[0-9.]+)\"");
  for (auto it = std::sregex_iterator(block.begin(), block.end(), re); it != std::sregex_iterator(); ++it) {
    out.emplace((*it)[1].str(), std::stod((*it)[2].str()));
  }
  return out;
}

/// The track of one object ("ball", "yellow", "blue"; id -1 for the ball) as frame index -> (x_mm, y_mm).
std::map<size_t, std::pair<int64_t, int64_t>> track(const Json& data, const std::string& object, int64_t id) {
  std::map<size_t, std::pair<int64_t, int64_t>> out;
  for (const auto& t : data["tracks"]) {
    if (t["object"] != object || (id >= 0 ? t["id"] != id : !t["id"].is_null())) continue;
    for (const auto& run : t["runs"]) {
      size_t f = run[0].get<size_t>();
      for (size_t k = 1; k + 1 < run.size(); k += 2, ++f) {
        out[f] = {run[k].get<int64_t>(), run[k + 1].get<int64_t>()};
      }
    }
  }
  return out;
}

class replay_test : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(KICKSCOPE_BINARY_DIR) / "tests" / "reports_replay" /
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    db_ = (dir_ / "matches.db").string();
  }
  std::string report_html() {
    auto files = write_report({db_, std::nullopt, (dir_ / "out").string()});
    EXPECT_TRUE(files.ok()) << files.error().message;
    return files.ok() ? read_text(files->index_html) : std::string();
  }
  fs::path dir_;
  std::string db_;
};

TEST_F(replay_test, tracks_are_thinned_to_the_frame_rate_in_mm_and_a_gap_stays_a_gap) {
  fixture::write_replay_db(db_);
  const std::string html = report_html();
  const Json d = replay_data(html, 2);
  ASSERT_TRUE(d.is_object());
  // 60 Hz samples: every fifth is a frame (1/12 s apart; at least 0.75 / 10 Hz), 121 frames per 10 s part.
  const auto& frames = d["frames_ms"];
  ASSERT_EQ(frames.size(), 2u * 121u);
  EXPECT_EQ(frames[0], 0);
  EXPECT_EQ(frames[1], 83);
  EXPECT_EQ(frames[120], 10000);
  EXPECT_EQ(frames[121], 20000);
  EXPECT_DOUBLE_EQ(d["frame_spacing_s"].get<double>(), 0.083);
  for (size_t i = 0; i + 1 < frames.size(); ++i) {
    const int64_t step = frames[i + 1].get<int64_t>() - frames[i].get<int64_t>();
    if (i == 120) {
      EXPECT_EQ(step, 10000) << "the gap from 10 to 20 s";
    } else {
      EXPECT_GE(step, 75) << i;
    }
  }
  // Positions in mm at the frames' times (every object in every frame: one run each; the frames' times hold the
  // gap).
  const auto yellow0 = track(d, "yellow", 0);
  ASSERT_EQ(yellow0.size(), frames.size());
  for (const auto& [f, xy] : yellow0) {
    const double t = frames[f].get<double>() / 1000.0;
    EXPECT_LE(std::abs(xy.first - std::llround(1000.0 * (-0.5 + 0.05 * t))), 1) << f;
    EXPECT_EQ(xy.second, 300) << f;
  }
  for (const auto& t : d["tracks"]) {
    EXPECT_EQ(t["runs"].size(), t["object"] == "blue" ? 2u : 1u) << t["object"] << " " << t["id"];
  }
  // Blue 0, unseen between 2 and 3 s, is absent from the frames at 2.083 ... 2.917 s (25 ... 35), not interpolated.
  const auto blue0 = track(d, "blue", 0);
  EXPECT_EQ(blue0.size(), frames.size() - 11);
  EXPECT_TRUE(blue0.count(24) && blue0.count(36));
  for (size_t f = 25; f <= 35; ++f) EXPECT_FALSE(blue0.count(f)) << f;
  EXPECT_EQ(track(d, "ball", -1).at(60), std::make_pair(int64_t{-300 + 100}, int64_t{100}));  // t = 5 s
  EXPECT_EQ(track(d, "blue", 0).at(121), std::make_pair(int64_t{400}, int64_t{-300}));        // t = 20 s
  EXPECT_DOUBLE_EQ(d["gap_s"].get<double>(), 0.25);
  // The scrubber marks the gap and nothing else.
  const std::string block = replay_block(html, 2);
  const std::regex gap_re("data-gap-start=\"([0-9.]+)\" data-gap-end=\"([0-9.]+)\"");
  std::vector<std::pair<double, double>> gaps;
  for (auto it = std::sregex_iterator(block.begin(), block.end(), gap_re); it != std::sregex_iterator(); ++it) {
    gaps.emplace_back(std::stod((*it)[1].str()), std::stod((*it)[2].str()));
  }
  ASSERT_EQ(gaps.size(), 1u);
  EXPECT_NEAR(gaps[0].first, 10.0, 1e-3);
  EXPECT_NEAR(gaps[0].second, 20.0, 1e-3);
}

TEST_F(replay_test, the_field_is_the_matchs_own_geometry) {
  fixture::write_replay_db(db_);
  const std::string html = report_html();
  const Json ssl = replay_data(html, 1);
  const Json rcj = replay_data(html, 2);
  ASSERT_TRUE(ssl.is_object() && rcj.is_object());
  EXPECT_EQ(ssl["field"]["division"], "ssl-div-b");
  EXPECT_DOUBLE_EQ(ssl["field"]["length_m"].get<double>(), 9.0);
  EXPECT_DOUBLE_EQ(ssl["field"]["width_m"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(ssl["field"]["boundary_width_m"].get<double>(), 0.7);
  EXPECT_EQ(rcj["field"]["division"], "rcj");
  EXPECT_DOUBLE_EQ(rcj["field"]["length_m"].get<double>(), 2.19);
  EXPECT_DOUBLE_EQ(rcj["field"]["width_m"].get<double>(), 1.58);
  EXPECT_DOUBLE_EQ(rcj["field"]["goal_width_m"].get<double>(), 0.60);
  EXPECT_DOUBLE_EQ(rcj["field"]["boundary_width_m"].get<double>(), 0.12);
  // The canvas has the aspect of the area inside the walls: 10.4 x 7.4 m, 2.43 x 1.82 m.
  EXPECT_NE(replay_block(html, 1).find("width=\"1000\" height=\"712\""), std::string::npos);
  EXPECT_NE(replay_block(html, 2).find("width=\"1000\" height=\"749\""), std::string::npos);
}

TEST_F(replay_test, every_event_is_on_the_timeline_at_its_time_and_in_the_data) {
  fixture::write_replay_db(db_);
  const std::string html = report_html();
  const auto one = timeline(replay_block(html, 1));
  EXPECT_EQ(one.count("shot"), 4u);
  EXPECT_EQ(one.count("kick"), 4u);
  EXPECT_EQ(one.count("goal"), 1u);
  EXPECT_EQ(one.count("attack"), 2u);
  EXPECT_EQ(one.count("pass"), 0u);
  EXPECT_DOUBLE_EQ(one.find("goal")->second, 11.0);
  std::vector<double> shot_t;
  for (auto [it, end] = one.equal_range("shot"); it != end; ++it) shot_t.push_back(it->second);
  EXPECT_EQ(shot_t, (std::vector<double>{10.0, 30.0, 50.0, 70.0}));

  const auto two = timeline(replay_block(html, 2));
  ASSERT_EQ(two.count("pass"), 1u);
  ASSERT_EQ(two.count("offside"), 1u);
  EXPECT_DOUBLE_EQ(two.find("pass")->second, 5.0);
  EXPECT_DOUBLE_EQ(two.find("offside")->second, 5.0);
  const Json d = replay_data(html, 2);
  const Json& pass = d["passes"][0];
  EXPECT_DOUBLE_EQ(pass["end"].get<double>(), 5.5);
  EXPECT_DOUBLE_EQ(pass["x"].get<double>(), -0.2);
  EXPECT_DOUBLE_EQ(pass["to_x"].get<double>(), -0.6);
  EXPECT_DOUBLE_EQ(pass["to_y"].get<double>(), 0.2);
  EXPECT_EQ(pass["outcome"], "completed");
  // Yellow attacks -x: its line at 0.5 m in its attack frame is x = -0.5 on the field.
  const Json& off = d["offside"][0];
  EXPECT_DOUBLE_EQ(off["line_x"].get<double>(), -0.5);
  EXPECT_EQ(off["offside"], true);
  EXPECT_DOUBLE_EQ(off["end"].get<double>(), 5.5);
  // The shots list seeks too: one row per shot with its time.
  const std::string block = replay_block(html, 1);
  EXPECT_NE(block.find("<tr class=\"rp-seek\" data-t=\"30.000\">"), std::string::npos);
}

TEST_F(replay_test, a_ten_minute_eleven_a_side_match_fits_the_data_budget) {
  analysis::MatchResult r;
  r.info.field_kind = FieldKind::kSslDivisionA;
  r.info.yellow_name = "Y";
  r.info.blue_name = "B";
  r.info.t_first_s = fixture::kT0_s;
  r.info.t_last_s = fixture::kT0_s + 600.0;
  // Every object at 10 Hz for 600 s, moving over the whole field (positions of 4-5 digits in mm).
  for (int k = 0; k <= 6000; ++k) {
    for (int o = 0; o < 23; ++o) {
      analysis::TrackedSample s;
      s.t_s = fixture::kT0_s + 0.1 * k;
      s.team = o == 0 ? TeamColor::kUnknown : o <= 11 ? TeamColor::kYellow : TeamColor::kBlue;
      s.id = o == 0 ? 0 : static_cast<uint32_t>((o - 1) % 11);
      s.pos_m = Vec2(5.9 * std::sin(0.0031 * k + o), 4.4 * std::cos(0.0047 * k + 2.0 * o));
      r.tracked.push_back(s);
    }
  }
  {
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok()) << db.error().message;
    ASSERT_TRUE(db->store(analysis::MatchSource{"a.log", "aa", "test"}, r).ok());
  }
  const std::string html = report_html();
  const Json d = replay_data(html, 1);
  ASSERT_EQ(d["frames_ms"].size(), 6001u);
  ASSERT_EQ(d["tracks"].size(), 23u);
  const std::string block = replay_block(html, 1);
  const size_t data_bytes = block.size() - block.find("class=\"rp-data\"");
  RecordProperty("replay_data_bytes", std::to_string(data_bytes));
  EXPECT_LT(data_bytes, 5u * 1000u * 1000u) << "at most about 5 MB of data per 10 minutes";
  EXPECT_GT(data_bytes, 1000u * 1000u) << "every frame of every object is there";
}

TEST_F(replay_test, a_match_without_tracked_samples_still_has_its_field_and_events) {
  {
    analysis::MatchResult r = fixture::sample_match();
    r.tracked.clear();
    auto db = analysis::MatchDatabase::open(db_);
    ASSERT_TRUE(db.ok()) << db.error().message;
    ASSERT_TRUE(db->store(analysis::MatchSource{"a.log", "aa", "test"}, r).ok());
  }
  const std::string html = report_html();
  const Json d = replay_data(html, 1);
  ASSERT_TRUE(d.is_object());
  EXPECT_TRUE(d["frames_ms"].empty());
  EXPECT_TRUE(d["tracks"].empty());
  EXPECT_EQ(d["shots"].size(), 4u);
  const std::string block = replay_block(html, 1);
  EXPECT_NE(block.find("data-gap-start=\"0.000\" data-gap-end=\"120.000\""), std::string::npos);
  EXPECT_NE(block.find("(none tracked in this match)"), std::string::npos);
  EXPECT_EQ(timeline(block).count("shot"), 4u);
}

TEST_F(replay_test, the_page_shows_the_summary_and_the_figures_before_the_folded_tables) {
  fixture::write_sample_db(db_);
  const std::string html = report_html();
  const size_t summary = html.find("<caption>Goals and possession</caption>");
  const size_t replay = html.find("<div class=\"replay\" id=\"replay1\"");
  const size_t figure = html.find("<figure><img");
  const size_t tables = html.find("<details><summary>Shots per zone</summary>");
  ASSERT_NE(summary, std::string::npos);
  ASSERT_NE(replay, std::string::npos);
  ASSERT_NE(figure, std::string::npos);
  ASSERT_NE(tables, std::string::npos);
  EXPECT_LT(summary, replay);
  EXPECT_LT(replay, figure);
  EXPECT_LT(figure, tables);
  EXPECT_NE(html.find("<table class=\"sortable\"><caption>Shots per zone</caption>"), std::string::npos);
  EXPECT_NE(html.find("<details><summary>Offside</summary>"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos) << "no external assets";
}

}  // namespace
}  // namespace kickscope::reports
