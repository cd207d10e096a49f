// Loading AnalysisConfig from JSON: every key optional (the default applies), unknown keys rejected.
#include "kickscope/analyzer/config.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace kickscope::analysis {

namespace {

using Json = nlohmann::json;

/// Reads the members of one JSON object into fields; collects the first error.
class Reader {
 public:
  Reader(const Json& obj, std::string where, std::string& error) : obj_(obj), where_(std::move(where)), error_(error) {
    if (!obj_.is_object() && error_.empty()) error_ = where_ + ": expected an object";
  }
  void number(const char* key, double& out) {
    seen_.push_back(key);
    if (!ok() || !obj_.contains(key)) return;
    const Json& v = obj_.at(key);
    if (!v.is_number()) return fail(key, "expected a number");
    out = v.get<double>();
  }
  void positive(const char* key, double& out) {
    number(key, out);
    if (ok() && obj_.contains(key) && !(out > 0.0)) fail(key, "must be positive");
  }
  void non_negative(const char* key, double& out) {
    number(key, out);
    if (ok() && obj_.contains(key) && out < 0.0) fail(key, "must not be negative");
  }
  void integer(const char* key, int& out) {
    seen_.push_back(key);
    if (!ok() || !obj_.contains(key)) return;
    const Json& v = obj_.at(key);
    if (!v.is_number_integer() || v.get<int64_t>() < 1 || v.get<int64_t>() > 1000) {
      return fail(key, "expected an integer from 1 to 1000");
    }
    out = v.get<int>();
  }
  void boolean(const char* key, bool& out) {
    seen_.push_back(key);
    if (!ok() || !obj_.contains(key)) return;
    const Json& v = obj_.at(key);
    if (!v.is_boolean()) return fail(key, "expected true or false");
    out = v.get<bool>();
  }
  void skip(const char* key) { seen_.push_back(key); }
  void finish() {
    if (!ok() || !obj_.is_object()) return;
    for (const auto& [k, v] : obj_.items()) {
      if (std::find(seen_.begin(), seen_.end(), k) == seen_.end()) return fail(k.c_str(), "unknown key");
    }
  }
  bool ok() const { return error_.empty() && obj_.is_object(); }

 private:
  void fail(const char* key, const char* msg) {
    if (error_.empty()) error_ = where_ + ": key '" + key + "': " + msg;
  }
  const Json& obj_;
  std::string where_;
  std::string& error_;
  std::vector<std::string> seen_;
};

}  // namespace

Result<AnalysisConfig> parse_config(const std::string& json_text, const std::string& what) {
  Json j = Json::parse(json_text, nullptr, false, true);
  if (j.is_discarded()) return Error{what + ": not valid JSON"};
  AnalysisConfig c;
  std::string error;
  Reader top(j, what, error);
  top.skip("field");
  top.skip("tracking");
  top.skip("events");
  top.skip("sampling");
  top.skip("comment");
  top.finish();
  if (!error.empty()) return Error{error};
  if (j.contains("field")) {
    const Json& f = j.at("field");
    const std::string name = f.is_string() ? f.get<std::string>() : "";
    if (name == "ssl-div-a") {
      c.field = ssl_2024::division_a();
    } else if (name == "ssl-div-b") {
      c.field = ssl_2024::division_b();
    } else if (name == "rcj") {
      c.field = rcj_2024::soccer_field();
    } else {
      return Error{what + ": key 'field': expected \"ssl-div-a\", \"ssl-div-b\" or \"rcj\""};
    }
  }
  if (j.contains("tracking")) {
    TrackingConfig& t = c.tracking;
    Reader r(j.at("tracking"), what + ": tracking", error);
    r.non_negative("ball_min_confidence", t.ball_min_confidence);
    r.positive("ball_meas_noise_m", t.ball_meas_noise_m);
    r.positive("ball_accel_noise_mps2", t.ball_accel_noise_mps2);
    r.positive("ball_gate_m", t.ball_gate_m);
    r.non_negative("ball_max_speed_mps", t.ball_max_speed_mps);
    r.positive("ball_max_gate_m", t.ball_max_gate_m);
    r.integer("ball_confirm_hits", t.ball_confirm_hits);
    r.positive("ball_track_timeout_s", t.ball_track_timeout_s);
    r.positive("ball_switch_s", t.ball_switch_s);
    r.positive("robot_meas_noise_m", t.robot_meas_noise_m);
    r.positive("robot_accel_noise_mps2", t.robot_accel_noise_mps2);
    r.positive("robot_gate_m", t.robot_gate_m);
    r.positive("robot_timeout_s", t.robot_timeout_s);
    r.boolean("use_tracker_packets", t.use_tracker_packets);
    r.positive("tracker_timeout_s", t.tracker_timeout_s);
    r.finish();
  }
  if (j.contains("events") && error.empty()) {
    EventConfig& e = c.events;
    Reader r(j.at("events"), what + ": events", error);
    r.positive("fit_window_s", e.fit_window_s);
    r.positive("kick_min_dv_mps", e.kick_min_dv_mps);
    r.positive("kick_min_speed_mps", e.kick_min_speed_mps);
    r.positive("kick_robot_distance_m", e.kick_robot_distance_m);
    r.positive("kick_max_heading_error_rad", e.kick_max_heading_error_rad);
    r.positive("kick_max_restitution", e.kick_max_restitution);
    r.non_negative("kick_refractory_s", e.kick_refractory_s);
    r.positive("chip_min_height_m", e.chip_min_height_m);
    r.positive("touch_distance_m", e.touch_distance_m);
    r.positive("release_distance_m", e.release_distance_m);
    r.non_negative("touch_min_dv_mps", e.touch_min_dv_mps);
    r.positive("control_max_speed_mps", e.control_max_speed_mps);
    r.non_negative("control_min_s", e.control_min_s);
    r.non_negative("possession_gain_s", e.possession_gain_s);
    r.non_negative("shot_goal_margin_m", e.shot_goal_margin_m);
    r.non_negative("shot_min_arrival_mps", e.shot_min_arrival_mps);
    r.positive("pass_lane_m", e.pass_lane_m);
    r.non_negative("pass_lead_max_s", e.pass_lead_max_s);
    r.positive("goal_match_window_s", e.goal_match_window_s);
    r.positive("pass_max_s", e.pass_max_s);
    r.finish();
    if (error.empty() && e.release_distance_m < e.touch_distance_m) {
      error = what + ": events: key 'release_distance_m': must not be less than touch_distance_m";
    }
  }
  if (j.contains("sampling") && error.empty()) {
    Reader r(j.at("sampling"), what + ": sampling", error);
    r.non_negative("offside_sample_hz", c.sampling.offside_sample_hz);
    r.non_negative("tracked_sample_hz", c.sampling.tracked_sample_hz);
    r.finish();
  }
  if (!error.empty()) return Error{error};
  return c;
}

Result<AnalysisConfig> load_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the configuration file"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_config(ss.str(), path);
}

}  // namespace kickscope::analysis
