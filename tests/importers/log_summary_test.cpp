// `kickscope info` summaries on generated logs: counts, camera rates, teams, score, stages, deduplicated game
// events, and bad records counted and skipped.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "kickscope/importers/log_summary.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/importers/synthetic_log.h"
#include "support/temp_dir.h"

namespace kickscope::ssl_log {
namespace {

using kickscope::testing::TempDir;

TEST(log_summary_test, synthetic_match_summary) {
  TempDir dir;
  SyntheticLogOptions o;
  o.duration_s = 45;
  o.cameras = 4;
  o.robots_per_team = 3;
  o.tracker_hz = 100;
  o.referee_hz = 20;
  o.legacy_vision = true;
  o.unknown_records = true;
  o.writer.gzip = true;
  o.writer.index = true;
  ASSERT_TRUE(write_synthetic_log(dir.file("m.log.gz"), o));
  auto s = summarize_log(dir.file("m.log.gz"));
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->clean()) << to_text(*s);
  EXPECT_TRUE(s->compressed);
  EXPECT_TRUE(s->indexed);
  EXPECT_EQ(s->version, 1);
  EXPECT_NEAR(s->duration_s(), 45.0, 0.05);
  EXPECT_EQ(s->records_per_type.at(kTracker2020), 4500u);
  EXPECT_EQ(s->records_per_type.at(kRefbox2013), 900u);
  EXPECT_EQ(s->records_per_type.at(kVision2010), 45u);
  EXPECT_EQ(s->records_per_type.at(kIndex2021), 1u);
  EXPECT_EQ(s->records_per_type.at(1002), 90u);
  EXPECT_EQ(s->unknown_type_records, 180u);
  ASSERT_EQ(s->cameras.size(), 4u);
  for (const auto& c : s->cameras) {
    EXPECT_EQ(c.frames, 2700u);
    EXPECT_NEAR(c.rate_hz(), 60.0, 0.01);
    EXPECT_EQ(c.frame_number_gaps, 0u);
  }
  ASSERT_TRUE(s->field);
  EXPECT_EQ(s->field->kind, FieldKind::kSslDivisionA);
  EXPECT_EQ(s->yellow_name, "Synthetic Yellow");
  EXPECT_EQ(s->blue_name, "Synthetic Blue");
  // Goals at 20 s (blue) and 40 s (yellow); each GOAL event is repeated in 60 packets but counted once.
  EXPECT_EQ(s->yellow_score, 1u);
  EXPECT_EQ(s->blue_score, 1u);
  EXPECT_EQ(s->game_events.at(GameEventType::kGoal), 2u);
  EXPECT_EQ(s->stages, std::vector<Stage>{Stage::kNormalFirstHalf});

  const auto j = nlohmann::json::parse(to_json(*s));
  EXPECT_EQ(j["score"]["yellow"], 1);
  EXPECT_EQ(j["cameras"].size(), 4u);
  EXPECT_EQ(j["game_events"]["GOAL"], 2);
  EXPECT_EQ(j["records_per_type"]["tracker"], 4500);
  EXPECT_EQ(j["end"], "end of file");
}

TEST(log_summary_test, a_record_that_fails_protobuf_parsing_is_counted_and_skipped) {
  TempDir dir;
  const std::string path = dir.file("bad.log");
  auto w = LogWriter::create(path);
  ASSERT_TRUE(w);
  RefereeMessage r;
  r.yellow.name = "Y";
  r.yellow.score = 1;
  ASSERT_TRUE(w->write(1'000'000'000, kRefbox2013, encode_referee(r)));
  ASSERT_TRUE(w->write(2'000'000'000, kVision2014, std::string("\xff\xff\xff\xff\x0f")));
  r.yellow.score = 2;
  ASSERT_TRUE(w->write(3'000'000'000, kRefbox2013, encode_referee(r)));
  ASSERT_TRUE(w->finish());
  auto s = summarize_log(path);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->bad_records, 1u);
  EXPECT_EQ(s->records, 3u);
  EXPECT_EQ(s->yellow_score, 2u);  // the record after the bad one was read
  EXPECT_EQ(s->end, ReadEnd::kEndOfFile);
  EXPECT_FALSE(s->clean());
  ASSERT_EQ(s->problems.size(), 1u);
  // Offset of the second record: 16 (header) + 16 + size of the first payload.
  r.yellow.score = 1;
  EXPECT_EQ(s->problems[0], path + ":" + std::to_string(32 + encode_referee(r).size()) +
                                ": vision record: payload (5 bytes) does not parse as SSL_WrapperPacket; skipped");
}

TEST(log_summary_test, unreadable_file_is_an_error) {
  TempDir dir;
  auto s = summarize_log(dir.file("none.log"));
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().message, dir.file("none.log") + ": cannot open: No such file or directory");
}

}  // namespace
}  // namespace kickscope::ssl_log
