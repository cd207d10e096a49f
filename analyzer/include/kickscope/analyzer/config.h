// Thresholds of the match analysis (tracking, events, sampling) with defaults, loadable from a JSON file.
//
// Every default is explained in docs/analysis.md; data/analysis/default_config.json lists them all.
#pragma once

#include <string>

#include "kickscope/core/field.h"
#include "kickscope/core/result.h"

namespace kickscope::analysis {

/// Kalman tracking of the ball and the robots from raw camera detections.
struct TrackingConfig {
  double ball_min_confidence = 0.1;    ///< detections below are ignored
  double ball_meas_noise_m = 0.004;    ///< 1-sigma position noise of one ball detection
  double ball_accel_noise_mps2 = 1.0;  ///< white-acceleration density of the constant-velocity model
  double ball_gate_m = 0.15;           ///< association radius for a track updated one frame ago
  double ball_max_speed_mps = 8.0;     ///< gate grows by this speed times the time without update
  double ball_max_gate_m = 1.0;        ///< upper bound of the grown gate
  int ball_confirm_hits = 3;           ///< detections before a candidate track can become the ball
  double ball_track_timeout_s = 1.0;   ///< longest gap bridged by one track
  double ball_switch_s = 0.1;          ///< primary track silent for longer: another confirmed one may take over
  double robot_meas_noise_m = 0.003;
  double robot_accel_noise_mps2 = 6.0;
  double robot_gate_m = 0.5;        ///< larger jumps of one robot id restart its track
  double robot_timeout_s = 1.0;     ///< robots not seen for longer are dropped
  bool use_tracker_packets = true;  ///< prefer tracker packets (type 5) while they arrive
  double tracker_timeout_s = 0.5;   ///< no tracker packet for longer: fall back to raw detections
  bool operator==(const TrackingConfig&) const = default;
};

/// Touches, kicks and their classification.
struct EventConfig {
  double fit_window_s = 0.1;                ///< velocity fits before/after a candidate kick onset
  double kick_min_dv_mps = 0.8;             ///< velocity change that makes a kick
  double kick_min_speed_mps = 1.0;          ///< ball speed right after a kick
  double kick_robot_distance_m = 0.25;      ///< kicker centre to ball at the onset
  double kick_max_heading_error_rad = 0.6;  ///< kick direction to the kicker's heading (robots with orientation)
  double kick_max_restitution = 0.8;        ///< rebounds off robots keep at most this share of the relative speed
  double kick_refractory_s = 0.25;          ///< no second kick onset of one robot sooner than this (> 2 fit windows)
  double chip_min_height_m = 0.05;          ///< visible (z) height that makes a kick a chip
  double touch_distance_m = 0.13;           ///< robot centre to ball: contact starts
  double release_distance_m = 0.2;          ///< robot centre to ball: contact ends (hysteresis)
  double touch_min_dv_mps = 0.4;            ///< velocity change over a contact that makes it a touch
  double control_max_speed_mps = 1.0;       ///< a slow ball next to a robot is controlled by it
  double control_min_s = 0.05;              ///< ... for at least this long
  double possession_gain_s = 0.15;          ///< opponent control needed to take possession without a kick
  double shot_goal_margin_m = 0.3;          ///< beyond the posts, along the goal line (mis-hit shots at a post)
  double shot_wide_margin_m = 1.5;          ///< beyond the posts: farther out is no shot, from the margin on wide
  double shot_min_arrival_mps = 3.0;        ///< the ball must still be this fast at the goal line to be a shot
  double pass_lane_m = 0.5;                 ///< a teammate this close beside a kick's path is its target
  double pass_aim_tol_rad = 0.12;           ///< ... plus this angle's miss at its distance (a passer's aim)
  double pass_lead_max_s = 0.5;             ///< longest look-ahead of a receiver's motion for the target
  double goal_match_window_s = 15.0;        ///< a goal is matched to a kick at most this long before it
  double pass_max_s = 6.0;                  ///< reception later than this after the kick: no pass
  /// Kick direction to the heading of a kicker that had the ball at its front just before the onset (on real
  /// vision, off-centre kicks, kicks at the boundary and chips seen by two cameras leave up to 52 degrees off).
  double kick_front_max_heading_error_rad = 1.0;
  bool operator==(const EventConfig&) const = default;
};

/// Sampling of running play.
struct SamplingConfig {
  double offside_sample_hz = 10.0;
  double tracked_sample_hz = 10.0;  ///< 0: no tracked samples stored
  bool operator==(const SamplingConfig&) const = default;
};

struct AnalysisConfig {
  FieldGeometry field = ssl_2024::division_b();  ///< until a geometry packet says otherwise
  TrackingConfig tracking;
  EventConfig events;
  SamplingConfig sampling;
};

/// Parses the JSON text of a configuration file; unknown keys are errors. `what` names the source in
/// messages ("what: key 'x': message").
Result<AnalysisConfig> parse_config(const std::string& json_text, const std::string& what);
/// Reads and parses a configuration file.
Result<AnalysisConfig> load_config(const std::string& path);

}  // namespace kickscope::analysis
