// The simulated RoboCupJunior world: field walls, 4-wheel omni robots driven by motor duties (first-order
// motors), dribbler, solenoid kicker, the ball, and the contacts between them.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/world.h"
#include "kickscope/firmware/rcj/robot_io.h"
#include "kickscope/sim/ball.h"

namespace kickscope::sim {

namespace rcj = firmware::rcj;

/// Wheel i's mounting angle (robot_io.h: motor 0 front-left +45 deg, 1 +135, 2 +225, 3 +315).
double rcj_wheel_angle_rad(int wheel);

/// Physical parameters of the RoboCupJunior robot and ball beyond robot_io.h's RobotGeometry.
struct RcjRobotParams {
  rcj::RobotGeometry geometry;
  /// Motor response: the wheel rim speed follows duty * max_wheel_speed with this time constant (a 320 rpm
  /// gear motor with a 50 mm wheel reaches 63 % of its speed in about 80 ms).
  double motor_time_constant_s = 0.08;
  /// The ball-capturing zone: the hull is cut flat this far behind the circle's front (RoboCupJunior Open
  /// rules: at most 1.5 cm into the convex hull), over this width.
  double mouth_depth_m = 0.015;
  double mouth_width_m = 0.07;
  double dribbler_min_duty = 0.3;        ///< below: the roller does not hold the ball
  double dribbler_capture_mps = 1.2;     ///< relative ball speed the spinning roller still catches
  double dribbler_lose_omega_radps = 5;  ///< the ball slips out of the mouth when the robot turns faster
  double kick_speed_mps = 2.5;           ///< ball speed the 12 V solenoid adds along the heading
  double kicker_recharge_s = 1.0;        ///< capacitor recharge after each kick (fired with or without ball)
  double height_m = 0.2;                 ///< for the vision log only
};

/// Ball defaults for the RoboCupJunior ball (42 mm, rolling on carpet; the walls have a foam-like matte finish).
BallParams rcj_ball_params();

/// The walls of the RoboCupJunior field: the four boundary walls at 0.12 m outside the outer line (2.43 x
/// 1.82 m inside) and each goal's side and back walls (0.60 m wide, 0.074 m deep, 0.02 m thick) standing in the
/// outer area behind the goal line; the same representation as sim::field_walls.
std::vector<WallSegment> rcj_field_walls(const FieldGeometry& field);

/// One robot's true state.
struct RcjRobot {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  double theta_rad = 0.0;
  Vec2 vel_mps = Vec2::Zero();  ///< field frame
  double omega_radps = 0.0;
  std::array<double, rcj::kMotorCount> wheel_speed_mps{};  ///< rim speed along each wheel's drive direction
  rcj::Actuators command;                                  ///< the actuators as last commanded
  double kicker_ready_s = 0.0;
  bool ball_contact = false;
  bool on_wall = false;  ///< touched a boundary wall during the last step
};

/// Body velocity (local frame: vx, vy m/s, omega rad/s) from the four wheel rim speeds by the least-squares
/// inverse of the omni kinematics v_i = d_i . v + R omega, d_i = (-sin a_i, cos a_i).
Vec3 rcj_body_velocity(const std::array<double, rcj::kMotorCount>& wheel_speed_mps, double wheel_base_radius_m);
/// The wheel rim speeds that produce the local body velocity (vx, vy, omega).
std::array<double, rcj::kMotorCount> rcj_wheel_speeds(const Vec3& local_vel, double wheel_base_radius_m);

/// What happened to the ball during a step (for the ground truth).
struct RcjStepEvents {
  struct Touch {
    size_t robot;
    bool kick;
    Vec2 ball_vel_mps;
  };
  std::vector<Touch> touches;  ///< contact starts and kicks, in robot order
};

/// The physical world: robots, ball and walls. step() advances everything by dt_s.
class RcjWorld {
 public:
  RcjWorld(const FieldGeometry& field, const RcjRobotParams& robot, const BallParams& ball);

  std::vector<RcjRobot>& robots() { return robots_; }
  const std::vector<RcjRobot>& robots() const { return robots_; }
  BallState& ball() { return ball_; }
  const BallState& ball() const { return ball_; }
  const std::vector<WallSegment>& walls() const { return walls_; }
  const FieldGeometry& field() const { return field_; }
  const RcjRobotParams& robot_params() const { return robot_; }
  const BallParams& ball_params() const { return ball_params_; }

  /// Index of the robot whose dribbler holds the ball.
  std::optional<size_t> holder() const { return holder_; }
  /// Whether the ball touches the front face of robot i inside the mouth (the possession sensor's view).
  bool ball_in_mouth(size_t i) const;

  /// Places a robot by hand: at rest, wheels stopped.
  void place_robot(size_t i, const Vec2& pos_m, double theta_rad);
  /// Places the ball at rest (the holder lets go).
  void place_ball(const Vec2& pos_m);

  /// Advances by dt_s at time t_s (seconds since the start, for the kicker's recharge).
  RcjStepEvents step(double t_s, double dt_s);

 private:
  void step_robots(double dt_s);
  void resolve_robot_contacts();
  void step_ball(double t_s, double dt_s, RcjStepEvents& events);

  FieldGeometry field_;
  RcjRobotParams robot_;
  BallParams ball_params_;
  std::vector<WallSegment> walls_;
  std::vector<RcjRobot> robots_;
  BallState ball_;
  std::optional<size_t> holder_;
};

}  // namespace kickscope::sim
