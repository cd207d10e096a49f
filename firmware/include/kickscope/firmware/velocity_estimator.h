// Body velocity estimators for the robot's control loop: encoder-only, and an encoder + IMU Kalman filter that
// detects wheel slip by innovation gating (KIKS 2024 TDP section 3.1).
//
// Firmware rules: fixed-size state (Eigen fixed-size float matrices do not allocate), no exceptions, no RTTI.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "kickscope/core/control/low_pass.h"
#include "kickscope/core/control/omni.h"

namespace kickscope::firmware {

/// What the robot measures each tick. Wheel speeds follow control::OmniKinematics' convention.
struct RobotSensors {
  float t_s = 0.0f;                                ///< robot clock
  std::array<float, 4> wheel_speed_radps{};        ///< encoder speeds
  float gyro_z_radps = 0.0f;                       ///< CCW
  float accel_x_mps2 = 0.0f, accel_y_mps2 = 0.0f;  ///< local frame (x forward, y left)
  float battery_v = 0.0f;
  bool link_ok = true;  ///< a valid command arrived since the previous tick
};

struct ActuatorOutputs {
  std::array<float, 4> wheel_speed_radps{};  ///< setpoints for the motor speed loops (unused wheels 0)
  float kick_speed_mps = 0.0f;
  bool chip = false;
  float dribbler_rpm = 0.0f;
};

/// Body velocity estimator behind a small interface.
class VelocityEstimator {
 public:
  /// Called once per tick with this tick's sensors and the previous tick's outputs.
  virtual void update(const RobotSensors& sensors, const ActuatorOutputs& previous_outputs, float dt_s) = 0;
  virtual control::BodyVelocity estimate() const = 0;
  virtual void reset() = 0;

 protected:
  VelocityEstimator() = default;
  VelocityEstimator(const VelocityEstimator&) = default;
  VelocityEstimator& operator=(const VelocityEstimator&) = default;
  ~VelocityEstimator() = default;
};

/// Encoder-only estimate: least-squares body velocity from the wheel speeds, low-pass filtered; omega from the
/// gyro instead when `use_gyro`. Blind to slip: a spinning wheel reads as body motion.
class EncoderEstimator final : public VelocityEstimator {
 public:
  EncoderEstimator() = default;
  EncoderEstimator(const control::WheelGeometry& geometry, float filter_tau_s, bool use_gyro);
  void update(const RobotSensors& sensors, const ActuatorOutputs& previous_outputs, float dt_s) override;
  control::BodyVelocity estimate() const override { return estimate_; }
  void reset() override;

 private:
  control::OmniKinematics kinematics_;
  std::array<control::LowPass, 3> filters_{};
  bool use_gyro_ = false;
  control::BodyVelocity estimate_;
};

/// Noise figures and slip gate of the Kalman filter (standard deviations; SI units).
struct KalmanEstimatorConfig {
  control::WheelGeometry geometry = control::default_ssl_robot();
  /// Process noise: the velocity change over one tick is uncertain by accel_sigma * dt (white accelerometer
  /// noise; the simulator's IMU has 0.05 m/s^2 per sample), omega by alpha_sigma * dt (a random walk). Small on
  /// purpose: the filter leans on the IMU so that a slowly growing slip trips the gate before it is absorbed.
  float accel_sigma_mps2 = 0.03f;
  float alpha_sigma_radps2 = 20.0f;
  /// Per wheel: quantisation (4096 counts at 200 Hz: 0.13 rad/s) plus micro-slip and model error. These
  /// three figures were tuned on tests/velocity/trapezoid_sim_test.cpp (docs/velocity.md has the figures).
  float encoder_sigma_radps = 1.0f;
  float gyro_sigma_radps = 0.02f;
  /// A wheel whose innovation exceeds this many standard deviations of its predicted innovation is taken to
  /// slip (or be lifted) this tick, and its variance is multiplied by slip_variance_factor.
  float slip_gate_sigma = 3.0f;
  float slip_variance_factor = 1.0e4f;
  float initial_sigma_mps = 0.05f;  ///< start (robot at rest)
  /// When every wheel has been gated out for this long, the accelerometer is taken to be wrong instead (e.g.
  /// after a collision): the state restarts from the encoders with the initial uncertainty.
  float max_all_slip_s = 2.0f;
};

/// Encoder + IMU Kalman filter on x = (vx, vy, omega) in the robot frame.
///
/// Predict: dv/dt = a_imu - omega x v (the accelerometer reads the inertial acceleration in the body frame:
/// a_x = dvx/dt - omega vy, a_y = dvy/dt + omega vx), omega a random walk; Jacobian F linearised at the
/// estimate (extended Kalman filter step). Update: the gyro (z = omega), then each wheel as a scalar
/// measurement z_i = J_i x (omni.h convention) in sequence. Slip: every wheel's normalised innovation against
/// the prediction is tested before the update; wheels beyond the gate are down-weighted, so slipping wheels
/// stop pulling the estimate and the accelerometer carries it until the wheels agree again.
class KalmanVelocityEstimator final : public VelocityEstimator {
 public:
  KalmanVelocityEstimator() : KalmanVelocityEstimator(KalmanEstimatorConfig{}) {}
  explicit KalmanVelocityEstimator(const KalmanEstimatorConfig& config);

  void update(const RobotSensors& sensors, const ActuatorOutputs& previous_outputs, float dt_s) override;
  control::BodyVelocity estimate() const override;
  void reset() override;

  /// Bit i set: wheel i was down-weighted as slipping in the last update.
  uint8_t slipping_wheels() const { return slipping_; }
  /// Number of updates in which at least one wheel was down-weighted.
  uint32_t slip_updates() const { return slip_updates_; }
  const Eigen::Matrix3f& covariance() const { return p_; }

 private:
  KalmanEstimatorConfig config_;
  std::array<Eigen::Matrix<float, 1, 3>, 4> h_{};  ///< wheel rows of the forward kinematics
  Eigen::Vector3f x_ = Eigen::Vector3f::Zero();
  Eigen::Matrix3f p_ = Eigen::Matrix3f::Identity();
  uint8_t slipping_ = 0;
  uint32_t slip_updates_ = 0;
  float all_slip_s_ = 0.0f;
};

}  // namespace kickscope::firmware
