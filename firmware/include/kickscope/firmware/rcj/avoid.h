// Obstacle avoidance by propagating circles (docs/sources.md): from the robot towards the target, each new
// circle's centre sits on the previous circle and is turned away from the target direction (clockwise for the
// right-hand trajectory, counter-clockwise for the left) until no obstacle point lies inside it; both
// trajectories are built and the one whose last centre ends nearer the target is taken.
#pragma once

#include <array>
#include <span>

#include "kickscope/firmware/rcj/field_model.h"

namespace kickscope::firmware::rcj {

inline constexpr int kMaxCircles = 24;

struct AvoidConfig {
  float step_m = 0.10f;               ///< radius of the "green" circle: distance between successive centres
  float clearance_m = 0.15f;          ///< radius of the "blue" circle: obstacle points must stay outside it
  float angle_step_rad = 0.1745329f;  ///< 10 degrees per turn of the new centre
  float max_turn_rad = 2.6179939f;    ///< 150 degrees: beyond, the trajectory is blocked and ends
  float wall_margin_m = 0.10f;        ///< centres must stay this far inside the outer walls
  int max_circles = kMaxCircles;
  /// Keep the side taken last time unless the other ends this much nearer the target (no left/right flapping
  /// when the plan is redone every tick).
  float switch_margin_m = 0.15f;
};

enum class AvoidSide : int { kStraight = 0, kLeft = 1, kRight = -1 };

/// One propagated trajectory: circle centres from the robot onwards.
struct CircleTrajectory {
  std::array<Vec2f, kMaxCircles> centre{};
  int count = 0;
  bool reached = false;  ///< ended at the target (else: blocked or out of circles)
  bool blocked = false;  ///< no free direction within max_turn_rad
};

/// Propagates circles from `start_m` to `target_m` around `obstacles`, turning to `side` (kLeft or kRight).
/// `field` (may be null) keeps the centres inside the walls.
CircleTrajectory propagate_circles(const Vec2f& start_m, const Vec2f& target_m, std::span<const Vec2f> obstacles,
                                   AvoidSide side, const AvoidConfig& config, const FieldModel* field);

struct AvoidResult {
  AvoidSide side = AvoidSide::kStraight;
  Vec2f next_m{0.0f, 0.0f};  ///< the point to head for now
  CircleTrajectory trajectory;
};

/// Both trajectories and the choice: the side whose last centre is nearer the target (ties: fewer circles, then
/// left); when `previous` is kLeft or kRight that side is kept unless the other ends switch_margin_m nearer.
/// kStraight with next = target when the straight segment to the target keeps the clearance from every point.
AvoidResult avoid_obstacles_circles(const Vec2f& start_m, const Vec2f& target_m, std::span<const Vec2f> obstacles,
                                    const AvoidConfig& config, const FieldModel* field,
                                    AvoidSide previous = AvoidSide::kStraight);

/// True when no obstacle point lies within `clearance_m` of `p_m` (a target there cannot be reached).
bool point_clear(const Vec2f& p_m, std::span<const Vec2f> obstacles, float clearance_m);

}  // namespace kickscope::firmware::rcj
