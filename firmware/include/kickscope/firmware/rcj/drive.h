// The RoboCupJunior drive (docs/sources.md, "Robot movement"): the two diagonal motor pairs from the desired
// field direction and the compass (control::rcj_diagonal_drive), mapped onto the real motors of robot_io.h, and
// PID rotation while moving by "one side sped up by a factor, the other slowed by its inverse"
// (control::rcj_rotation_mix), completed by an additive turn where that mixing cannot turn the robot.
//
// Sign conventions. The seed's motors all count "forward" positive: the front-left/rear-right pair drives along
// the front-right diagonal (diag_right), the front-right/rear-left pair along the front-left diagonal
// (diag_left). robot_io.h's motors are positive 90 degrees CCW of their mount (0 FL +45, 1 RL +135, 2 RR +225,
// 3 FR +315), so real FL = -diag_right, RL = -diag_left, RR = +diag_right, FR = +diag_left.
//
// The seed's multiplicative mixing turns the robot only through the forward component of the motion: the
// torque of left x k, right / k is proportional to -(k - 1/k) * cos(phi) (phi the drive direction in the body
// frame, k - 1 the turn effort), so it turns the wrong way when driving backwards, and hardly at all sideways,
// slowly or standing still. We flip the mixing's sense when driving backwards and give it the share
// s = |cos(phi)| min(1, power / 0.4) of the turn; the rest, 1 - s, goes to an additive rotation (all four real
// duties + turn, which spins the robot counter-clockwise).
#pragma once

#include <array>

#include "kickscope/core/control/heading.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

using MotorDuties = std::array<float, kMotorCount>;

/// The seed's diagonal powers as duties of the real motors (robot_io.h indices and signs).
MotorDuties diagonal_to_motors(const control::DiagonalPowers& d);

/// Duties for a drive of `power` (0..1) in field direction `drive_rad` at compass heading `compass_rad`, with a
/// counter-clockwise turn effort `turn_ccw` (dimensionless, about -1..1; 0 = no turn), scaled down together
/// so that no |duty| exceeds 1.
MotorDuties mix_drive(float drive_rad, float power, float compass_rad, float turn_ccw);

struct DriveConfig {
  /// Heading PID: error in radians to turn effort. Effort 1 spins the standing robot at about
  /// max_wheel_speed / wheel_base_radius = 11 rad/s, so the gains are small.
  control::PidConfig heading_pid{{0.35f, 0.0f, 0.025f},          0.01f, -0.45f, 0.45f,
                                 control::AntiWindup::kClamping, 0.0f,  0.03f,  1.0f};
};

/// Compass-compensated drive with heading hold (state: the heading PID).
class DriveController {
 public:
  DriveController() : DriveController(DriveConfig{}) {}
  explicit DriveController(const DriveConfig& config) : heading_(config.heading_pid) {}
  /// Duties that drive at `power` towards field direction `drive_rad` while turning to `target_heading_rad`;
  /// the turn effort is further limited to +-`max_turn` (e.g. gentler turns while dribbling).
  MotorDuties update(float drive_rad, float power, float target_heading_rad, float compass_rad, float dt_s,
                     float max_turn = 1.0f);
  void reset() { heading_.reset(); }
  /// The last turn effort (CCW positive).
  float last_turn() const { return last_turn_; }

 private:
  control::HeadingHold heading_;
  float last_turn_ = 0.0f;
};

}  // namespace kickscope::firmware::rcj
