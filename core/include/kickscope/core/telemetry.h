// Robot command and telemetry samples: what the AI commanded and what the robot measured, SI units.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "kickscope/core/world.h"

namespace kickscope {

inline constexpr int kMaxWheels = 4;

/// Robot status flags, after the KIKS 2024 TDP status-LED table (section 2.2, docs/sources.md).
enum class RobotStatus : uint8_t { kOk = 0, kLowBattery = 1, kInternalCommError = 2, kNoAiLink = 3 };

/// One control-rate sample of one robot. Local frame: x forward (towards the dribbler), y left, CCW positive.
struct RobotTelemetry {
  double t_s = 0.0;  ///< Unix seconds (simulated clock in simulated logs)
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec3 cmd_local_vel = Vec3::Zero();  ///< commanded (vx m/s, vy m/s, omega rad/s)
  double cmd_kick_speed_mps = 0.0;    ///< 0: no kick
  bool cmd_chip = false;
  double cmd_dribbler_rpm = 0.0;
  int num_wheels = 4;
  std::array<double, kMaxWheels> wheel_speed_radps{};  ///< encoder readings
  double gyro_z_radps = 0.0;                           ///< the rate at t_s
  /// The mean acceleration since the robot's previous sample (what an integral of the samples needs; the
  /// simulator's robots average their IMU's control-rate readings).
  Vec2 accel_local_mps2 = Vec2::Zero();
  /// The firmware's own velocity estimate (local vx m/s, vy m/s, omega rad/s); none when the firmware makes no
  /// such estimate (the RoboCupJunior robot has no wheel encoders).
  std::optional<Vec3> est_local_vel;
  /// The firmware's own pose estimate (field frame: x m, y m, heading rad), when it localises itself (the
  /// RoboCupJunior robots do; SSL robots get their pose from vision).
  std::optional<Vec3> est_pose;
  double battery_v = 0.0;
  RobotStatus status = RobotStatus::kOk;
  bool operator==(const RobotTelemetry&) const = default;
};

/// A command sent to a robot, as a dataset records it (no telemetry from the robot): robot frame as above.
struct RobotCommand {
  double t_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t robot_id = 0;
  Vec3 vel_local = Vec3::Zero();  ///< vx, vy (m/s), omega (rad/s)
  double kick_speed_mps = 0.0;    ///< 0: no kick asked for
  bool chip = false;
  bool dribbler = false;
  bool operator==(const RobotCommand&) const = default;
};

}  // namespace kickscope
