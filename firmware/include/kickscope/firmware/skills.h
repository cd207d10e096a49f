// Building blocks of the team AI: moving to points around obstacles, ball interception, pass lanes, shot
// targets, goalkeeper positioning and a tiny deterministic PRNG. All allocation-free, field frame, SI units.
#pragma once

#include <cstdint>
#include <span>

#include "kickscope/core/control/profile.h"
#include "kickscope/core/control/vec.h"

namespace kickscope::firmware {

using control::Vec2f;

/// xorshift32 (Marsaglia 2003, shifts 13/17/5): a tiny deterministic generator, one per team.
class Xorshift32 {
 public:
  explicit Xorshift32(uint32_t seed = 1u) : state_(seed == 0u ? 0x9e3779b9u : seed) {}
  uint32_t next() {
    state_ ^= state_ << 13;
    state_ ^= state_ >> 17;
    state_ ^= state_ << 5;
    return state_;
  }
  /// Uniform in [0, 1).
  float uniform() { return static_cast<float>(next() >> 8) * (1.0f / 16777216.0f); }
  float uniform(float lo, float hi) { return lo + (hi - lo) * uniform(); }
  uint32_t state() const { return state_; }

 private:
  uint32_t state_;
};

/// Distance from `p` to the segment [a, b].
float distance_to_segment(const Vec2f& p, const Vec2f& a, const Vec2f& b);

/// Smallest distance of any of `obstacles` to the segment [from, to] (infinity when there are none).
float lane_clearance(const Vec2f& from, const Vec2f& to, std::span<const Vec2f> obstacles);

/// True when no obstacle comes closer than `clearance_m` to the segment [from, to].
inline bool lane_free(const Vec2f& from, const Vec2f& to, std::span<const Vec2f> obstacles, float clearance_m) {
  return lane_clearance(from, to, obstacles) >= clearance_m;
}

/// The next point to head for on the way from `from` to `to`: `to` itself when the straight path keeps
/// `clearance_m` from every obstacle, otherwise a detour point beside the first blocking obstacle, on the side
/// that deviates less (left/right circle propagation as in the RoboCupJunior robot, docs/sources.md; one level
/// deep).
Vec2f avoid_obstacles(const Vec2f& from, const Vec2f& to, std::span<const Vec2f> obstacles, float clearance_m);

/// Global velocity that brings a robot at `pos_m` to rest at `target_m`: towards the target at
/// min(max_vel, sqrt(2 * max_acc * distance), gain * distance) (so it brakes in time), zero within `tol_m`.
Vec2f velocity_to(const Vec2f& pos_m, const Vec2f& target_m, const control::ProfileLimits& limits, float tol_m = 0.01f,
                  float gain_per_s = 4.0f);

/// Angular velocity turning `heading_rad` towards `target_rad` (P control, wrapped, limited).
float omega_to(float heading_rad, float target_rad, float gain_per_s, float max_omega_radps);

/// The point on the ball's straight, decelerating path (deceleration |ball_decel_mps2|: either sign is read as
/// slowing down, so a BallModel acceleration such as -0.26 m/s^2 can be passed as is) that a robot at
/// `robot_pos_m` moving at `robot_speed_mps` reaches no later than the ball; the ball's resting point when
/// no earlier point works; the ball position when the ball is (almost) still.
Vec2f intercept_point(const Vec2f& robot_pos_m, float robot_speed_mps, const Vec2f& ball_pos_m,
                      const Vec2f& ball_vel_mps, float ball_decel_mps2);

/// Where the ball is after rolling for `t_s` at constant deceleration |ball_decel_mps2| (stops, never reverses).
Vec2f ball_position_after(const Vec2f& ball_pos_m, const Vec2f& ball_vel_mps, float ball_decel_mps2, float t_s);

struct ShotChoice {
  Vec2f target_m = Vec2f::Zero();  ///< point on the goal line to aim at
  float open_width_m = 0.0f;       ///< width of the free interval of the goal mouth around the target
};

/// Aims at the centre of the widest part of the goal mouth (centre `goal_center_m`, width `goal_width_m`,
/// along y) that no blocker (goalkeeper, defenders) shadows by less than `clearance_m` from `ball_m`: for a
/// lone goalkeeper this is the open side between the keeper and a post.
ShotChoice choose_shot(const Vec2f& ball_m, const Vec2f& goal_center_m, float goal_width_m,
                       std::span<const Vec2f> blockers, float clearance_m);

/// Goalkeeper spot on its goal line between the ball and the goal centre: on the bisector of the ball-post
/// angle, `depth_m` in front of the line (towards the field), y limited to the goal mouth.
/// `goal_side` is +1 for the goal at +x, -1 for the goal at -x.
Vec2f keeper_position(const Vec2f& ball_m, const Vec2f& goal_center_m, float goal_width_m, int goal_side,
                      float depth_m);

/// Pass speed for a pass of `distance_m`: 2 m/s for short passes up to 4 m/s from 5 m, linear between.
float pass_speed_mps(float distance_m);

/// True when a robot at `robot_pos_m` facing `orientation_rad` has the ball in front of its dribbler: the ball
/// is within `reach_m` of the dribbler point `front_m` ahead of the centre and within `lateral_m` sideways.
bool ball_at_dribbler(const Vec2f& robot_pos_m, float orientation_rad, const Vec2f& ball_m, float front_m,
                      float reach_m, float lateral_m);

/// True when the robot's heading is within `tol_rad` of the direction to `target_m`.
bool facing(const Vec2f& robot_pos_m, float orientation_rad, const Vec2f& target_m, float tol_rad);

/// Keeps `p` inside the rectangle |x| <= half_length - margin, |y| <= half_width - margin.
Vec2f clamp_to_field(const Vec2f& p, float half_length_m, float half_width_m, float margin_m);

}  // namespace kickscope::firmware
