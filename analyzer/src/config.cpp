// Loading AnalysisConfig from JSON: every key optional (the default applies), unknown keys rejected.
#include "kickscope/analyzer/config.h"

#include <fstream>
#include <sstream>

#include "kickscope/core/json_reader.h"

namespace kickscope::analysis {

namespace {

using json::ContentError;
using json::Json;
using json::ObjectReader;

/// A number that must be > 0 ("must be positive") or >= 0 ("must not be negative").
void positive(ObjectReader& r, const char* key, double& out) {
  if (const Json* v = r.find(key)) {
    out = ObjectReader::as_number(*v, r.key_path(key));
    if (!(out > 0.0)) r.fail(key, "must be positive");
  }
}
void non_negative(ObjectReader& r, const char* key, double& out) {
  if (const Json* v = r.find(key)) {
    out = ObjectReader::as_number(*v, r.key_path(key));
    if (out < 0.0) r.fail(key, "must not be negative");
  }
}

void read_tracking(const Json& j, TrackingConfig& t) {
  ObjectReader r(j, "tracking");
  non_negative(r, "ball_min_confidence", t.ball_min_confidence);
  positive(r, "ball_meas_noise_m", t.ball_meas_noise_m);
  positive(r, "ball_accel_noise_mps2", t.ball_accel_noise_mps2);
  positive(r, "ball_gate_m", t.ball_gate_m);
  non_negative(r, "ball_max_speed_mps", t.ball_max_speed_mps);
  positive(r, "ball_max_gate_m", t.ball_max_gate_m);
  r.integer("ball_confirm_hits", t.ball_confirm_hits, 1, 1000);
  positive(r, "ball_track_timeout_s", t.ball_track_timeout_s);
  positive(r, "ball_switch_s", t.ball_switch_s);
  positive(r, "robot_meas_noise_m", t.robot_meas_noise_m);
  positive(r, "robot_accel_noise_mps2", t.robot_accel_noise_mps2);
  positive(r, "robot_gate_m", t.robot_gate_m);
  positive(r, "robot_timeout_s", t.robot_timeout_s);
  r.boolean("use_tracker_packets", t.use_tracker_packets);
  positive(r, "tracker_timeout_s", t.tracker_timeout_s);
  r.finish();
}

void read_events(const Json& j, EventConfig& e) {
  ObjectReader r(j, "events");
  positive(r, "fit_window_s", e.fit_window_s);
  positive(r, "kick_min_dv_mps", e.kick_min_dv_mps);
  positive(r, "kick_min_speed_mps", e.kick_min_speed_mps);
  positive(r, "kick_robot_distance_m", e.kick_robot_distance_m);
  positive(r, "kick_max_heading_error_rad", e.kick_max_heading_error_rad);
  positive(r, "kick_front_max_heading_error_rad", e.kick_front_max_heading_error_rad);
  positive(r, "kick_max_restitution", e.kick_max_restitution);
  non_negative(r, "kick_refractory_s", e.kick_refractory_s);
  positive(r, "chip_min_height_m", e.chip_min_height_m);
  positive(r, "touch_distance_m", e.touch_distance_m);
  positive(r, "release_distance_m", e.release_distance_m);
  non_negative(r, "touch_min_dv_mps", e.touch_min_dv_mps);
  positive(r, "control_max_speed_mps", e.control_max_speed_mps);
  non_negative(r, "control_min_s", e.control_min_s);
  non_negative(r, "possession_gain_s", e.possession_gain_s);
  non_negative(r, "shot_goal_margin_m", e.shot_goal_margin_m);
  non_negative(r, "shot_wide_margin_m", e.shot_wide_margin_m);
  non_negative(r, "shot_min_arrival_mps", e.shot_min_arrival_mps);
  positive(r, "pass_lane_m", e.pass_lane_m);
  non_negative(r, "pass_aim_tol_rad", e.pass_aim_tol_rad);
  non_negative(r, "pass_lead_max_s", e.pass_lead_max_s);
  positive(r, "goal_match_window_s", e.goal_match_window_s);
  positive(r, "pass_max_s", e.pass_max_s);
  r.finish();
  if (e.release_distance_m < e.touch_distance_m) r.fail("release_distance_m", "must not be less than touch_distance_m");
  if (e.shot_wide_margin_m < e.shot_goal_margin_m) {
    r.fail("shot_wide_margin_m", "must not be less than shot_goal_margin_m");
  }
}

void read_sampling(const Json& j, SamplingConfig& s) {
  ObjectReader r(j, "sampling");
  non_negative(r, "offside_sample_hz", s.offside_sample_hz);
  non_negative(r, "tracked_sample_hz", s.tracked_sample_hz);
  r.finish();
}

}  // namespace

Result<AnalysisConfig> parse_config(const std::string& json_text, const std::string& what) {
  const auto read = [](const Json& document) -> Result<AnalysisConfig> {
    ObjectReader top(document, "");
    const Json* field = top.find("field");
    const Json* tracking = top.find("tracking");
    const Json* events = top.find("events");
    const Json* sampling = top.find("sampling");
    top.find("comment");
    top.finish();
    AnalysisConfig c;
    if (field != nullptr) {
      const auto kind = parse_field_name(field->is_string() ? field->get<std::string>() : field->dump());
      if (!kind) top.fail("field", kind.error().message);
      c.field = field_geometry(*kind);
    }
    if (tracking != nullptr) read_tracking(*tracking, c.tracking);
    if (events != nullptr) read_events(*events, c.events);
    if (sampling != nullptr) read_sampling(*sampling, c.sampling);
    return c;
  };
  return json::read_document(json_text, what, "configuration file", read, /*allow_comments=*/true);
}

Result<AnalysisConfig> load_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the configuration file"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path);
}

}  // namespace kickscope::analysis
