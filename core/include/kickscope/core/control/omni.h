// Omni-wheel kinematics for 3- and 4-wheel robots: body velocity to wheel speeds and back (least squares).
//
// Frame: the robot's local frame, x forward, y left, omega counter-clockwise. Wheel i sits at angle a_i
// measured from the forward axis counter-clockwise, at distance robot_radius_m from the centre, and rolls
// tangentially (CCW positive): omega_i = (R * omega - vx * sin(a_i) + vy * cos(a_i)) / r.
#pragma once

#include <array>

namespace kickscope::control {

inline constexpr int kMaxWheels = 4;

struct WheelGeometry {
  int num_wheels = 4;                         ///< 3 or 4
  std::array<float, kMaxWheels> angle_rad{};  ///< wheel positions from the forward axis, CCW
  float wheel_radius_m = 0.032f;
  float robot_radius_m = 0.079f;  ///< centre to wheel contact
};

/// The TIGERs Mannheim v2020 robot (TIGERs-Mannheim/Firmware; docs/sources.md): r = 0.032 m, R = 0.079 m,
/// wheels at -59, +59, +135, -135 degrees from forward (front right, front left, rear left, rear right; the
/// firmware's 31/149/225/315 degrees from the lateral axis).
WheelGeometry default_ssl_robot();
/// A symmetric 3-wheel robot: wheels at +60, 180, -60 degrees from forward, same wheel and body radius.
WheelGeometry default_three_wheel_robot();

/// A velocity in the robot's local frame.
struct BodyVelocity {
  float vx_mps = 0.0f;       ///< forward
  float vy_mps = 0.0f;       ///< left
  float omega_radps = 0.0f;  ///< counter-clockwise
};

using WheelSpeeds = std::array<float, kMaxWheels>;  ///< rad/s, CCW about the wheel's outward axis; unused = 0

/// Forward and inverse kinematics with the least-squares pseudo-inverse precomputed at construction.
class OmniKinematics {
 public:
  OmniKinematics() : OmniKinematics(default_ssl_robot()) {}
  /// `geometry` must have 3 or 4 wheels with linearly independent rows (asserted).
  explicit OmniKinematics(const WheelGeometry& geometry);

  /// Wheel angular speeds that realise `body` exactly.
  WheelSpeeds wheel_speeds(const BodyVelocity& body) const {
    WheelSpeeds w{};
    for (int i = 0; i < geometry_.num_wheels; ++i) {
      w[i] = forward_[i][0] * body.vx_mps + forward_[i][1] * body.vy_mps + forward_[i][2] * body.omega_radps;
    }
    return w;
  }
  /// The body velocity whose wheel speeds are nearest to `wheels` in the least-squares sense (exact for 3
  /// wheels and for consistent 4-wheel sets).
  BodyVelocity body_velocity(const WheelSpeeds& wheels) const {
    std::array<float, 3> b{};
    for (int k = 0; k < 3; ++k) {
      float s = 0.0f;
      for (int i = 0; i < geometry_.num_wheels; ++i) s += inverse_[k][i] * wheels[i];
      b[k] = s;
    }
    return {b[0], b[1], b[2]};
  }

  const WheelGeometry& geometry() const { return geometry_; }

 private:
  WheelGeometry geometry_;
  std::array<std::array<float, 3>, kMaxWheels> forward_{};  ///< wheel i = forward_[i] . (vx, vy, omega)
  std::array<std::array<float, kMaxWheels>, 3> inverse_{};  ///< (vx, vy, omega) = inverse_ * wheels
};

}  // namespace kickscope::control
