// The RoboCupJunior world: omni kinematics and motors, walls, dribbler and kicker.
#include <gtest/gtest.h>

#include <cmath>

#include "kickscope/core/units.h"
#include "kickscope/sim/rcj_world.h"

namespace kickscope::sim {
namespace {

RcjWorld one_robot_world(const Vec2& pos = Vec2::Zero(), double theta = 0.0) {
  RcjWorld w(rcj_2024::soccer_field(), RcjRobotParams{}, rcj_ball_params());
  RcjRobot r;
  r.team = TeamColor::kYellow;
  w.robots().push_back(r);
  w.place_robot(0, pos, theta);
  w.place_ball(Vec2(0.9, 0.7));  // out of the way
  return w;
}

void run(RcjWorld& w, double seconds, double t0 = 0.0) {
  const double dt = 1.0 / 400.0;
  for (int k = 0; k < static_cast<int>(std::lround(seconds / dt)); ++k) w.step(t0 + k * dt, dt);
}

TEST(RcjOmni, WheelAnglesFollowRobotIo) {
  EXPECT_NEAR(rad_to_deg(rcj_wheel_angle_rad(0)), 45.0, 1e-12);
  EXPECT_NEAR(rad_to_deg(rcj_wheel_angle_rad(3)), 315.0, 1e-12);
}

TEST(RcjOmni, KinematicsRoundTrip) {
  const Vec3 v(0.3, -0.2, 1.5);
  const Vec3 back = rcj_body_velocity(rcj_wheel_speeds(v, 0.075), 0.075);
  EXPECT_NEAR((back - v).norm(), 0.0, 1e-12);
}

TEST(RcjOmni, EqualDutiesRotateInPlace) {
  RcjWorld w = one_robot_world();
  for (float& d : w.robots()[0].command.motor_duty) d = 0.5f;
  run(w, 1.0);
  const RcjRobot& r = w.robots()[0];
  EXPECT_LT(r.pos_m.norm(), 1e-9);
  // Steady state: every rim at 0.5 * 0.84 m/s, omega = v / R = 5.6 rad/s (CCW: positive drive is CCW).
  EXPECT_NEAR(r.omega_radps, 0.5 * 0.84 / 0.075, 1e-3);
}

TEST(RcjOmni, DiagonalPairDrivesStraight) {
  // Motors 0 and 2 (the +45 / +225 degree pair) with opposite duties: the robot moves along wheel 0's drive
  // direction (135 degrees) without turning.
  RcjWorld w = one_robot_world();
  w.robots()[0].command.motor_duty = {0.6f, 0.0f, -0.6f, 0.0f};
  run(w, 0.5);
  const RcjRobot& r = w.robots()[0];
  EXPECT_NEAR(r.omega_radps, 0.0, 1e-12);
  EXPECT_NEAR(r.theta_rad, 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(r.pos_m.y(), r.pos_m.x()), deg_to_rad(135.0), 1e-9);
  EXPECT_NEAR(r.vel_mps.norm(), 0.5 * 0.6 * 2 * 0.84 * (1 - std::exp(-0.5 / 0.08)), 1e-3);
}

TEST(RcjOmni, ForwardPatternDrivesForward) {
  RcjWorld w = one_robot_world(Vec2::Zero(), kPi / 2);  // facing +y
  w.robots()[0].command.motor_duty = {-0.5f, -0.5f, 0.5f, 0.5f};
  run(w, 0.5);
  const RcjRobot& r = w.robots()[0];
  EXPECT_NEAR(r.pos_m.x(), 0.0, 1e-9);
  EXPECT_GT(r.pos_m.y(), 0.1);
}

TEST(RcjOmni, FirstOrderMotorResponse) {
  RcjWorld w = one_robot_world();
  w.robots()[0].command.motor_duty = {1.0f, 1.0f, 1.0f, 1.0f};
  run(w, 0.08);  // one time constant
  EXPECT_NEAR(w.robots()[0].wheel_speed_mps[0], 0.84 * (1.0 - std::exp(-1.0)), 1e-3);
}

TEST(RcjWalls, RobotsStopAtTheWall) {
  RcjWorld w = one_robot_world(Vec2(1.0, 0.6));
  w.robots()[0].command.motor_duty = {-1.0f, -1.0f, 1.0f, 1.0f};  // forward (+x) at full duty
  run(w, 2.0);
  const RcjRobot& r = w.robots()[0];
  EXPECT_NEAR(r.pos_m.x(), 1.215 - 0.09, 1e-6);  // wall 0.12 m beyond the line at 1.095
  EXPECT_TRUE(r.on_wall);
}

TEST(RcjWalls, BallBouncesOffTheSideWall) {
  RcjWorld w(rcj_2024::soccer_field(), RcjRobotParams{}, rcj_ball_params());
  w.place_ball(Vec2(0.0, 0.8));
  w.ball().vel_mps = Vec2(0.0, 1.0);
  restart_slide(w.ball());
  run(w, 0.3);
  EXPECT_LT(w.ball().vel_mps.y(), 0.0);                  // came back
  EXPECT_LE(w.ball().pos_m.y(), 0.91 - 0.021 + 1e-9);    // never inside the wall
  EXPECT_LT(std::abs(w.ball().vel_mps.y()), 0.5 * 1.0);  // restitution 0.5 plus friction
}

TEST(RcjWalls, BallStopsAtTheGoalBack) {
  RcjWorld w(rcj_2024::soccer_field(), RcjRobotParams{}, rcj_ball_params());
  w.place_ball(Vec2(0.9, 0.0));
  w.ball().vel_mps = Vec2(1.5, 0.0);
  restart_slide(w.ball());
  double max_x = 0.0;
  for (int k = 0; k < 400; ++k) {
    w.step(k / 400.0, 1.0 / 400.0);
    max_x = std::max(max_x, w.ball().pos_m.x());
  }
  EXPECT_GT(max_x, 1.095 + 0.021);                 // fully over the goal line
  EXPECT_LE(max_x, 1.095 + 0.074 - 0.021 + 1e-9);  // not through the goal back
}

TEST(RcjDribbler, HoldsTheBallAndLosesItOnAHardTurn) {
  RcjWorld w = one_robot_world();
  const double front = 0.09 - 0.015;
  w.place_ball(Vec2(front + 0.021 + 0.003, 0.0));
  RcjRobot& r = w.robots()[0];
  r.command.dribbler_duty = 1.0f;
  run(w, 0.05);
  ASSERT_TRUE(w.holder());
  EXPECT_TRUE(w.ball_in_mouth(0));
  // Drive forward: the ball comes along.
  r.command.motor_duty = {-0.4f, -0.4f, 0.4f, 0.4f};
  run(w, 0.5, 0.05);
  EXPECT_TRUE(w.holder());
  EXPECT_NEAR((w.ball().pos_m - w.robots()[0].pos_m).norm(), front + 0.021, 1e-6);
  // Spin hard: omega = 0.84 / 0.075 = 11 rad/s > 5 rad/s, the ball slips out.
  r.command.motor_duty = {1.0f, 1.0f, 1.0f, 1.0f};
  run(w, 0.5, 0.55);
  EXPECT_FALSE(w.holder());
}

TEST(RcjKicker, KicksOnceThenRecharges) {
  RcjWorld w = one_robot_world();
  w.place_ball(Vec2(0.09 - 0.015 + 0.021 + 0.002, 0.0));
  RcjRobot& r = w.robots()[0];
  r.command.kick = true;
  RcjStepEvents e = w.step(0.0, 1.0 / 400.0);
  ASSERT_EQ(e.touches.size(), 1u);
  EXPECT_TRUE(e.touches[0].kick);
  EXPECT_NEAR(w.ball().vel_mps.x(), 2.5, 1e-9);
  // Ball back in the mouth 0.5 s later: the solenoid is still recharging (1 s).
  w.place_ball(Vec2(0.09 - 0.015 + 0.021 + 0.002, 0.0));
  e = w.step(0.5, 1.0 / 400.0);
  EXPECT_TRUE(e.touches.empty() || !e.touches[0].kick);
  EXPECT_NEAR(w.ball().vel_mps.norm(), 0.0, 1e-9);
  e = w.step(1.0, 1.0 / 400.0);
  ASSERT_EQ(e.touches.size(), 1u);
  EXPECT_TRUE(e.touches[0].kick);
}

TEST(RcjContacts, RobotsDoNotOverlap) {
  RcjWorld w(rcj_2024::soccer_field(), RcjRobotParams{}, rcj_ball_params());
  for (int k = 0; k < 2; ++k) {
    RcjRobot r;
    r.id = static_cast<uint32_t>(k);
    w.robots().push_back(r);
  }
  w.place_robot(0, Vec2(-0.3, 0.0), 0.0);
  w.place_robot(1, Vec2(0.3, 0.0), kPi);
  w.place_ball(Vec2(0.0, 0.7));
  for (RcjRobot& r : w.robots()) r.command.motor_duty = {-0.8f, -0.8f, 0.8f, 0.8f};  // both forward
  run(w, 2.0);
  EXPECT_GE((w.robots()[0].pos_m - w.robots()[1].pos_m).norm(), 2 * 0.09 - 1e-9);
}

}  // namespace
}  // namespace kickscope::sim
