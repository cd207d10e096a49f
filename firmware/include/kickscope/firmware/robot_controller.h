// The robot's own fixed-rate control loop: ramped velocity reference, per-axis velocity PID on the estimated
// body velocity plus feed-forward, wheel speed setpoints, link-loss stop and status.
//
// Firmware rules: fixed-size state, no heap, no exceptions, no RTTI, no I/O; links only kickscope_core_control.
#pragma once

#include <array>
#include <cstdint>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/control/pid.h"
#include "kickscope/core/control/profile.h"
#include "kickscope/firmware/velocity_estimator.h"

namespace kickscope::firmware {

/// What the AI commands: velocity in the robot's LOCAL frame (x forward, y left, CCW).
struct MotionCommand {
  float vx_mps = 0.0f, vy_mps = 0.0f, omega_radps = 0.0f;
  float kick_speed_mps = 0.0f;  ///< 0 = do not kick; otherwise kick (or chip) at the next contact
  bool chip = false;
  float dribbler_rpm = 0.0f;
};

/// Status bits (KIKS 2024 TDP section 2.2 status indicator: none / low battery / no AI connection).
inline constexpr uint8_t kStatusOk = 0;
inline constexpr uint8_t kStatusLowBattery = 1u << 0;
inline constexpr uint8_t kStatusNoLink = 1u << 1;        ///< no command for longer than link_timeout_s
inline constexpr uint8_t kStatusWheelLimited = 1u << 2;  ///< wheel setpoints were scaled down to the limit

struct ControllerTelemetry {
  float est_vx_mps = 0.0f, est_vy_mps = 0.0f, est_omega_radps = 0.0f;  ///< estimated local velocity
  float ref_vx_mps = 0.0f, ref_vy_mps = 0.0f, ref_omega_radps = 0.0f;  ///< ramped reference
  uint8_t status = kStatusOk;
};

/// Which built-in estimator the controller uses (an external one set with set_estimator() overrides both).
enum class EstimatorKind : uint8_t {
  kEncoder,  ///< EncoderEstimator: encoders only (optionally omega from the gyro)
  kKalman,   ///< KalmanVelocityEstimator: encoders + IMU with slip gating
};

struct ControllerConfig {
  control::WheelGeometry geometry = control::default_ssl_robot();
  control::ProfileLimits translation{2.0f, 2.0f};  ///< reference ramp (norm of the local velocity), m/s^2, m/s
  float max_alpha_radps2 = 40.0f;                  ///< rotation ramp
  float max_omega_radps = 10.0f;
  float max_wheel_speed_radps = 200.0f;  ///< all wheels are scaled down together above this
  float max_kick_speed_mps = 6.5f;       ///< SSL rule limit on ball speed
  float max_dribbler_rpm = 20000.0f;
  /// Velocity PIDs (their outputs are velocity corrections added to the feed-forward reference).
  control::PidConfig pid_xy;
  control::PidConfig pid_omega;
  float feedforward_gain = 1.0f;
  float estimator_tau_s = 0.002f;
  bool omega_from_gyro = false;
  EstimatorKind estimator = EstimatorKind::kEncoder;
  KalmanEstimatorConfig kalman;  ///< used when estimator is kKalman (its geometry is replaced by `geometry`)
  float link_timeout_s = 0.1f;   ///< stop after this long without link_ok
  float low_battery_v = 14.4f;   ///< 4S LiPo at 3.6 V per cell
  float battery_filter_tau_s = 1.0f;

  /// Defaults for the trapezoid tests (2 m/s^2, 2 m/s, KIKS 2024 TDP section 3.1) at 1 kHz.
  static ControllerConfig trapezoid_test();
  /// Defaults for matches (3 m/s^2, 3 m/s).
  static ControllerConfig match();
};

class RobotController {
 public:
  explicit RobotController(const ControllerConfig& config);

  /// One control tick of `dt_s` seconds (e.g. 0.001 at 1 kHz). `command` is the latest command received;
  /// when sensors.link_ok has been false for longer than link_timeout_s the robot ramps to a stop and does not
  /// kick or dribble until the link returns.
  ActuatorOutputs tick(const MotionCommand& command, const RobotSensors& sensors, float dt_s);
  const ControllerTelemetry& telemetry() const { return telemetry_; }

  /// Replaces the built-in estimator (not owned; nullptr restores the built-in one).
  void set_estimator(VelocityEstimator* estimator) { external_estimator_ = estimator; }
  /// Clears ramps, PIDs and the estimator (robot at rest).
  void reset();
  const ControllerConfig& config() const { return config_; }
  const control::OmniKinematics& kinematics() const { return kinematics_; }

 private:
  ControllerConfig config_;
  control::OmniKinematics kinematics_;
  EncoderEstimator encoder_estimator_;
  KalmanVelocityEstimator kalman_estimator_;
  VelocityEstimator* external_estimator_ = nullptr;
  control::VelocityRamp2D ramp_xy_;
  control::VelocityRamp ramp_omega_;
  control::Pid pid_vx_, pid_vy_, pid_omega_;
  control::LowPass battery_filter_;
  ActuatorOutputs last_outputs_;
  ControllerTelemetry telemetry_;
  float last_link_t_s_ = 0.0f;
  bool seen_link_ = false;
};

}  // namespace kickscope::firmware
