// Omni-wheel kinematics (see omni.h): forward rows and the precomputed least-squares pseudo-inverse.
#include "kickscope/core/control/omni.h"

#include <cassert>
#include <cmath>

#include <Eigen/Dense>

#include "kickscope/core/control/vec.h"

namespace kickscope::control {

WheelGeometry default_ssl_robot() {
  WheelGeometry g;
  g.num_wheels = 4;
  g.angle_rad = {deg_to_rad_f(-59.0f), deg_to_rad_f(59.0f), deg_to_rad_f(135.0f), deg_to_rad_f(-135.0f)};
  g.wheel_radius_m = 0.032f;
  g.robot_radius_m = 0.079f;
  return g;
}

WheelGeometry default_three_wheel_robot() {
  WheelGeometry g;
  g.num_wheels = 3;
  g.angle_rad = {deg_to_rad_f(60.0f), deg_to_rad_f(180.0f), deg_to_rad_f(-60.0f), 0.0f};
  g.wheel_radius_m = 0.032f;
  g.robot_radius_m = 0.079f;
  return g;
}

OmniKinematics::OmniKinematics(const WheelGeometry& geometry) : geometry_(geometry) {
  assert(geometry.num_wheels == 3 || geometry.num_wheels == 4);
  assert(geometry.wheel_radius_m > 0.0f && geometry.robot_radius_m > 0.0f);
  const int n = geometry.num_wheels;
  // J (n x 3): wheel = J * (vx, vy, omega). Pseudo-inverse (J^T J)^-1 J^T computed once in double.
  Eigen::Matrix<double, 4, 3> j = Eigen::Matrix<double, 4, 3>::Zero();
  for (int i = 0; i < n; ++i) {
    const double a = geometry.angle_rad[i];
    const double r = geometry.wheel_radius_m;
    j(i, 0) = -std::sin(a) / r;
    j(i, 1) = std::cos(a) / r;
    j(i, 2) = geometry.robot_radius_m / r;
    for (int k = 0; k < 3; ++k) forward_[i][k] = static_cast<float>(j(i, k));
  }
  const Eigen::Matrix3d jtj = j.transpose() * j;
  assert(std::abs(jtj.determinant()) > 1e-12);
  const Eigen::Matrix<double, 3, 4> pinv = jtj.inverse() * j.transpose();
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < kMaxWheels; ++i) inverse_[k][i] = i < n ? static_cast<float>(pinv(k, i)) : 0.0f;
  }
}

}  // namespace kickscope::control
