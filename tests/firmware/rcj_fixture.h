// Shared fixtures of the RoboCupJunior firmware tests: hand-computed sonar ranges and the body velocity that
// motor duties give on the robot's omni base.
#pragma once

#include <array>
#include <cstddef>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/control/vec.h"
#include "kickscope/firmware/rcj/drive.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj::fixture {

/// Sonar ranges of the robot at (-0.40, 0.60), heading 0, on the RoboCupJunior field (the derivation, sonar by
/// sonar, is in rcj_localize_test.cpp).
inline constexpr std::array<float, kSonarCount> kRanges{1.535f, 0.4435f, 0.26053f, 0.23f, 0.26053f, 0.4435f,
                                                        0.735f, 0.678f,  1.27f,    1.43f, 1.55940f, 1.62307f};

/// Body velocity (vx, vy, omega) the duties produce by the omni kinematics of robot_io.h's motor layout
/// (wheels at 45, 135, 225 and 315 degrees; duty 1 = 0.84 m/s at the wheel).
inline control::BodyVelocity body_of(const MotorDuties& duty) {
  control::WheelGeometry g;
  g.num_wheels = 4;
  g.angle_rad = {control::deg_to_rad_f(45.0f), control::deg_to_rad_f(135.0f), control::deg_to_rad_f(225.0f),
                 control::deg_to_rad_f(315.0f)};
  g.wheel_radius_m = 0.025f;
  g.robot_radius_m = 0.075f;
  control::WheelSpeeds w{};
  for (std::size_t i = 0; i < 4; ++i) w[i] = duty[i] * 0.84f / 0.025f;
  return control::OmniKinematics(g).body_velocity(w);
}

}  // namespace kickscope::firmware::rcj::fixture
