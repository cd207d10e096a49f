// The referee part of the report: the phase timeline paints each phase in its command group's colour at its time,
// and index.html carries the referee statistics table.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/referee_stats_db.h"
#include "kickscope/reports/field_view.h"
#include "kickscope/reports/image_io.h"
#include "kickscope/reports/report.h"
#include "support/temp_dir.h"

namespace kickscope {
namespace {

TEST(phase_timeline_test, phases_are_painted_where_and_how_long_they_were) {
  kickscope::testing::TempDir dir;
  const std::string db_path = dir.file("m.db");
  int64_t id = 0;
  {
    auto db = analysis::MatchDatabase::open(db_path);
    ASSERT_TRUE(db);
    auto stored = db->store(analysis::MatchSource{"x.log", std::string(64, 'a'), "test"}, analysis::MatchResult{});
    ASSERT_TRUE(stored) << stored.error().message;
    id = *stored;
    // 60 s running, then 60 s HALT for a robot substitution.
    analysis::RefereeStatsBuilder b;
    RefereeMessage m;
    m.stage = Stage::kNormalFirstHalf;
    m.command = Command::kNormalStart;
    m.command_counter = 1;
    m.command_t_s = 1000.0;
    for (int i = 0; i <= 600; ++i) {
      m.packet_t_s = 1000.0 + i * 0.1;
      if (i == 300) {
        m.command = Command::kHalt;
        m.command_counter = 2;
        m.command_t_s = 1030.0;
        GameEvent e;
        e.id = "sub";
        e.type = GameEventType::kBotSubstitution;
        e.by_team = TeamColor::kBlue;
        m.game_events = {e};
      }
      b.add(m);
    }
    ASSERT_TRUE(analysis::store_referee_stats(*db, id, b.finish()));
  }
  auto files = reports::write_report({db_path, std::nullopt, dir.file("out")});
  ASSERT_TRUE(files) << files.error().message;
  const std::string png = dir.file("out/match" + std::to_string(id) + "_phases.png");
  const auto read = reports::read_image(png);
  ASSERT_TRUE(read) << read.error().message;
  const cv::Mat& img = *read;
  // The command row spans x = 170 .. 1550 for 60 s; the first half is running (green), the second a
  // substitution HALT (purple). Sample a quarter and three quarters across, in the middle of the row.
  const int y = reports::kTitleBandPx + 60 + 190 / 4;  // the middle of the command row (axes y 2 .. 0)
  auto at = [&](double frac) { return img.at<cv::Vec3b>(y, static_cast<int>(170 + frac * (1600 - 220))); };
  EXPECT_EQ(at(0.25), cv::Vec3b(80, 175, 76));
  EXPECT_EQ(at(0.75), cv::Vec3b(160, 60, 140));
  std::ifstream in(files->index_html);
  std::stringstream html;
  html << in.rdbuf();
  EXPECT_NE(html.str().find("<caption>Referee statistics</caption>"), std::string::npos);
  EXPECT_NE(html.str().find("_phases.png"), std::string::npos);
}

}  // namespace
}  // namespace kickscope
