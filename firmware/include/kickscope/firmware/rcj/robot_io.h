// The RoboCupJunior robot's hardware boundary: what its sensors report and what its actuators are told, one
// struct each per control tick, shared by the firmware (docs/sources.md) and the simulator that runs it.
//
// Frames and units. Field: the SSL field frame (origin at the centre spot, x along the 2.43 m length, y along
// the 1.82 m width, metres). Robot body frame: x forward (the kicker side), y to the left. Angles CCW, radians.
// Real hardware indices: sonar i looks at i * 30 degrees CCW from the robot's front (sonar 0 forward, sonar 3
// left, 6 back, 9 right); motors are numbered 0 front-left (+45 deg), 1 rear-left (+135), 2 rear-right (+225),
// 3 front-right (+315), each wheel's positive drive direction 90 degrees CCW from its mounting angle.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace kickscope::firmware::rcj {

inline constexpr int kSonarCount = 12;
inline constexpr int kMotorCount = 4;
inline constexpr int kLineSensorCount = 3;    ///< front, left, right modules (seed 000, bottom layer)
inline constexpr size_t kRadioMaxBytes = 48;  ///< one tick's bytes to or from the teammate

inline constexpr float kSonarSpacingRad = 0.5235987755982988f;  ///< 30 degrees
inline constexpr float kSonarMaxRangeM = 3.0f;                  ///< beyond: no echo

/// A Pixy-style camera: 320 x 200 pixels, 75 x 47 degrees field of view, on a servo tilting upwards from
/// looking straight along the floor (tilt 0) to tilt_max; mounted at `height_m` on the robot's axis.
struct CameraModel {
  int width_px = 320;
  int height_px = 200;
  float hfov_rad = 1.3089969f;  ///< 75 degrees
  float vfov_rad = 0.8203047f;  ///< 47 degrees
  float height_m = 0.14f;
  float tilt_min_rad = -0.7853982f;  ///< -45 degrees: looking down in front of the robot
  float tilt_max_rad = 0.2617994f;   ///< +15 degrees
};

/// Fixed geometry of the robot (defaults: the seed's robot; RoboCupJunior Open limits Ø 0.18 m).
struct RobotGeometry {
  float radius_m = 0.09f;
  float wheel_radius_m = 0.025f;       ///< 50 mm omni wheels
  float wheel_base_radius_m = 0.075f;  ///< robot centre to wheel contact
  float max_wheel_speed_mps = 0.84f;   ///< 320 rpm at 12 V on 50 mm wheels
  float sonar_mount_radius_m = 0.08f;  ///< sonars sit on this circle; ranges are measured from it
  float sonar_cone_rad = 0.2617994f;   ///< full cone angle, about 15 degrees
  CameraModel camera;
};

/// One tick of sensor readings, as the microcontroller sees them.
struct Sensors {
  float t_s = 0.0f;
  /// Range from sonar i to the nearest echo in its cone (metres, measured from the mount circle); a value
  /// <= 0 means no echo (nothing within kSonarMaxRangeM, or the reading was lost).
  std::array<float, kSonarCount> sonar_range_m{};
  /// Compass heading: the robot's front, CCW from the field +x axis, wrapped to [-pi, pi). Noisy and pulled by
  /// the motors' magnetic fields.
  float compass_rad = 0.0f;
  /// The ball blob as the camera reports it (pixel coordinates, origin top-left, y down); valid only when
  /// `ball_seen`.
  bool ball_seen = false;
  float ball_x_px = 0.0f;
  float ball_y_px = 0.0f;
  float ball_width_px = 0.0f;
  float ball_height_px = 0.0f;
  /// The servo's current tilt (radians, 0 = optical axis parallel to the floor, positive = up).
  float camera_tilt_rad = 0.0f;
  /// Line modules: true while the module sees a white line under it.
  std::array<bool, kLineSensorCount> line{};
  /// The ball-possession light sensor: the ball is in the dribbler's mouth.
  bool ball_in_mouth = false;
  /// Bytes received from the teammate since the last tick (the framing of core/control/wire.h).
  std::array<uint8_t, kRadioMaxBytes> radio_rx{};
  size_t radio_rx_len = 0;
};

/// One tick of actuator commands.
struct Actuators {
  /// Motor duty in [-1, 1] per real motor index (positive: the wheel's positive drive direction).
  std::array<float, kMotorCount> motor_duty{};
  bool kick = false;           ///< fire the solenoid this tick (the simulator enforces its recharge time)
  float dribbler_duty = 0.0f;  ///< [0, 1]
  float camera_tilt_cmd_rad = 0.0f;
  std::array<uint8_t, kRadioMaxBytes> radio_tx{};
  size_t radio_tx_len = 0;
};

enum class Role : uint8_t { kAttacker, kDefender };

/// What the brain knows of the match (a RoboCupJunior robot hears the referee only by its start button; the
/// simulator tells it when play is on, like the button).
struct GameState {
  bool playing = false;  ///< false: stand still (before kick-off, after a goal until the restart, during damage)
  int attack_sign = 1;   ///< +1: we attack the goal at +x
  uint8_t robot_address = 1;
  uint8_t teammate_address = 2;
};

/// What the firmware believes, exported for telemetry and for measuring it against the simulator's truth.
struct Estimate {
  bool pos_valid = false;
  float x_m = 0.0f;
  float y_m = 0.0f;
  float heading_rad = 0.0f;
  bool ball_valid = false;
  float ball_x_m = 0.0f;
  float ball_y_m = 0.0f;
  Role role = Role::kAttacker;
};

}  // namespace kickscope::firmware::rcj
