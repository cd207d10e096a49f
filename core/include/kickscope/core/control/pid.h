// Discrete PID controller with selectable anti-windup, filtered derivative on the measurement, output limits,
// setpoint weighting and bumpless reset; plus Ziegler-Nichols starting gains.
//
// u = Kp * (b * r - y) + I - Kd * d/dt LowPass(y) + feed-forward, I += Ki * (r - y) * dt (backward Euler),
// then u is clamped to [output_min, output_max]. Anti-windup strategies after ros2_control's control_toolbox
// (NONE / CONDITIONAL_INTEGRATION / BACK_CALCULATION) and TIGERs' integrator clamping (docs/sources.md).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>

#include "kickscope/core/control/low_pass.h"

namespace kickscope::control {

enum class AntiWindup : uint8_t {
  kNone,             ///< the integrator runs freely (for comparison only)
  kClamping,         ///< the integrator is limited so that P + I + D stays within the output limits
  kConditional,      ///< no integration while saturated and the error pushes further into saturation
  kBackCalculation,  ///< I += (u_sat - u) / tracking_time_s * dt as well
};

struct PidGains {
  float kp = 0.0f;
  float ki = 0.0f;  ///< 1/s (Kp / Ti)
  float kd = 0.0f;  ///< s (Kp * Td)
};

struct PidConfig {
  PidGains gains;
  float sample_time_s = 0.001f;  ///< used by update() without dt
  float output_min = -std::numeric_limits<float>::infinity();
  float output_max = std::numeric_limits<float>::infinity();
  AntiWindup anti_windup = AntiWindup::kClamping;
  float tracking_time_s = 0.0f;          ///< back-calculation Tt; <= 0 uses 0.2 Ti (Ti = Kp / Ki)
  float derivative_filter_tau_s = 0.0f;  ///< low-pass time constant on the measurement derivative; 0 = none
  float setpoint_weight = 1.0f;          ///< b in the proportional term
};

/// Which Ziegler-Nichols (ultimate gain) rule to apply.
enum class ZieglerNicholsRule : uint8_t { kP, kPI, kPID };

/// Ziegler-Nichols starting gains from the ultimate gain `ku` and oscillation period `tu_s` (Kp = 0.6 Ku,
/// Ti = Tu / 2, Td = Tu / 8 for PID as in the indoor-navigation thesis, table 1; P: 0.5 Ku; PI: 0.45 Ku,
/// Ti = Tu / 1.2).
PidGains ziegler_nichols(float ku, float tu_s, ZieglerNicholsRule rule = ZieglerNicholsRule::kPID);

class Pid {
 public:
  Pid() = default;
  explicit Pid(const PidConfig& config) : config_(config), d_filter_(config.derivative_filter_tau_s) {}

  /// One step with the configured sample time.
  float update(float setpoint, float measurement, float feedforward = 0.0f) {
    return update(setpoint, measurement, feedforward, config_.sample_time_s);
  }
  /// One step of `dt_s` seconds (dt_s <= 0 leaves the state and returns the last output).
  float update(float setpoint, float measurement, float feedforward, float dt_s);

  /// Clears the integrator and derivative history.
  void reset();
  /// Bumpless transfer: sets the state so that the next update with this setpoint and measurement outputs
  /// `output` (e.g. when switching from manual to automatic).
  void reset_bumpless(float setpoint, float measurement, float output, float feedforward = 0.0f);

  void set_config(const PidConfig& config);
  const PidConfig& config() const { return config_; }
  float integral() const { return integral_; }
  float output() const { return output_; }
  bool saturated() const { return saturated_; }

 private:
  PidConfig config_;
  LowPass d_filter_;
  float integral_ = 0.0f;
  float prev_measurement_ = 0.0f;
  bool has_prev_ = false;
  float output_ = 0.0f;
  bool saturated_ = false;
};

// Inline: three of these run per robot and control tick.
inline float Pid::update(float setpoint, float measurement, float feedforward, float dt_s) {
  if (dt_s <= 0.0f) return output_;
  const PidGains& g = config_.gains;
  const float error = setpoint - measurement;
  const float p = g.kp * (config_.setpoint_weight * setpoint - measurement);

  // Derivative on the measurement (no kick on setpoint steps), low-pass filtered.
  float d = 0.0f;
  if (has_prev_) {
    const float dy = d_filter_.update((measurement - prev_measurement_) / dt_s, dt_s);
    d = -g.kd * dy;
  } else {
    d_filter_.reset(0.0f);
  }
  prev_measurement_ = measurement;
  has_prev_ = true;

  const float lo = config_.output_min;
  const float hi = config_.output_max;
  const float step = g.ki * error * dt_s;
  const float other = p + d + feedforward;

  switch (config_.anti_windup) {
    case AntiWindup::kNone:
      integral_ += step;
      break;
    case AntiWindup::kClamping: {
      integral_ += step;
      const float i_hi = std::max(0.0f, hi - other);
      const float i_lo = std::min(0.0f, lo - other);
      integral_ = std::clamp(integral_, i_lo, i_hi);
      break;
    }
    case AntiWindup::kConditional: {
      const float trial = other + integral_ + step;
      const bool pushes_high = trial > hi && step > 0.0f;
      const bool pushes_low = trial < lo && step < 0.0f;
      if (!pushes_high && !pushes_low) integral_ += step;
      break;
    }
    case AntiWindup::kBackCalculation: {
      integral_ += step;
      const float u = other + integral_;
      const float u_sat = std::clamp(u, lo, hi);
      float tt = config_.tracking_time_s;
      if (tt <= 0.0f) tt = g.ki > 0.0f && g.kp > 0.0f ? 0.2f * g.kp / g.ki : 1.0f;
      integral_ += (u_sat - u) * std::min(1.0f, dt_s / tt);
      break;
    }
  }

  const float u = other + integral_;
  output_ = std::clamp(u, lo, hi);
  saturated_ = output_ != u;
  return output_;
}

}  // namespace kickscope::control
