// Encoder-only and encoder + IMU Kalman velocity estimators (see velocity_estimator.h).
#include "kickscope/firmware/velocity_estimator.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace kickscope::firmware {

EncoderEstimator::EncoderEstimator(const control::WheelGeometry& geometry, float filter_tau_s, bool use_gyro)
    : kinematics_(geometry), use_gyro_(use_gyro) {
  for (control::LowPass& f : filters_) f.set_time_constant(filter_tau_s);
}

void EncoderEstimator::update(const RobotSensors& sensors, const ActuatorOutputs& /*previous_outputs*/, float dt_s) {
  const control::BodyVelocity raw = kinematics_.body_velocity(sensors.wheel_speed_radps);
  estimate_.vx_mps = filters_[0].update(raw.vx_mps, dt_s);
  estimate_.vy_mps = filters_[1].update(raw.vy_mps, dt_s);
  estimate_.omega_radps = filters_[2].update(use_gyro_ ? sensors.gyro_z_radps : raw.omega_radps, dt_s);
}

void EncoderEstimator::reset() {
  for (control::LowPass& f : filters_) f.reset(0.0f);
  estimate_ = {};
}

KalmanVelocityEstimator::KalmanVelocityEstimator(const KalmanEstimatorConfig& config) : config_(config) {
  const control::WheelGeometry& g = config.geometry;
  for (int i = 0; i < g.num_wheels; ++i) {
    const float a = g.angle_rad[i];
    h_[i] << -std::sin(a) / g.wheel_radius_m, std::cos(a) / g.wheel_radius_m, g.robot_radius_m / g.wheel_radius_m;
  }
  reset();
}

void KalmanVelocityEstimator::reset() {
  x_.setZero();
  const float s2 = config_.initial_sigma_mps * config_.initial_sigma_mps;
  p_ = Eigen::Vector3f(s2, s2, s2 / (config_.geometry.robot_radius_m * config_.geometry.robot_radius_m)).asDiagonal();
  slipping_ = 0;
  slip_updates_ = 0;
  all_slip_s_ = 0.0f;
}

control::BodyVelocity KalmanVelocityEstimator::estimate() const {
  return {x_(0), x_(1), x_(2)};
}

void KalmanVelocityEstimator::update(const RobotSensors& sensors, const ActuatorOutputs& /*previous_outputs*/,
                                     float dt_s) {
  // Prediction with the accelerometer as control input.
  const float vx = x_(0), vy = x_(1), w = x_(2);
  x_(0) = vx + (sensors.accel_x_mps2 + w * vy) * dt_s;
  x_(1) = vy + (sensors.accel_y_mps2 - w * vx) * dt_s;
  Eigen::Matrix3f f = Eigen::Matrix3f::Identity();
  f(0, 1) = w * dt_s;
  f(0, 2) = vy * dt_s;
  f(1, 0) = -w * dt_s;
  f(1, 2) = -vx * dt_s;
  const float qv = config_.accel_sigma_mps2 * dt_s * config_.accel_sigma_mps2 * dt_s;
  const float qw = config_.alpha_sigma_radps2 * dt_s * config_.alpha_sigma_radps2 * dt_s;
  p_ = f * p_ * f.transpose();
  p_(0, 0) += qv;
  p_(1, 1) += qv;
  p_(2, 2) += qw;

  // Slip gate: every wheel against the prediction, before any update.
  const int n = config_.geometry.num_wheels;
  const float r_wheel = config_.encoder_sigma_radps * config_.encoder_sigma_radps;
  const float gate2 = config_.slip_gate_sigma * config_.slip_gate_sigma;
  uint8_t slipping = 0;
  for (int i = 0; i < n; ++i) {
    const float nu = sensors.wheel_speed_radps[i] - (h_[i] * x_)(0);
    const float s = (h_[i] * p_ * h_[i].transpose())(0) + r_wheel;
    if (nu * nu > gate2 * s) slipping = static_cast<uint8_t>(slipping | (1u << i));
  }
  slipping_ = slipping;
  if (slipping != 0) ++slip_updates_;
  const auto all_wheels = static_cast<uint8_t>((1u << n) - 1u);
  all_slip_s_ = slipping == all_wheels ? all_slip_s_ + dt_s : 0.0f;
  if (all_slip_s_ > config_.max_all_slip_s) {
    const uint32_t updates = slip_updates_;
    reset();
    slip_updates_ = updates;
    // Least-squares body velocity from the wheels: x = (H^T H)^-1 H^T z.
    Eigen::Matrix3f hth = Eigen::Matrix3f::Zero();
    Eigen::Vector3f htz = Eigen::Vector3f::Zero();
    for (int i = 0; i < n; ++i) {
      hth += h_[i].transpose() * h_[i];
      htz += h_[i].transpose() * sensors.wheel_speed_radps[i];
    }
    x_ = hth.ldlt().solve(htz);
    x_(2) = sensors.gyro_z_radps;
    return;
  }

  // Scalar updates: gyro, then the wheels (down-weighted when slipping).
  auto scalar_update = [this](const Eigen::Matrix<float, 1, 3>& h, float z, float r) {
    const Eigen::Vector3f ph = p_ * h.transpose();
    const float s = (h * ph)(0) + r;
    const Eigen::Vector3f k = ph / s;
    x_ += k * (z - (h * x_)(0));
    p_ -= k * ph.transpose();
    p_ = 0.5f * (p_ + p_.transpose());  // keep it symmetric in float
  };
  scalar_update(Eigen::Matrix<float, 1, 3>(0.0f, 0.0f, 1.0f), sensors.gyro_z_radps,
                config_.gyro_sigma_radps * config_.gyro_sigma_radps);
  for (int i = 0; i < n; ++i) {
    const bool slip = (slipping & (1u << i)) != 0;
    scalar_update(h_[i], sensors.wheel_speed_radps[i], slip ? r_wheel * config_.slip_variance_factor : r_wheel);
  }
}

}  // namespace kickscope::firmware
