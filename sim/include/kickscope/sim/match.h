// Running a whole simulated match: configuration, validation, and the log + ground-truth files it writes.
#pragma once

#include <cstdint>
#include <string>

#include "kickscope/core/result.h"
#include "kickscope/sim/ball.h"
#include "kickscope/sim/robot_model.h"
#include "kickscope/sim/truth.h"
#include "kickscope/sim/vision.h"

namespace kickscope::sim {

/// Unix time of the simulated clock's zero: 2026-07-01 10:00:00 UTC (fixed, so files are deterministic).
inline constexpr double kSimEpochUnixS = 1782900000.0;

struct SimConfig {
  char division = 'B';       ///< 'A' or 'B'
  int players_per_team = 6;  ///< 1..11
  uint64_t seed = 1;
  double duration_s = 600.0;  ///< playing time of both halves together (breaks and kick-off set-up extra)
  std::string out_path;       ///< <name>.log or <name>.log.gz (gzip from the name); truth: <name>.truth.jsonl
  int gzip_level = 1;         ///< gzip level for .gz output (1-3: ISA-L on a thread of its own; 4-9: zlib)
  bool tracker = false;       ///< also write tracker packets (type 5) from the true state
  VisionNoise noise;
  double camera_overlap_m = 0.4;
  std::string yellow_name = "KS Yellow";
  std::string blue_name = "KS Blue";
  double half_time_break_s = 10.0;
  /// Internal step. At 200 Hz the stiffest mode of the robot model (rotation with all wheels gripping:
  /// 4 kv R^2 / (r^2 J), about 200 /s) is still damped by the explicit step (k dt = 1.0 < 2); a fast free ball
  /// is substepped against the goal frames (kMaxBallStepM in match.cpp).
  double physics_hz = 200.0;
  int control_divider = 1;  ///< the robot controllers (and their sensors) run every this many steps (200 Hz)
  double ai_hz = 60.0;      ///< team AI per team, on the delayed noisy vision view
  double vision_hz = 60.0;  ///< per camera
  double referee_hz = 20.0;
  double telemetry_hz = 100.0;         ///< decimated control-rate telemetry (type 10100); 0: none
  double vision_processing_s = 0.005;  ///< capture -> sent
  double network_delay_s = 0.001;      ///< sent -> received (the log's receiver time)
  double ai_view_delay_s = 0.03;       ///< age of the world view the team AI acts on
  /// The command link from the team AI to its robots: each command arrives link_latency_s + U(0, link_jitter_s)
  /// after it was sent (at the first control tick from then on; a later command that overtakes an earlier one
  /// replaces it) or is lost with probability link_loss. All zero: every command arrives in the step it is sent
  /// (the default). Telemetry records the command as sent; the truth file records the link when it is not the
  /// default. Drawn from a stream of its own (from the seed), so the other streams stay as they are.
  double link_latency_s = 0.0;
  double link_jitter_s = 0.0;
  double link_loss = 0.0;
  BallParams ball;
  RobotParams robot;
};

/// Everything a finished run reports; counts come from the ground truth.
struct SimSummary {
  uint32_t yellow_score = 0;
  uint32_t blue_score = 0;
  TruthCounts counts;
  double simulated_s = 0.0;  ///< log time span, breaks included
  uint64_t records = 0;
  uint64_t log_bytes = 0;  ///< uncompressed
  std::string log_path;
  std::string truth_path;
};

/// Checks a configuration; errors read "<option>: <what>" with the option's command-line name.
Status validate(const SimConfig& config);

/// `<name>.truth.jsonl` for `<name>.log` or `<name>.log.gz`.
std::string truth_path_for(const std::string& log_path);

/// Simulates the match and writes the log and the truth file (both appear only when complete).
/// Errors: invalid configuration (see validate), output not writable.
Result<SimSummary> run_match(const SimConfig& config);

/// A short default match for `kickscope demo`: Division B, 6 v 6, 120 s of play, seed 7, plain log.
SimConfig demo_config(const std::string& out_path);

}  // namespace kickscope::sim
