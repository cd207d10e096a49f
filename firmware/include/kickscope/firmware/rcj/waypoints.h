// Coordinate-based movement (docs/sources.md): a stack of waypoints whose top is the next point to reach,
// popped within an arrival tolerance (7 cm in the seed), and the path to the ball: a straight line to the
// tangent of a circle around the ball, then along that circle until the robot faces the goal behind the ball.
#pragma once

#include <array>

#include "kickscope/core/control/vec.h"

namespace kickscope::firmware::rcj {

using control::Vec2f;

inline constexpr int kMaxWaypoints = 48;

/// Fixed-capacity stack of field points (metres). The seed keeps x at even and y at odd indices of one array
/// with the next point last; this is the same stack with one Vec2f per entry.
class WaypointStack {
 public:
  explicit WaypointStack(float tolerance_m = 0.07f) : tolerance_m_(tolerance_m) {}
  /// False (and nothing pushed) when full.
  bool push(const Vec2f& p_m);
  void pop() {
    if (size_ > 0) --size_;
  }
  void clear() { size_ = 0; }
  bool empty() const { return size_ == 0; }
  int size() const { return size_; }
  /// The next point to reach; only valid when not empty.
  const Vec2f& top() const { return points_[static_cast<size_t>(size_ - 1)]; }
  /// Entry `i` counted from the bottom (0 = the final point).
  const Vec2f& at(int i) const { return points_[static_cast<size_t>(i)]; }
  /// Pops every top point within the tolerance of `pos_m`; returns true while points remain.
  bool advance(const Vec2f& pos_m);
  /// Field direction from `pos_m` to the top point (seed: the tangent of the angle between the points).
  float direction_from(const Vec2f& pos_m) const;
  float tolerance() const { return tolerance_m_; }

 private:
  std::array<Vec2f, kMaxWaypoints> points_{};
  int size_ = 0;
  float tolerance_m_;
};

struct BallPathConfig {
  float circle_radius_m = 0.20f;    ///< r: the least distance kept from the ball until behind it
  float line_spacing_m = 0.15f;     ///< points along the straight part
  float arc_step_rad = 0.3490659f;  ///< 20 degrees between arc points
  float push_through_m = 0.15f;     ///< the last point, beyond the ball towards the goal
  /// Points are kept this far inside the walls (|x| <= half_length - margin, |y| <= half_width - margin):
  /// for a ball near a wall the way round it would leave the field.
  float wall_margin_m = 0.10f;
  float half_length_m = 1.215f;
  float half_width_m = 0.91f;
};

/// Replaces the contents of `path` with the way from `robot_m` to the ball at `ball_m`, to be pushed towards
/// `goal_m`: line points to the tangent point on the circle around the ball, arc points the shorter way round
/// to the point behind the ball (opposite the goal), then the push-through point, each clamped inside the walls.
/// Returns the number of points pushed (0 when the path did not fit).
int plan_ball_path(const Vec2f& robot_m, const Vec2f& ball_m, const Vec2f& goal_m, const BallPathConfig& config,
                   WaypointStack* path);

}  // namespace kickscope::firmware::rcj
