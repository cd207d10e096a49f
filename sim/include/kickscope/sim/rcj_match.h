// A simulated RoboCupJunior 2 v 2 match running the robots' firmware (firmware::rcj::Brain), written as an
// SSL-format log (vision, geometry, referee, telemetry with the firmware's pose estimate) plus a truth file.
#pragma once

#include <cstdint>
#include <string>

#include "kickscope/core/result.h"
#include "kickscope/sim/match.h"
#include "kickscope/sim/rcj_referee.h"
#include "kickscope/sim/rcj_sensors.h"
#include "kickscope/sim/rcj_world.h"
#include "kickscope/sim/truth.h"
#include "kickscope/sim/vision.h"

namespace kickscope::sim {

struct RcjSimConfig {
  uint64_t seed = 1;
  double duration_s = 120.0;  ///< playing time of both halves together
  double half_time_break_s = 5.0;
  std::string out_path;  ///< <name>.log or <name>.log.gz; truth: <name>.truth.jsonl
  int gzip_level = 1;
  int robots_per_team = 2;    ///< 1 or 2 (slot 0 attacker, slot 1 defender)
  double physics_hz = 400.0;  ///< internal step
  int control_divider = 4;    ///< Brain::step every this many physics steps (100 Hz)
  double vision_hz = 60.0;    ///< per camera (two cameras, one per half, as SSL Division B)
  double referee_hz = 10.0;
  double telemetry_hz = 50.0;  ///< telemetry records and truth poses
  double camera_overlap_m = 0.2;
  double radio_byte_loss = 0.0;  ///< probability that a radio byte is lost on the way to the teammate
  VisionNoise vision;            ///< the overhead vision of the log (not seen by the robots)
  RcjSensorNoise sensors;
  RcjRobotParams robot;
  BallParams ball = rcj_ball_params();
  RcjRefereeConfig referee;  ///< field, durations and names are overwritten from the fields above
  std::string yellow_name = "RCJ Yellow";
  std::string blue_name = "RCJ Blue";
};

/// Checks a configuration; errors read "<option>: <what>" with the option's command-line name.
Status validate(const RcjSimConfig& config);

/// What a finished run reports (counts from the ground truth).
struct RcjSimSummary {
  uint32_t yellow_score = 0;
  uint32_t blue_score = 0;
  TruthCounts counts;
  uint32_t lack_of_progress = 0;
  uint32_t out_of_bounds = 0;
  double simulated_s = 0.0;
  uint64_t records = 0;
  uint64_t log_bytes = 0;
  std::string log_path;
  std::string truth_path;
};

/// The geometry packet of the RoboCupJunior field: its size, the outer line, penalty areas and centre circle,
/// and the overhead cameras.
GeometryPacket rcj_geometry_packet(const FieldGeometry& field, const std::vector<Camera>& cameras,
                                   const BallParams& ball);

/// Simulates the match and writes the log and the truth file (both appear only when complete). Extra truth
/// lines besides sim/truth.h's events: "robot_poses" (every robot's true pose at the telemetry rate, at the
/// same times as the telemetry samples), "lack_of_progress" and "out_of_bounds".
Result<RcjSimSummary> run_rcj_match(const RcjSimConfig& config);

}  // namespace kickscope::sim
