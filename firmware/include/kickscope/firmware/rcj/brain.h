// The RoboCupJunior robot's main loop (shared/seeds/000): sensors in, actuators out, one call per control tick,
// with every algorithm of the seed behind it; no heap, no exceptions, deterministic.
#pragma once

#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

struct BrainConfig {
  RobotGeometry geometry;
  float field_length_m = 2.43f;  ///< inside the walls
  float field_width_m = 1.82f;
  float goal_width_m = 0.60f;
  Role initial_role = Role::kAttacker;
};

/// Public contract used by the simulator (the private part belongs to the firmware and may grow).
class Brain {
 public:
  explicit Brain(const BrainConfig& config);
  /// Starts from a known pose (placed by hand at kick-off): the localiser's last estimate.
  void reset(float x_m, float y_m, float heading_rad);
  /// One control tick; `dt_s` since the previous call (the simulator calls at 100 Hz).
  Actuators step(const Sensors& sensors, const GameState& game, float dt_s);
  /// What the robot believes after the last step.
  const Estimate& estimate() const { return estimate_; }

 private:
  BrainConfig config_;
  Estimate estimate_;
};

}  // namespace kickscope::firmware::rcj
