// Tests of the RoboCupJunior diagonal-pair drive on the real motor indices, checked through the omni kinematics.
#include <cmath>

#include <gtest/gtest.h>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/rcj/drive.h"
#include "rcj_fixture.h"

namespace kickscope::firmware::rcj {
namespace {

using control::deg_to_rad_f;
using control::Vec2f;

using fixture::body_of;

TEST(rcj_drive_test, forward_at_heading_zero_gives_the_expected_duties) {
  const MotorDuties d = mix_drive(0.0f, 1.0f, 0.0f, 0.0f);
  // theta_r = 45 deg: both diagonals 0.7071; FL and RL count the other way round on the real robot.
  EXPECT_NEAR(d[0], -0.70710678f, 1e-5f);
  EXPECT_NEAR(d[1], -0.70710678f, 1e-5f);
  EXPECT_NEAR(d[2], 0.70710678f, 1e-5f);
  EXPECT_NEAR(d[3], 0.70710678f, 1e-5f);
  const control::BodyVelocity v = body_of(d);
  EXPECT_GT(v.vx_mps, 0.5f);
  EXPECT_NEAR(v.vy_mps, 0.0f, 1e-4f);
  EXPECT_NEAR(v.omega_radps, 0.0f, 1e-4f);
}

TEST(rcj_drive_test, front_right_diagonal_uses_one_pair_only) {
  // Field direction -45 deg at heading 0: theta_r = 0, diag_right = 1, diag_left = 0.
  const MotorDuties d = mix_drive(deg_to_rad_f(-45.0f), 0.5f, 0.0f, 0.0f);
  EXPECT_NEAR(d[0], -0.5f, 1e-5f);
  EXPECT_NEAR(d[1], 0.0f, 1e-5f);
  EXPECT_NEAR(d[2], 0.5f, 1e-5f);
  EXPECT_NEAR(d[3], 0.0f, 1e-5f);
}

TEST(rcj_drive_test, field_directions_are_compensated_by_the_compass) {
  const float headings[] = {0.0f, deg_to_rad_f(90.0f), deg_to_rad_f(-135.0f), deg_to_rad_f(30.0f)};
  const float directions[] = {0.0f, deg_to_rad_f(90.0f), deg_to_rad_f(180.0f), deg_to_rad_f(-60.0f)};
  for (float h : headings) {
    for (float dir : directions) {
      const control::BodyVelocity v = body_of(mix_drive(dir, 0.6f, h, 0.0f));
      const Vec2f field = control::local_to_global(Vec2f(v.vx_mps, v.vy_mps), h);
      EXPECT_NEAR(control::wrap_angle_f(std::atan2(field.y(), field.x()) - dir), 0.0f, 1e-3f)
          << "heading " << h << " direction " << dir;
      EXPECT_NEAR(v.omega_radps, 0.0f, 1e-3f);
    }
  }
}

TEST(rcj_drive_test, turn_on_the_spot_is_additive) {
  const MotorDuties d = mix_drive(0.0f, 0.0f, 0.0f, 0.3f);
  for (float duty : d) EXPECT_NEAR(duty, 0.3f, 1e-6f);
  EXPECT_GT(body_of(d).omega_radps, 0.0f);
}

TEST(rcj_drive_test, turn_while_moving_keeps_its_sense_forwards_backwards_and_sideways) {
  for (float dir_deg : {0.0f, 180.0f, 90.0f, -90.0f, 150.0f}) {
    const control::BodyVelocity ccw = body_of(mix_drive(deg_to_rad_f(dir_deg), 0.6f, 0.0f, 0.3f));
    const control::BodyVelocity cw = body_of(mix_drive(deg_to_rad_f(dir_deg), 0.6f, 0.0f, -0.3f));
    EXPECT_GT(ccw.omega_radps, 0.5f) << dir_deg;
    EXPECT_LT(cw.omega_radps, -0.5f) << dir_deg;
    // The translation still points the commanded way.
    const float moved = std::atan2(ccw.vy_mps, ccw.vx_mps);
    EXPECT_LT(std::abs(control::wrap_angle_f(moved - deg_to_rad_f(dir_deg))), deg_to_rad_f(20.0f)) << dir_deg;
  }
}

TEST(rcj_drive_test, forward_turn_is_the_seeds_left_right_ratio) {
  // Straight forward, clockwise: left motors x 1.2, right motors / 1.2 (seed example), i.e. turn_ccw = -0.2.
  const MotorDuties plain = mix_drive(0.0f, 0.5f, 0.0f, 0.0f);
  const MotorDuties mixed = mix_drive(0.0f, 0.5f, 0.0f, -0.2f);
  EXPECT_NEAR(mixed[0], plain[0] * 1.2f, 1e-5f);  // front-left
  EXPECT_NEAR(mixed[1], plain[1] * 1.2f, 1e-5f);  // rear-left
  EXPECT_NEAR(mixed[2], plain[2] / 1.2f, 1e-5f);  // rear-right
  EXPECT_NEAR(mixed[3], plain[3] / 1.2f, 1e-5f);  // front-right
}

TEST(rcj_drive_test, duties_never_exceed_one) {
  const MotorDuties d = mix_drive(deg_to_rad_f(20.0f), 1.0f, 0.0f, 0.45f);
  float peak = 0.0f;
  for (float duty : d) peak = std::max(peak, std::abs(duty));
  EXPECT_NEAR(peak, 1.0f, 1e-5f);
}

TEST(rcj_drive_test, controller_turns_towards_the_target_heading) {
  DriveController drive;
  MotorDuties d{};
  for (int i = 0; i < 5; ++i) d = drive.update(0.0f, 0.0f, 0.8f, 0.0f, 0.01f);
  EXPECT_GT(drive.last_turn(), 0.0f);
  EXPECT_GT(body_of(d).omega_radps, 0.0f);
  DriveController other;
  for (int i = 0; i < 5; ++i) d = other.update(0.0f, 0.0f, deg_to_rad_f(-170.0f), deg_to_rad_f(170.0f), 0.01f);
  EXPECT_GT(body_of(d).omega_radps, 0.0f);  // the short way from 170 to -170 deg is counter-clockwise
  DriveController gentle;
  d = gentle.update(0.0f, 0.0f, 1.5f, 0.0f, 0.01f, 0.1f);
  EXPECT_FLOAT_EQ(gentle.last_turn(), 0.1f);  // the PID asks for 0.45, the caller allows 0.1
  for (float duty : d) EXPECT_NEAR(duty, 0.1f, 1e-6f);
}

}  // namespace
}  // namespace kickscope::firmware::rcj
