// Configuration files: the shipped default file equals the built-in defaults; errors name the key path and the
// reason in the one format of core/json_reader.h.
#include <gtest/gtest.h>

#include "kickscope/analyzer/config.h"

namespace kickscope::analysis {
namespace {

TEST(config_test, shipped_default_file_equals_the_built_in_defaults) {
  const std::string path = std::string(KICKSCOPE_DATA_DIR) + "/analysis/default_config.json";
  auto c = load_config(path);
  ASSERT_TRUE(c.ok()) << c.error().message;
  const AnalysisConfig d;
  EXPECT_EQ(c->tracking, d.tracking);
  EXPECT_EQ(c->events, d.events);
  EXPECT_EQ(c->sampling, d.sampling);
  EXPECT_EQ(c->field.kind, d.field.kind);
}

TEST(config_test, partial_file_overrides_only_its_keys) {
  auto c = parse_config(R"({"field": "ssl-div-a", "events": {"kick_min_dv_mps": 1.5}})", "cfg.json");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->field.kind, FieldKind::kSslDivisionA);
  EXPECT_DOUBLE_EQ(c->events.kick_min_dv_mps, 1.5);
  EXPECT_DOUBLE_EQ(c->events.kick_min_speed_mps, EventConfig{}.kick_min_speed_mps);
}

TEST(config_test, field_takes_every_spelling_of_the_field_parser_and_comments_are_allowed) {
  auto c = parse_config(R"({"field": "diva" /* Division A */})", "cfg.json");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->field.kind, FieldKind::kSslDivisionA);
  c = parse_config(R"({"field": "rcj"})", "cfg.json");
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->field.kind, FieldKind::kRoboCupJunior);
}

TEST(config_test, errors) {
  auto e = [](const std::string& text) {
    auto c = parse_config(text, "cfg.json");
    return c.ok() ? std::string("ok") : c.error().message;
  };
  EXPECT_EQ(e("{").rfind("cfg.json:1: not a JSON configuration file (parse error at line 1, column 2: ", 0), 0u)
      << e("{");
  EXPECT_EQ(e("[]"), "cfg.json: expected an object");
  EXPECT_EQ(e(R"({"trackng": {}})"), "cfg.json: trackng: unknown key");
  EXPECT_EQ(e(R"({"field": "div-c"})"), "cfg.json: field: expected ssl-div-a, ssl-div-b or rcj, got 'div-c'");
  EXPECT_EQ(e(R"({"events": {"kick_min_dv_mps": "fast"}})"), "cfg.json: events.kick_min_dv_mps: expected a number");
  EXPECT_EQ(e(R"({"events": {"kick_min_dv_mps": -1}})"), "cfg.json: events.kick_min_dv_mps: must be positive");
  EXPECT_EQ(e(R"({"events": {"kick_speed": 1}})"), "cfg.json: events.kick_speed: unknown key");
  EXPECT_EQ(e(R"({"tracking": {"ball_confirm_hits": 0}})"),
            "cfg.json: tracking.ball_confirm_hits: expected an integer in [1, 1000]");
  EXPECT_EQ(e(R"({"tracking": {"use_tracker_packets": 1}})"),
            "cfg.json: tracking.use_tracker_packets: expected true or false");
  EXPECT_EQ(e(R"({"events": {"touch_distance_m": 0.3}})"),
            "cfg.json: events.release_distance_m: must not be less than touch_distance_m");
  EXPECT_EQ(e(R"({"events": {"shot_wide_margin_m": 0.2}})"),
            "cfg.json: events.shot_wide_margin_m: must not be less than shot_goal_margin_m");
  EXPECT_EQ(e(R"({"sampling": {"offside_sample_hz": -2}})"),
            "cfg.json: sampling.offside_sample_hz: must not be negative");
  auto missing = load_config("/nonexistent/cfg.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "/nonexistent/cfg.json: cannot open the configuration file");
}

}  // namespace
}  // namespace kickscope::analysis
