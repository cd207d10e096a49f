// Discrete PID with anti-windup and Ziegler-Nichols gains (see pid.h).
#include "kickscope/core/control/pid.h"

#include <algorithm>
#include <cassert>

namespace kickscope::control {

PidGains ziegler_nichols(float ku, float tu_s, ZieglerNicholsRule rule) {
  assert(ku > 0.0f && tu_s > 0.0f);
  PidGains g;
  switch (rule) {
    case ZieglerNicholsRule::kP:
      g.kp = 0.5f * ku;
      break;
    case ZieglerNicholsRule::kPI:
      g.kp = 0.45f * ku;
      g.ki = g.kp / (tu_s / 1.2f);
      break;
    case ZieglerNicholsRule::kPID:
      g.kp = 0.6f * ku;
      g.ki = g.kp / (tu_s / 2.0f);
      g.kd = g.kp * (tu_s / 8.0f);
      break;
  }
  return g;
}

void Pid::set_config(const PidConfig& config) {
  config_ = config;
  d_filter_.set_time_constant(config.derivative_filter_tau_s);
}

void Pid::reset() {
  integral_ = 0.0f;
  prev_measurement_ = 0.0f;
  has_prev_ = false;
  output_ = 0.0f;
  saturated_ = false;
  d_filter_ = LowPass(config_.derivative_filter_tau_s);
}

void Pid::reset_bumpless(float setpoint, float measurement, float output, float feedforward) {
  reset();
  const float p = config_.gains.kp * (config_.setpoint_weight * setpoint - measurement);
  integral_ = output - p - feedforward;
  prev_measurement_ = measurement;
  has_prev_ = true;
  d_filter_.reset(0.0f);
  output_ = output;
}

float Pid::update(float setpoint, float measurement, float feedforward, float dt_s) {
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
