// The robot's control loop (see robot_controller.h): ramp, velocity PID plus feed-forward, wheel setpoints.
#include "kickscope/firmware/robot_controller.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware {

namespace {

KalmanEstimatorConfig with_geometry(KalmanEstimatorConfig config, const control::WheelGeometry& geometry) {
  config.geometry = geometry;
  return config;
}

}  // namespace

ControllerConfig ControllerConfig::trapezoid_test() {
  ControllerConfig c;
  c.translation = {2.0f, 2.0f};
  c.pid_xy.gains = {0.5f, 5.0f, 0.0f};
  c.pid_xy.sample_time_s = 0.001f;
  c.pid_xy.output_min = -1.0f;
  c.pid_xy.output_max = 1.0f;
  c.pid_xy.anti_windup = control::AntiWindup::kClamping;
  c.pid_omega = c.pid_xy;
  c.pid_omega.output_min = -5.0f;
  c.pid_omega.output_max = 5.0f;
  return c;
}

ControllerConfig ControllerConfig::match() {
  ControllerConfig c = trapezoid_test();
  c.translation = {3.0f, 3.0f};
  c.max_alpha_radps2 = 40.0f;
  c.max_omega_radps = 10.0f;
  return c;
}

RobotController::RobotController(const ControllerConfig& config)
    : config_(config),
      kinematics_(config.geometry),
      encoder_estimator_(config.geometry, config.estimator_tau_s, config.omega_from_gyro),
      kalman_estimator_(with_geometry(config.kalman, config.geometry)),
      ramp_xy_(config.translation),
      ramp_omega_({config.max_alpha_radps2, config.max_omega_radps}),
      pid_vx_(config.pid_xy),
      pid_vy_(config.pid_xy),
      pid_omega_(config.pid_omega),
      battery_filter_(config.battery_filter_tau_s) {}

void RobotController::reset() {
  encoder_estimator_.reset();
  kalman_estimator_.reset();
  if (external_estimator_ != nullptr) external_estimator_->reset();
  ramp_xy_.reset(control::Vec2f::Zero());
  ramp_omega_.reset(0.0f);
  pid_vx_.reset();
  pid_vy_.reset();
  pid_omega_.reset();
  last_outputs_ = {};
  telemetry_ = {};
  seen_link_ = false;
}

ActuatorOutputs RobotController::tick(const MotionCommand& command, const RobotSensors& sensors, float dt_s) {
  uint8_t status = kStatusOk;

  // Link supervision: the timer starts at the first tick, so a robot that never hears the AI stops too.
  if (!seen_link_) {
    last_link_t_s_ = sensors.t_s;
    seen_link_ = true;
  }
  if (sensors.link_ok) last_link_t_s_ = sensors.t_s;
  const bool link_lost = sensors.t_s - last_link_t_s_ > config_.link_timeout_s;
  if (link_lost) status |= kStatusNoLink;

  if (battery_filter_.update(sensors.battery_v, dt_s) < config_.low_battery_v) status |= kStatusLowBattery;

  // Reference: the command (or zero when the link is lost) through the acceleration-limited ramps.
  const control::Vec2f target = link_lost ? control::Vec2f::Zero() : control::Vec2f(command.vx_mps, command.vy_mps);
  const float target_omega = link_lost ? 0.0f : command.omega_radps;
  const control::Vec2f ref = ramp_xy_.update(target, dt_s);
  const float ref_omega = ramp_omega_.update(target_omega, dt_s);

  VelocityEstimator& builtin = config_.estimator == EstimatorKind::kKalman
                                   ? static_cast<VelocityEstimator&>(kalman_estimator_)
                                   : static_cast<VelocityEstimator&>(encoder_estimator_);
  VelocityEstimator& estimator = external_estimator_ != nullptr ? *external_estimator_ : builtin;
  estimator.update(sensors, last_outputs_, dt_s);
  const control::BodyVelocity est = estimator.estimate();

  const float ff = config_.feedforward_gain;
  control::BodyVelocity u;
  u.vx_mps = pid_vx_.update(ref.x(), est.vx_mps, 0.0f, dt_s) + ff * ref.x();
  u.vy_mps = pid_vy_.update(ref.y(), est.vy_mps, 0.0f, dt_s) + ff * ref.y();
  u.omega_radps = pid_omega_.update(ref_omega, est.omega_radps, 0.0f, dt_s) + ff * ref_omega;

  ActuatorOutputs out;
  out.wheel_speed_radps = kinematics_.wheel_speeds(u);
  float max_abs = 0.0f;
  for (float w : out.wheel_speed_radps) max_abs = std::max(max_abs, std::abs(w));
  if (max_abs > config_.max_wheel_speed_radps) {
    const float scale = config_.max_wheel_speed_radps / max_abs;
    for (float& w : out.wheel_speed_radps) w *= scale;
    status |= kStatusWheelLimited;
  }
  if (!link_lost) {
    out.kick_speed_mps = std::clamp(command.kick_speed_mps, 0.0f, config_.max_kick_speed_mps);
    out.chip = command.chip;
    out.dribbler_rpm = std::clamp(command.dribbler_rpm, 0.0f, config_.max_dribbler_rpm);
  }
  last_outputs_ = out;

  telemetry_.est_vx_mps = est.vx_mps;
  telemetry_.est_vy_mps = est.vy_mps;
  telemetry_.est_omega_radps = est.omega_radps;
  telemetry_.ref_vx_mps = ref.x();
  telemetry_.ref_vy_mps = ref.y();
  telemetry_.ref_omega_radps = ref_omega;
  telemetry_.status = status;
  return out;
}

}  // namespace kickscope::firmware
