// The simulated ball: two-phase straight rolling model, a simple chip model, and collisions with the
// boundary walls and the goal frames.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "kickscope/core/field.h"

namespace kickscope::sim {

/// Ball model parameters. Decelerations are positive magnitudes in m/s^2.
///
/// Defaults: the ER-Force tracker's figures for a real field (robotics-erlangen/framework
/// config/field-properties; docs/sources.md, Public code): sliding 2.79 m/s^2,
/// rolling 0.33 m/s^2, switch at 0.7 of the initial speed (a solid sphere starts rolling without slip at 5/7
/// of its initial speed; 0.7 is the measured value, close to 5/7 = 0.714).
struct BallParams {
  double acc_slide_mps2 = 2.79;
  double acc_roll_mps2 = 0.33;
  double k_switch = 0.7;
  double radius_m = 0.0215;
  double stop_speed_mps = 0.01;    ///< below this the ball is at rest
  double wall_restitution = 0.5;   ///< boundary walls and goal frames (normal component)
  double robot_restitution = 0.6;  ///< robot bodies (ER-Force measured 0.60)
  double gravity_mps2 = 9.81;
  double chip_damping_z = 0.5;   ///< vertical speed kept on each bounce of a chip
  double chip_damping_xy = 0.7;  ///< horizontal speed kept on each bounce of a chip
};

/// Ball state in the field frame. `phase_start_speed_mps` is the speed when the current sliding phase began
/// (at a kick or a collision); the ball rolls once its speed drops to k_switch times that.
struct BallState {
  Vec2 pos_m = Vec2::Zero();
  Vec2 vel_mps = Vec2::Zero();
  double z_m = 0.0;
  double vz_mps = 0.0;
  double phase_start_speed_mps = 0.0;
  bool rolling = true;
  bool airborne() const { return z_m > 0.0 || vz_mps > 0.0; }
};

/// Starts a new sliding phase at the current speed (after a kick or a bounce).
void restart_slide(BallState& ball);

/// Sets the ball velocity as a kick does: horizontal velocity `vel_mps`, vertical speed `vz_mps` (0 = flat).
void kick_ball(BallState& ball, const Vec2& vel_mps, double vz_mps);

/// Advances the free ball by dt_s (deceleration of the current phase, chip flight and bounces).
void step_ball_motion(BallState& ball, const BallParams& params, double dt_s);

/// A line segment with a thickness: a wall face or a goal frame part.
struct WallSegment {
  Vec2 a_m;
  Vec2 b_m;
  double half_thickness_m = 0.0;
};

/// Pushes a disc (a robot body of `radius_m`) at `pos_m` out of the wall `w` along the wall's normal and removes
/// its velocity into the wall; nothing happens when the disc does not reach the wall.
void push_disc_out_of_wall(Vec2& pos_m, Vec2& vel_mps, double radius_m, const WallSegment& w);

/// Moves two overlapping discs of `radius_m` (robot bodies) apart by half the overlap each; returns the unit
/// normal from `a` to `b` when they overlapped (for the caller's velocity exchange), nothing otherwise.
/// Inline: the match loop tests every robot pair at every step, and almost all of them are apart.
inline std::optional<Vec2> separate_discs(Vec2& a_m, Vec2& b_m, double radius_m) {
  const Vec2 d = b_m - a_m;
  const double dist2 = d.squaredNorm();
  if (dist2 >= 4.0 * radius_m * radius_m) return std::nullopt;
  const double dist = std::sqrt(dist2);
  const Vec2 n = dist > 1e-9 ? Vec2(d / dist) : Vec2(1.0, 0.0);
  const double overlap = 2.0 * radius_m - dist;
  a_m -= 0.5 * overlap * n;
  b_m += 0.5 * overlap * n;
  return n;
}

/// The walls of an SSL field: the four boundary walls (inside faces) and for each goal the two side walls and
/// the back wall (0.02 m thick, inner faces at the goal width/depth of `field`).
std::vector<WallSegment> field_walls(const FieldGeometry& field);

/// Pushes the ball out of any wall it penetrates and reflects the normal velocity component with the wall
/// restitution. Returns true when a bounce happened. Airborne balls above the goal height pass over goal walls.
bool collide_ball_with_walls(BallState& ball, const BallParams& params, const std::vector<WallSegment>& walls,
                             double goal_height_m);

/// Moves the free ball by dt_s in equal substeps of at most `max_step_m` of travel, each followed by the wall
/// collisions. A goal frame is 2 cm thick: a ball centre within radius + 1 cm of its middle line touches it, so
/// a longer move per check could carry the ball across the frame (into the goal through its side wall).
void move_free_ball(BallState& ball, const BallParams& params, const std::vector<WallSegment>& walls,
                    double goal_height_m, double dt_s, double max_step_m);

}  // namespace kickscope::sim
