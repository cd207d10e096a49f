// Configuration files: the shipped default file equals the built-in defaults; errors name key and reason.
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

TEST(config_test, errors) {
  auto e = [](const std::string& text) {
    auto c = parse_config(text, "cfg.json");
    return c.ok() ? std::string("ok") : c.error().message;
  };
  EXPECT_EQ(e("{"), "cfg.json: not valid JSON");
  EXPECT_EQ(e("[]"), "cfg.json: expected an object");
  EXPECT_EQ(e(R"({"trackng": {}})"), "cfg.json: key 'trackng': unknown key");
  EXPECT_EQ(e(R"({"field": "div-c"})"), "cfg.json: key 'field': expected \"ssl-div-a\", \"ssl-div-b\" or \"rcj\"");
  EXPECT_EQ(e(R"({"events": {"kick_min_dv_mps": "fast"}})"),
            "cfg.json: events: key 'kick_min_dv_mps': expected a number");
  EXPECT_EQ(e(R"({"events": {"kick_min_dv_mps": -1}})"), "cfg.json: events: key 'kick_min_dv_mps': must be positive");
  EXPECT_EQ(e(R"({"events": {"kick_speed": 1}})"), "cfg.json: events: key 'kick_speed': unknown key");
  EXPECT_EQ(e(R"({"tracking": {"ball_confirm_hits": 0}})"),
            "cfg.json: tracking: key 'ball_confirm_hits': expected an integer from 1 to 1000");
  EXPECT_EQ(e(R"({"tracking": {"use_tracker_packets": 1}})"),
            "cfg.json: tracking: key 'use_tracker_packets': expected true or false");
  EXPECT_EQ(e(R"({"events": {"touch_distance_m": 0.3}})"),
            "cfg.json: events: key 'release_distance_m': must not be less than touch_distance_m");
  EXPECT_EQ(e(R"({"sampling": {"offside_sample_hz": -2}})"),
            "cfg.json: sampling: key 'offside_sample_hz': must not be negative");
  auto missing = load_config("/nonexistent/cfg.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "/nonexistent/cfg.json: cannot open the configuration file");
}

}  // namespace
}  // namespace kickscope::analysis
