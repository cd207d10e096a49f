// The two-phase straight ball model's distances and speeds (see BallModel in kickscope/core/world.h).
#include <algorithm>
#include <cmath>

#include "kickscope/core/world.h"

namespace kickscope {

double rolling_distance_m(double v0_mps, const BallModel& model) {
  const double v_switch = model.k_switch * v0_mps;
  return (v0_mps * v0_mps - v_switch * v_switch) / (2.0 * std::abs(model.acc_slide_mps2)) +
         v_switch * v_switch / (2.0 * std::abs(model.acc_roll_mps2));
}

double speed_after_m(double v0_mps, double s_m, const BallModel& model) {
  const double v_switch = model.k_switch * v0_mps;
  const double slide_m = (v0_mps * v0_mps - v_switch * v_switch) / (2.0 * std::abs(model.acc_slide_mps2));
  if (s_m <= slide_m) return std::sqrt(std::max(0.0, v0_mps * v0_mps - 2.0 * std::abs(model.acc_slide_mps2) * s_m));
  return std::sqrt(std::max(0.0, v_switch * v_switch - 2.0 * std::abs(model.acc_roll_mps2) * (s_m - slide_m)));
}

}  // namespace kickscope
