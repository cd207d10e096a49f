// Referee statistics in the match database: store, replace, print, JSON, and pruning of matches that are gone.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "kickscope/analyzer/referee_stats_db.h"
#include "support/temp_dir.h"

namespace kickscope::analysis {
namespace {

RefereeStats sample() {
  RefereeStatsBuilder b;
  RefereeMessage m;
  m.yellow.name = "TIGERs";
  m.blue.name = "ER-Force";
  m.stage = Stage::kNormalFirstHalf;
  m.command = Command::kNormalStart;
  m.command_counter = 1;
  m.command_t_s = 1000.0;
  for (int i = 0; i < 100; ++i) {
    m.packet_t_s = 1000.0 + i * 0.1;
    b.add(m);
  }
  m.command = Command::kStop;
  m.command_counter = 2;
  m.command_t_s = 1010.0;
  GameEvent e;
  e.id = "x";
  e.type = GameEventType::kBotCrashUnique;
  e.by_team = TeamColor::kBlue;
  m.game_events.push_back(e);
  m.yellow.score = 1;
  for (int i = 0; i < 50; ++i) {
    m.packet_t_s = 1010.0 + i * 0.1;
    b.add(m);
  }
  return b.finish();
}

TEST(referee_stats_db_test, store_replace_print_and_json) {
  kickscope::testing::TempDir dir;
  auto db = MatchDatabase::open(dir.file("m.db"));
  ASSERT_TRUE(db) << db.error().message;
  const RefereeStats s = sample();
  ASSERT_TRUE(store_referee_stats(*db, 7, s));
  ASSERT_TRUE(store_referee_stats(*db, 7, s));  // replaces, never duplicates
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM referee_team_stats WHERE match_id = 7"), 2);
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM referee_phases WHERE match_id = 7"), 2);
  EXPECT_EQ(*db->query_int("SELECT fouls FROM referee_team_stats WHERE match_id = 7 AND team = 'blue'"), 1);

  auto text = format_referee_stats(*db, 7);
  ASSERT_TRUE(text) << text.error().message;
  EXPECT_NE(text->find("Referee: 15 s of log"), std::string::npos) << *text;
  EXPECT_NE(text->find("TIGERs"), std::string::npos);
  EXPECT_NE(text->find("non-stopping foul"), std::string::npos) << *text;
  EXPECT_NE(text->find("BOT_CRASH_UNIQUE"), std::string::npos);

  auto json = referee_stats_json(*db, 7);
  ASSERT_TRUE(json);
  const auto j = nlohmann::json::parse(*json);
  EXPECT_EQ(j["teams"]["yellow"]["goals"], 1);
  EXPECT_EQ(j["teams"]["blue"]["conceded_goals"], 1);
  EXPECT_EQ(j["teams"]["blue"]["fouls_by_type"]["BOT_CRASH_UNIQUE"], 1);
  EXPECT_EQ(j["phases"].size(), 2u);
  EXPECT_NEAR(j["time_per_command"]["running"]["playing_s"].get<double>(), 10.0, 1e-6);

  // Match 7 does not exist in the matches table: pruning removes its statistics.
  ASSERT_TRUE(prune_referee_stats(*db));
  EXPECT_EQ(*db->query_int("SELECT COUNT(*) FROM referee_team_stats"), 0);
  EXPECT_EQ(*format_referee_stats(*db, 7), "Referee: no referee statistics stored for this match\n");
}

}  // namespace
}  // namespace kickscope::analysis
