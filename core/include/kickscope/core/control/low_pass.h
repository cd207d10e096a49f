// First-order low-pass filter, allocation-free (used for derivative filtering and sensor smoothing).
#pragma once

namespace kickscope::control {

/// y[k] = y[k-1] + alpha * (x[k] - y[k-1]) with alpha = dt / (tau + dt) (backward-Euler discretisation of
/// tau * dy/dt + y = x). tau_s <= 0 passes the input through.
class LowPass {
 public:
  LowPass() = default;
  explicit LowPass(float tau_s) : tau_s_(tau_s) {}

  void set_time_constant(float tau_s) {
    tau_s_ = tau_s;
    alpha_dt_s_ = -1.0f;
  }
  void reset(float value) {
    y_ = value;
    primed_ = true;
  }
  /// Filters one sample taken dt_s after the previous one; the first sample primes the filter.
  float update(float x, float dt_s) {
    if (!primed_ || tau_s_ <= 0.0f) {
      y_ = x;
      primed_ = true;
      return y_;
    }
    if (dt_s <= 0.0f) return y_;
    if (dt_s != alpha_dt_s_) {  // a fixed control period divides once
      alpha_dt_s_ = dt_s;
      alpha_ = dt_s / (tau_s_ + dt_s);
    }
    y_ += alpha_ * (x - y_);
    return y_;
  }
  float value() const { return y_; }

 private:
  float tau_s_ = 0.0f;
  float y_ = 0.0f;
  float alpha_ = 0.0f;
  float alpha_dt_s_ = -1.0f;  ///< the dt alpha_ was computed for
  bool primed_ = false;
};

}  // namespace kickscope::control
