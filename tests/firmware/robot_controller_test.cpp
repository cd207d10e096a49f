// Tests of the robot control loop on an ideal plant: trapezoid following, ramp limits, link loss, status.
#include "kickscope/firmware/robot_controller.h"

#include <algorithm>
#include <cmath>
#include <ostream>

#include <gtest/gtest.h>

#include "kickscope/core/control/profile.h"

namespace kickscope::firmware {
namespace {

constexpr float kDt = 0.001f;  // 1 kHz as the TIGERs firmware (CTRL_DELTA_T_IN_US 1000)

/// Ideal plant: the motors reach their setpoints within one tick; encoders measure them exactly.
struct IdealRobot {
  RobotController controller;
  control::OmniKinematics kinematics;
  RobotSensors sensors;
  ActuatorOutputs out;
  explicit IdealRobot(const ControllerConfig& c) : controller(c), kinematics(c.geometry) { sensors.battery_v = 16.0f; }
  control::BodyVelocity velocity() const { return kinematics.body_velocity(sensors.wheel_speed_radps); }
  void step(const MotionCommand& cmd) {
    out = controller.tick(cmd, sensors, kDt);
    sensors.wheel_speed_radps = out.wheel_speed_radps;
    sensors.gyro_z_radps = velocity().omega_radps;
    sensors.t_s += kDt;
  }
};

struct Axis {
  float x, y;
};
void PrintTo(const Axis& a, std::ostream* os) {
  *os << (a.x != 0.0f ? "x" : "y");
}

class controller_trapezoid : public ::testing::TestWithParam<Axis> {};

TEST_P(controller_trapezoid, follows_kiks_trapezoid_with_small_error) {
  // KIKS 2024 TDP section 3.1: trapezoidal velocity command, 2 m/s^2 and 2 m/s, along x and along y.
  IdealRobot robot(ControllerConfig::trapezoid_test());
  const control::TrapezoidProfile profile(0.0f, 6.0f, {2.0f, 2.0f});
  const Axis axis = GetParam();
  float max_err = 0.0f, pos_cmd = 0.0f, pos_real = 0.0f;
  const int n = static_cast<int>((profile.duration_s() + 0.5f) / kDt);
  for (int k = 0; k < n; ++k) {
    const float v = profile.sample(static_cast<float>(k) * kDt).vel_mps;
    robot.step({axis.x * v, axis.y * v, 0.0f, 0.0f, false, 0.0f});
    const control::BodyVelocity b = robot.velocity();
    max_err = std::max(max_err, std::hypot(b.vx_mps - axis.x * v, b.vy_mps - axis.y * v));
    pos_cmd += v * kDt;
    pos_real += (axis.x * b.vx_mps + axis.y * b.vy_mps) * kDt;
  }
  EXPECT_LT(max_err, 0.01f);
  EXPECT_NEAR(pos_real, pos_cmd, 0.01f);
  EXPECT_NEAR(robot.velocity().vx_mps, 0.0f, 1e-3f);
  EXPECT_EQ(robot.controller.telemetry().status, kStatusOk);
}

INSTANTIATE_TEST_SUITE_P(axes, controller_trapezoid, ::testing::Values(Axis{1.0f, 0.0f}, Axis{0.0f, 1.0f}));

TEST(robot_controller_test, step_command_is_ramped_within_limits) {
  IdealRobot robot(ControllerConfig::trapezoid_test());
  float prev = 0.0f, max_dv = 0.0f;
  for (int k = 0; k < 2000; ++k) {
    robot.step({3.0f, 0.0f, 0.0f, 0.0f, false, 0.0f});
    const float ref = robot.controller.telemetry().ref_vx_mps;
    max_dv = std::max(max_dv, ref - prev);
    prev = ref;
    if (k == 499) {
      EXPECT_NEAR(ref, 1.0f, 1e-3f);  // 2 m/s^2 for 0.5 s
    }
  }
  EXPECT_LE(max_dv, 2.0f * kDt + 1e-6f);
  EXPECT_NEAR(robot.controller.telemetry().ref_vx_mps, 2.0f, 1e-5f);  // clamped to 2 m/s
  EXPECT_NEAR(robot.velocity().vx_mps, 2.0f, 1e-3f);
  EXPECT_NEAR(robot.controller.telemetry().est_vx_mps, 2.0f, 1e-2f);
}

TEST(robot_controller_test, rotation_and_translation_together) {
  IdealRobot robot(ControllerConfig::match());
  for (int k = 0; k < 3000; ++k) robot.step({1.0f, -0.5f, 2.0f, 0.0f, false, 0.0f});
  const control::BodyVelocity b = robot.velocity();
  EXPECT_NEAR(b.vx_mps, 1.0f, 1e-3f);
  EXPECT_NEAR(b.vy_mps, -0.5f, 1e-3f);
  EXPECT_NEAR(b.omega_radps, 2.0f, 1e-3f);
}

TEST(robot_controller_test, three_wheel_robot_follows_too) {
  ControllerConfig c = ControllerConfig::match();
  c.geometry = control::default_three_wheel_robot();
  IdealRobot robot(c);
  for (int k = 0; k < 3000; ++k) robot.step({-1.0f, 2.0f, -3.0f, 0.0f, false, 0.0f});
  const control::BodyVelocity b = robot.velocity();
  EXPECT_NEAR(b.vx_mps, -1.0f, 1e-3f);
  EXPECT_NEAR(b.vy_mps, 2.0f, 1e-3f);
  EXPECT_NEAR(b.omega_radps, -3.0f, 1e-3f);
  EXPECT_EQ(robot.out.wheel_speed_radps[3], 0.0f);
}

TEST(robot_controller_test, stops_when_link_lost_for_more_than_100_ms) {
  IdealRobot robot(ControllerConfig::trapezoid_test());
  const MotionCommand cmd{1.5f, 0.0f, 0.0f, 5.0f, false, 3000.0f};
  for (int k = 0; k < 1500; ++k) robot.step(cmd);
  EXPECT_NEAR(robot.velocity().vx_mps, 1.5f, 1e-3f);
  EXPECT_FLOAT_EQ(robot.out.kick_speed_mps, 5.0f);
  robot.sensors.link_ok = false;
  for (int k = 0; k < 95; ++k) robot.step(cmd);  // still within the timeout: keeps going
  EXPECT_NEAR(robot.velocity().vx_mps, 1.5f, 1e-3f);
  EXPECT_EQ(robot.controller.telemetry().status & kStatusNoLink, 0);
  for (int k = 0; k < 10; ++k) robot.step(cmd);
  EXPECT_NE(robot.controller.telemetry().status & kStatusNoLink, 0);
  EXPECT_FLOAT_EQ(robot.out.kick_speed_mps, 0.0f);
  EXPECT_FLOAT_EQ(robot.out.dribbler_rpm, 0.0f);
  // 1.5 m/s at 2 m/s^2 brakes in 0.75 s; the reference is exactly zero then and the PI tail is a few mm/s.
  for (int k = 0; k < 760; ++k) robot.step(cmd);
  EXPECT_FLOAT_EQ(robot.controller.telemetry().ref_vx_mps, 0.0f);
  EXPECT_NEAR(robot.velocity().vx_mps, 0.0f, 5e-3f);
  for (int k = 0; k < 1000; ++k) robot.step(cmd);
  EXPECT_NEAR(robot.velocity().vx_mps, 0.0f, 1e-3f);
  for (float w : robot.out.wheel_speed_radps) EXPECT_NEAR(w, 0.0f, 0.05f);
  robot.sensors.link_ok = true;
  robot.step(cmd);
  EXPECT_EQ(robot.controller.telemetry().status, kStatusOk);
}

TEST(robot_controller_test, never_linked_robot_stops_too) {
  IdealRobot robot(ControllerConfig::trapezoid_test());
  robot.sensors.link_ok = false;
  for (int k = 0; k < 200; ++k) robot.step({1.0f, 0.0f, 0.0f, 0.0f, false, 0.0f});
  EXPECT_NE(robot.controller.telemetry().status & kStatusNoLink, 0);
}

TEST(robot_controller_test, reports_low_battery) {
  IdealRobot robot(ControllerConfig::match());
  for (int k = 0; k < 100; ++k) robot.step({});
  EXPECT_EQ(robot.controller.telemetry().status, kStatusOk);
  robot.sensors.battery_v = 13.0f;
  for (int k = 0; k < 5000; ++k) robot.step({});
  EXPECT_EQ(robot.controller.telemetry().status, kStatusLowBattery);
}

TEST(robot_controller_test, wheel_limit_scales_all_wheels_and_kick_is_clamped) {
  ControllerConfig c = ControllerConfig::match();
  c.max_wheel_speed_radps = 50.0f;
  IdealRobot robot(c);
  for (int k = 0; k < 3000; ++k) robot.step({3.0f, 0.0f, 0.0f, 9.0f, true, 0.0f});
  float max_abs = 0.0f;
  for (float w : robot.out.wheel_speed_radps) max_abs = std::max(max_abs, std::abs(w));
  EXPECT_NEAR(max_abs, 50.0f, 1e-3f);
  EXPECT_NE(robot.controller.telemetry().status & kStatusWheelLimited, 0);
  EXPECT_FLOAT_EQ(robot.out.kick_speed_mps, 6.5f);
  EXPECT_TRUE(robot.out.chip);
  // Scaling keeps the direction: no sideways drift.
  EXPECT_NEAR(robot.velocity().vy_mps, 0.0f, 1e-3f);
}

/// An external estimator replaces the encoder one.
class FixedEstimator final : public VelocityEstimator {
 public:
  void update(const RobotSensors&, const ActuatorOutputs&, float) override { ++calls; }
  control::BodyVelocity estimate() const override { return {0.5f, 0.0f, 0.0f}; }
  void reset() override {}
  int calls = 0;
};

TEST(robot_controller_test, estimator_is_replaceable) {
  IdealRobot robot(ControllerConfig::match());
  FixedEstimator est;
  robot.controller.set_estimator(&est);
  robot.step({});
  EXPECT_EQ(est.calls, 1);
  EXPECT_FLOAT_EQ(robot.controller.telemetry().est_vx_mps, 0.5f);
  robot.controller.set_estimator(nullptr);
  robot.step({});
  EXPECT_EQ(est.calls, 1);
}

}  // namespace
}  // namespace kickscope::firmware
