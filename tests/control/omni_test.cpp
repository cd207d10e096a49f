// Tests of the omni-wheel kinematics: formula, round trips and the least-squares inverse.
#include "kickscope/core/control/omni.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "kickscope/core/control/vec.h"

namespace kickscope::control {
namespace {

Eigen::Matrix<double, 4, 3> jacobian(const WheelGeometry& g) {
  Eigen::Matrix<double, 4, 3> j = Eigen::Matrix<double, 4, 3>::Zero();
  for (int i = 0; i < g.num_wheels; ++i) {
    j(i, 0) = -std::sin(static_cast<double>(g.angle_rad[i])) / g.wheel_radius_m;
    j(i, 1) = std::cos(static_cast<double>(g.angle_rad[i])) / g.wheel_radius_m;
    j(i, 2) = static_cast<double>(g.robot_radius_m) / g.wheel_radius_m;
  }
  return j;
}

TEST(omni_test, default_ssl_robot_is_tigers_v2020) {
  const WheelGeometry g = default_ssl_robot();
  EXPECT_EQ(g.num_wheels, 4);
  EXPECT_FLOAT_EQ(g.wheel_radius_m, 0.032f);
  EXPECT_FLOAT_EQ(g.robot_radius_m, 0.079f);
  // 31/149/225/315 degrees from the lateral axis = -59/59/135/-135 from forward.
  const float expected_deg[4] = {-59.0f, 59.0f, 135.0f, -135.0f};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(g.angle_rad[i], deg_to_rad_f(expected_deg[i]), 1e-6f) << i;
  EXPECT_EQ(default_three_wheel_robot().num_wheels, 3);
}

TEST(omni_test, wheel_speeds_follow_the_formula) {
  const OmniKinematics k(default_ssl_robot());
  const WheelSpeeds fwd = k.wheel_speeds({1.0f, 0.0f, 0.0f});
  // omega_0 = -vx sin(-59 deg) / r
  EXPECT_NEAR(fwd[0], std::sin(deg_to_rad_f(59.0f)) / 0.032f, 1e-3f);
  EXPECT_NEAR(fwd[1], -std::sin(deg_to_rad_f(59.0f)) / 0.032f, 1e-3f);
  const WheelSpeeds spin = k.wheel_speeds({0.0f, 0.0f, 2.0f});
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(spin[i], 2.0f * 0.079f / 0.032f, 1e-4f);
  const WheelSpeeds side = k.wheel_speeds({0.0f, 1.0f, 0.0f});
  EXPECT_NEAR(side[2], std::cos(deg_to_rad_f(135.0f)) / 0.032f, 1e-3f);
}

class omni_round_trip : public ::testing::TestWithParam<int> {};

TEST_P(omni_round_trip, inverse_after_forward_is_identity) {
  const OmniKinematics k(GetParam() == 4 ? default_ssl_robot() : default_three_wheel_robot());
  const BodyVelocity cases[] = {{0, 0, 0}, {1, 0, 0}, {0, -1.5f, 0}, {0, 0, 6}, {2.1f, -0.7f, 3.3f}, {-3, 3, -10}};
  for (const BodyVelocity& b : cases) {
    const BodyVelocity back = k.body_velocity(k.wheel_speeds(b));
    EXPECT_NEAR(back.vx_mps, b.vx_mps, 1e-4f);
    EXPECT_NEAR(back.vy_mps, b.vy_mps, 1e-4f);
    EXPECT_NEAR(back.omega_radps, b.omega_radps, 1e-4f);
  }
  EXPECT_EQ(k.wheel_speeds({1, 1, 1})[3] == 0.0f, GetParam() == 3);
}

INSTANTIATE_TEST_SUITE_P(wheels, omni_round_trip, ::testing::Values(3, 4));

TEST(omni_test, inconsistent_four_wheel_set_maps_to_least_squares_velocity) {
  const WheelGeometry g = default_ssl_robot();
  const OmniKinematics k(g);
  const Eigen::Matrix<double, 4, 3> j = jacobian(g);
  // A wheel set no body velocity explains: a consistent one plus the left null space of J (slip).
  const Eigen::Vector3d b(1.0, -0.5, 2.0);
  Eigen::FullPivLU<Eigen::Matrix<double, 3, 4>> lu(j.transpose());
  const Eigen::Vector4d slip = lu.kernel().col(0).normalized() * 5.0;
  const Eigen::Vector4d w = j * b + slip;
  const WheelSpeeds wf{static_cast<float>(w(0)), static_cast<float>(w(1)), static_cast<float>(w(2)),
                       static_cast<float>(w(3))};
  const BodyVelocity est = k.body_velocity(wf);
  EXPECT_NEAR(est.vx_mps, 1.0f, 1e-4f);
  EXPECT_NEAR(est.vy_mps, -0.5f, 1e-4f);
  EXPECT_NEAR(est.omega_radps, 2.0f, 1e-4f);
  // The residual of an arbitrary set is orthogonal to J's columns (normal equations).
  const WheelSpeeds arbitrary{10.0f, -3.0f, 7.5f, 1.0f};
  const BodyVelocity ls = k.body_velocity(arbitrary);
  const Eigen::Vector4d r =
      Eigen::Vector4d(10.0, -3.0, 7.5, 1.0) - j * Eigen::Vector3d(ls.vx_mps, ls.vy_mps, ls.omega_radps);
  const Eigen::Vector3d normal = j.transpose() * r;
  EXPECT_LT(normal.norm(), 1e-3);
  EXPECT_GT(r.norm(), 1.0);  // the set really was inconsistent
}

}  // namespace
}  // namespace kickscope::control
