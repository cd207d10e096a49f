// Tests of the relativization of sonars and motors by heading (seed 000).
#include <gtest/gtest.h>

#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/rcj/relativize.h"

namespace kickscope::firmware::rcj {
namespace {

using control::deg_to_rad_f;

TEST(rcj_relativize_test, zone_shift_rounds_the_heading_to_whole_zones) {
  EXPECT_EQ(zone_shift(0.0f, 12), 0);
  EXPECT_EQ(zone_shift(deg_to_rad_f(14.0f), 12), 0);
  EXPECT_EQ(zone_shift(deg_to_rad_f(16.0f), 12), 1);
  EXPECT_EQ(zone_shift(deg_to_rad_f(90.0f), 12), 3);
  EXPECT_EQ(zone_shift(deg_to_rad_f(-30.0f), 12), 11);
  EXPECT_EQ(zone_shift(deg_to_rad_f(44.0f), 4), 0);
  EXPECT_EQ(zone_shift(deg_to_rad_f(46.0f), 4), 1);
  EXPECT_EQ(zone_shift(deg_to_rad_f(180.0f), 4), 2);
}

TEST(rcj_relativize_test, field_facing_sonars_at_several_headings) {
  EXPECT_EQ(sonar_field_forward(0.0f), 0);
  EXPECT_EQ(sonar_field_left(0.0f), 3);
  EXPECT_EQ(sonar_field_back(0.0f), 6);
  EXPECT_EQ(sonar_field_right(0.0f), 9);
  // Robot turned left by 90 degrees: its right-hand sonar 9 now looks along the field's +x.
  EXPECT_EQ(sonar_field_forward(deg_to_rad_f(90.0f)), 9);
  EXPECT_EQ(sonar_field_left(deg_to_rad_f(90.0f)), 0);
  EXPECT_EQ(sonar_field_back(deg_to_rad_f(90.0f)), 3);
  EXPECT_EQ(sonar_field_right(deg_to_rad_f(90.0f)), 6);
  EXPECT_EQ(sonar_field_forward(deg_to_rad_f(-30.0f)), 1);
  EXPECT_EQ(sonar_field_forward(deg_to_rad_f(180.0f)), 6);
  EXPECT_EQ(sonar_field_forward(deg_to_rad_f(14.0f)), 0);
  EXPECT_EQ(sonar_field_forward(deg_to_rad_f(16.0f)), 11);
  EXPECT_EQ(sonar_looking_at(deg_to_rad_f(14.0f), deg_to_rad_f(-14.0f)), 1);
}

TEST(rcj_relativize_test, relative_and_real_indices_are_inverse) {
  for (float h_deg : {-170.0f, -95.0f, -20.0f, 0.0f, 33.0f, 100.0f, 179.0f}) {
    const float h = deg_to_rad_f(h_deg);
    for (int n : {4, 12}) {
      for (int i = 0; i < n; ++i) {
        const int rel = relative_index(i, h, n);
        EXPECT_GE(rel, 0);
        EXPECT_LT(rel, n);
        EXPECT_EQ(real_index(rel, h, n), i);
      }
    }
  }
}

TEST(rcj_relativize_test, motor_roles_follow_the_heading) {
  EXPECT_EQ(motor_for_role(MotorRole::kFrontLeft, 0.0f), 0);
  EXPECT_EQ(motor_for_role(MotorRole::kFrontRight, 0.0f), 3);
  // Turned 90 degrees left: the real front-right motor (3) now sits at the field's front-left.
  EXPECT_EQ(motor_for_role(MotorRole::kFrontLeft, deg_to_rad_f(90.0f)), 3);
  EXPECT_EQ(motor_for_role(MotorRole::kFrontRight, deg_to_rad_f(90.0f)), 2);
  EXPECT_EQ(motor_for_role(MotorRole::kFrontLeft, deg_to_rad_f(180.0f)), 2);
  EXPECT_EQ(motor_for_role(MotorRole::kFrontLeft, deg_to_rad_f(-90.0f)), 1);
  EXPECT_EQ(motor_for_role(MotorRole::kFrontLeft, deg_to_rad_f(40.0f)), 0);
  EXPECT_EQ(relative_index(3, deg_to_rad_f(90.0f), 4), 0);
}

TEST(rcj_relativize_test, sonar_field_angle_wraps) {
  EXPECT_NEAR(sonar_field_angle(3, 0.0f), deg_to_rad_f(90.0f), 1e-5f);
  EXPECT_NEAR(sonar_field_angle(9, deg_to_rad_f(90.0f)), 0.0f, 1e-5f);
  EXPECT_NEAR(sonar_field_angle(6, deg_to_rad_f(30.0f)), deg_to_rad_f(-150.0f), 1e-5f);
}

}  // namespace
}  // namespace kickscope::firmware::rcj
