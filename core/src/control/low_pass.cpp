// First-order low-pass filter (see low_pass.h).
#include "kickscope/core/control/low_pass.h"

namespace kickscope::control {

float LowPass::update(float x, float dt_s) {
  if (!primed_ || tau_s_ <= 0.0f) {
    y_ = x;
    primed_ = true;
    return y_;
  }
  if (dt_s <= 0.0f) return y_;
  const float alpha = dt_s / (tau_s_ + dt_s);
  y_ += alpha * (x - y_);
  return y_;
}

}  // namespace kickscope::control
