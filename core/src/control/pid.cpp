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

}  // namespace kickscope::control
