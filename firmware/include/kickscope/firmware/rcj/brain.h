// The RoboCupJunior robot's main loop (docs/sources.md): sensors in, actuators out, one call per control tick,
// with every algorithm of the seed behind it; no heap, no exceptions, deterministic.
//
// Per tick: dead reckoning from the last duties, sonar localisation (localize.h), obstacle map update
// (obstacle_map.h), teammate messages (radio.h), ball from the camera (ball.h) and the tilt servo, role
// assignment, then the role's behaviour: the attacker follows the waypoint path around the ball (waypoints.h)
// with circle avoidance (avoid.h), dribbles and kicks (line_kick.h); the defender guards the point in front of
// its own goal level with the ball and clears a ball that comes near; the line guard overrides both. Then the
// compass-compensated diagonal drive (drive.h) and the message for the teammate.
#pragma once

#include <array>
#include <cstdint>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/control/wire.h"
#include "kickscope/firmware/rcj/avoid.h"
#include "kickscope/firmware/rcj/ball.h"
#include "kickscope/firmware/rcj/drive.h"
#include "kickscope/firmware/rcj/field_model.h"
#include "kickscope/firmware/rcj/line_kick.h"
#include "kickscope/firmware/rcj/localize.h"
#include "kickscope/firmware/rcj/obstacle_map.h"
#include "kickscope/firmware/rcj/radio.h"
#include "kickscope/firmware/rcj/robot_io.h"
#include "kickscope/firmware/rcj/waypoints.h"

namespace kickscope::firmware::rcj {

struct BrainConfig {
  RobotGeometry geometry;
  float field_length_m = 2.43f;  ///< inside the walls
  float field_width_m = 1.82f;
  float goal_width_m = 0.60f;
  Role initial_role = Role::kAttacker;
  /// Goal geometry the sonars see: the mouth lies `goal_line_from_wall_m` inside the end wall (on the outer
  /// white line, RoboCupJunior field_specification) and the goal's back wall `goal_depth_m` behind the mouth.
  float goal_depth_m = 0.074f;
  float goal_line_from_wall_m = 0.12f;
  float outer_area_m = 0.12f;  ///< the outer white line lies this far inside every wall
  float ball_radius_m = 0.021f;
  float max_power = 0.8f;          ///< drive power limit (fraction of full duty)
  float ball_memory_s = 1.0f;      ///< a ball not seen for longer is unknown (unless the teammate sees it)
  float guard_distance_m = 0.40f;  ///< defender: in front of its goal mouth by this much (outside the 0.25 m area)
  float clear_radius_m = 0.35f;    ///< defender: attacks a ball this near its guard point
  /// Turn effort limit while the ball is in the mouth (effort 0.2 turns at about 2 rad/s: the dribbler loses
  /// the ball on hard turns).
  float dribble_max_turn = 0.2f;
  LocalizerConfig localizer;
  ObstacleMapConfig map;
  DriveConfig drive;
  BallPathConfig ball_path;
  AvoidConfig avoid;
  TiltConfig tilt;
  LineGuardConfig line;
  KickConfig kick;
  RoleConfig roles;
};

/// The FieldModel the brain's sonar algorithms assume for `config`.
FieldModel field_model(const BrainConfig& config);

/// Public contract used by the simulator (the private part belongs to the firmware and may grow).
class Brain {
 public:
  explicit Brain(const BrainConfig& config);
  /// Starts from a known pose (placed by hand at kick-off): the localiser's last estimate.
  void reset(float x_m, float y_m, float heading_rad);
  /// One control tick; `dt_s` since the previous call (the simulator calls at 100 Hz).
  Actuators step(const Sensors& sensors, const GameState& game, float dt_s);
  /// What the robot believes after the last step.
  const Estimate& estimate() const { return estimate_; }

  /// Internals, for tests and telemetry.
  const ObstacleMap& obstacle_map() const { return map_; }
  const SonarLocalizer& localizer() const { return localizer_; }
  const WaypointStack& path() const { return path_; }
  bool teammate_heard() const { return have_mate_; }

 private:
  static constexpr size_t kMaxObstaclePoints = 96;

  struct Motion {
    Vec2f target_m{0.0f, 0.0f};
    float heading_rad = 0.0f;
    bool avoid = true;     ///< steer around mapped obstacles
    bool stop_at = false;  ///< slow down into the target (guard point) instead of driving through
    bool spin = false;     ///< no target: turn on the spot to search
  };

  void read_radio(const Sensors& sensors, const GameState& game);
  void update_ball(const Sensors& sensors, const Vec2f& pos, float heading);
  Motion attack(const Sensors& sensors, const GameState& game, const Vec2f& pos, float heading);
  Motion defend(const Sensors& sensors, const GameState& game, const Vec2f& pos, float heading);
  Motion approach_ball(const GameState& game, const Vec2f& pos);
  Vec2f localize(const Sensors& sensors, const GameState& game, float heading, float dt);
  void map_obstacles(const Sensors& sensors, const Vec2f& pos, float heading);
  void behave(const Sensors& sensors, const GameState& game, const Vec2f& pos, float heading, float dt, Actuators& out);
  Vec2f around_obstacles(const Motion& m, const Vec2f& pos);

  BrainConfig config_;
  Estimate estimate_;
  FieldModel field_;
  BallPathConfig ball_path_;  ///< config_.ball_path with the field's size
  SonarLocalizer localizer_;
  ObstacleMap map_;
  DriveController drive_;
  WaypointStack path_;
  LineGuard line_;
  RoleAssigner roles_;
  control::OmniKinematics kinematics_;
  wire::LegacyDecoder decoder_;
  uint8_t decoder_address_ = 0;
  std::array<Vec2f, kMaxObstaclePoints> obstacles_{};
  MotorDuties duties_{};
  AvoidSide avoid_side_ = AvoidSide::kStraight;  ///< the side taken last tick (kept with hysteresis)
  float t_s_ = 0.0f;
  bool fixed_x_ = false;  ///< each axis has accepted a fix since the last reset
  bool fixed_y_ = false;
  bool own_ball_ = false;  ///< the ball estimate comes from this robot's camera
  bool ever_seen_ball_ = false;
  float search_dir_ = 0.0f;  ///< +1 / -1 while turning on the spot to find the ball, 0 otherwise
  float ball_seen_t_s_ = -1e9f;
  Vec2f ball_m_{0.0f, 0.0f};
  Vec2f path_ball_m_{0.0f, 0.0f};  ///< the ball position the current path was planned for
  bool have_mate_ = false;
  float mate_t_s_ = -1e9f;
  TeamMessage mate_;
};

}  // namespace kickscope::firmware::rcj
