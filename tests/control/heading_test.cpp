// Tests of heading hold and the RoboCupJunior diagonal drive and rotation mixing.
#include "kickscope/core/control/heading.h"

#include <cmath>

#include <gtest/gtest.h>

#include "kickscope/core/control/vec.h"

namespace kickscope::control {
namespace {

PidConfig heading_pid() {
  PidConfig c;
  c.gains = {6.0f, 0.0f, 0.2f};
  c.output_min = -8.0f;
  c.output_max = 8.0f;
  c.derivative_filter_tau_s = 0.01f;
  return c;
}

TEST(heading_test, turns_the_shorter_way_across_pi) {
  HeadingHold h(heading_pid());
  EXPECT_LT(h.update(deg_to_rad_f(179.0f), deg_to_rad_f(-179.0f), 0.01f), 0.0f);
  h.reset();
  EXPECT_GT(h.update(deg_to_rad_f(-179.0f), deg_to_rad_f(179.0f), 0.01f), 0.0f);
}

TEST(heading_test, converges_on_an_ideal_robot) {
  HeadingHold h(heading_pid());
  float heading = deg_to_rad_f(170.0f);
  const float target = deg_to_rad_f(-120.0f);
  for (int k = 0; k < 3000; ++k) heading = wrap_angle_f(heading + 0.001f * h.update(target, heading, 0.001f));
  EXPECT_NEAR(wrap_angle_f(heading - target), 0.0f, 1e-3f);
}

TEST(heading_test, diagonal_drive_splits_direction) {
  const DiagonalPowers fwd = rcj_diagonal_drive(0.0f, 0.0f, 1.0f);
  EXPECT_NEAR(fwd.diag_right, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(fwd.diag_left, std::sqrt(0.5f), 1e-6f);
  const DiagonalPowers right = rcj_diagonal_drive(deg_to_rad_f(-45.0f), 0.0f, 0.8f);
  EXPECT_NEAR(right.diag_right, 0.8f, 1e-6f);
  EXPECT_NEAR(right.diag_left, 0.0f, 1e-6f);
  // Compass compensation: a robot turned 90 degrees CCW driving towards field +90 degrees goes robot-forward.
  const DiagonalPowers comp = rcj_diagonal_drive(deg_to_rad_f(90.0f), deg_to_rad_f(90.0f), 1.0f);
  EXPECT_NEAR(comp.diag_right, fwd.diag_right, 1e-6f);
  EXPECT_NEAR(comp.diag_left, fwd.diag_left, 1e-6f);
}

TEST(heading_test, rotation_mix_speeds_up_one_side_and_slows_the_other) {
  const std::array<MotorSide, 4> side{MotorSide::kLeft, MotorSide::kRight, MotorSide::kRight, MotorSide::kLeft};
  const WheelSpeeds cmd{1.0f, 1.0f, 0.5f, 0.5f};
  const WheelSpeeds cw = rcj_rotation_mix(cmd, side, 4, 0.2f);  // seed 000: left x1.2, right /1.2
  EXPECT_FLOAT_EQ(cw[0], 1.2f);
  EXPECT_FLOAT_EQ(cw[1], 1.0f / 1.2f);
  EXPECT_FLOAT_EQ(cw[2], 0.5f / 1.2f);
  EXPECT_FLOAT_EQ(cw[3], 0.6f);
  const WheelSpeeds ccw = rcj_rotation_mix(cmd, side, 4, -0.2f);
  EXPECT_FLOAT_EQ(ccw[0], 1.0f / 1.2f);
  EXPECT_FLOAT_EQ(ccw[1], 1.2f);
  EXPECT_EQ(rcj_rotation_mix(cmd, side, 4, 0.0f), cmd);
}

TEST(heading_test, mixer_turns_towards_target_heading) {
  RcjHeadingMixer mixer(heading_pid(), {MotorSide::kLeft, MotorSide::kRight, MotorSide::kRight, MotorSide::kLeft});
  // Target CCW of the compass: counter-clockwise turn, so the right-side motors get more power.
  const WheelSpeeds w = mixer.update(0.0f, 1.0f, deg_to_rad_f(30.0f), 0.0f, 0.01f);
  EXPECT_LT(w[0], w[1]);
  EXPECT_LT(w[3], w[2]);
}

}  // namespace
}  // namespace kickscope::control
