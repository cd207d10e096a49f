// Scripted single-robot scenarios for controller regression runs: the AI side (a command sequence or a skill
// from firmware/skills.h) at its own rate, a delayed radio link, the firmware RobotController at the control
// rate and the slip model of robot_model.h; the result is the command/truth trace plus scenario metrics.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/result.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/sim/ball.h"
#include "kickscope/sim/ball_follow_scenario.h"
#include "kickscope/sim/robot_model.h"

namespace kickscope::sim {

enum class ScenarioKind : uint8_t {
  kCommands,     ///< replay a local-velocity command sequence (scripted trapezoids, recorded commands)
  kHeadingStep,  ///< constant field velocity while the heading target steps (omega_to)
  kGoTo,         ///< go to a point around static obstacles (avoid_obstacles + velocity_to)
  kIntercept,    ///< drive to a rolling ball (intercept_point + velocity_to) until it is at the dribbler
  kPass,         ///< receive a pass, turn to a teammate, pass (pass_speed_mps); the teammate passes back; repeat
  kBallFollow,   ///< follow a ball on a prescribed path with g_c and g_o (ball_follow_scenario.h)
};

/// One knot of a command sequence: local velocity (x forward, y left, CCW) from t_s on.
struct CommandKnot {
  double t_s = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0, omega_radps = 0.0;
};

/// A heading target that holds from t_s on.
struct HeadingStep {
  double t_s = 0.0;
  double heading_rad = 0.0;
};

/// A pose in the field frame (metres, radians) at t_s.
struct PoseTrace {
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  double theta_rad = 0.0;
};

/// Where a real-log run takes its recorded inputs: one robot's commands and its tracked poses, cut to
/// [t_start_s, t_end_s] of the log (RobôCIn CSV exports, see docs/regress.md).
struct RecordedSource {
  std::string commands_csv;  ///< columns timestamp, robot_id, move_x, move_y, move_w (robot-local m/s, rad/s)
  std::string poses_csv;     ///< columns timestamp, team, robot_id, position_x, position_y (mm), position_w (rad)
  int robot_id = 0;
  std::string team = "allies";
  double t_start_s = 0.0, t_end_s = 0.0;
};

struct ScenarioSpec {
  ScenarioKind kind = ScenarioKind::kCommands;
  uint64_t seed = 1;  ///< sensor noise (encoders are exact counts; gyro and accelerometer noise)
  RobotParams robot;
  double duration_s = 1.0;
  double physics_dt_s = 1.0 / 400.0;
  int physics_steps_per_control = 2;  ///< control period = physics_dt_s * this
  double ai_rate_hz = 60.0;
  double command_latency_s = 0.04;  ///< AI send time to robot receive time
  Vec2 start_pos_m = Vec2::Zero();
  double start_theta_rad = 0.0;

  // kCommands: knots sorted by t_s; linear interpolation between knots, or hold the last knot when `hold`.
  std::vector<CommandKnot> commands;
  bool hold = false;

  // A real-log run (kCommands): the recorded motion the simulated one is compared with, times from the start of
  // the cut; empty for scripted runs.
  std::vector<PoseTrace> recorded_poses;

  // kHeadingStep
  Vec2 field_vel_mps = Vec2::Zero();
  std::vector<HeadingStep> heading_steps;  ///< sorted by t_s; heading 0 before the first
  double heading_gain_per_s = 6.0;
  double heading_tol_rad = 0.05;  ///< settling band of heading_settling_s

  // kGoTo and kIntercept (the AI's own limits, field frame)
  control::ProfileLimits ai_limits{2.0f, 2.0f};
  Vec2 target_m = Vec2::Zero();
  std::vector<Vec2> obstacles_m;
  double clearance_m = 0.25;   ///< avoid_obstacles clearance (centre to centre)
  double target_tol_m = 0.05;  ///< reached when the centre is this close

  // kIntercept
  BallParams ball;
  Vec2 ball_pos_m = Vec2::Zero();
  Vec2 ball_vel_mps = Vec2::Zero();
  double reach_m = 0.03;  ///< ball counts as reached within this of the dribbler face (ball_at_dribbler)

  // kPass: the first pass comes from ball_pos_m at ball_vel_mps; the robot passes to each teammate in turn. A
  // teammate collects the ball within pass_tol_m of its spot and at once passes back to the robot.
  std::vector<Vec2> pass_targets_m;
  double pass_tol_m = 0.15;
  double aim_tol_rad = 0.03;  ///< kick only when facing the teammate this well

  // kBallFollow (also uses ball_pos_m, ball_vel_mps and the start pose)
  BallFollowSpec ball_follow;
};

/// A local velocity (vx forward m/s, vy left m/s, omega CCW rad/s) at t_s.
struct VelocitySample {
  double t_s = 0.0;
  Vec3 vel = Vec3::Zero();
};

struct ScenarioTrace {
  std::vector<VelocitySample> command;  ///< as the AI sent it (AI clock)
  std::vector<VelocitySample> truth;    ///< true local velocity at the control rate
  std::vector<PoseTrace> poses;         ///< true pose at the control rate
  /// Scenario metrics by name (see docs/regress.md); NaN where not reached (e.g. target never reached).
  std::map<std::string, double> metrics;
};

/// Runs `spec` with a firmware RobotController built from `controller` (its PID sample times are replaced by
/// the control period). Deterministic for a given spec, controller and build.
ScenarioTrace run_scenario(const ScenarioSpec& spec, const firmware::ControllerConfig& controller);

/// Reads a real-log run's inputs into `spec`: the commands (held between samples), the recorded poses, the start
/// pose (first recorded pose) and the duration. Errors read "path:offset: message" or "path: message".
Status load_recorded(const RecordedSource& source, ScenarioSpec& spec);

/// The command of a kCommands sequence at t_s.
CommandKnot command_at(const std::vector<CommandKnot>& knots, bool hold, double t_s);

}  // namespace kickscope::sim
