// The known walls of the RoboCupJunior field as the firmware models them (outer walls, goal back and side
// walls), with ray casting and point-to-wall distances used by the localiser and the obstacle map.
//
// Field frame (robot_io.h): origin at the centre spot, x along the 2.43 m length, metres. The goals sit in the
// 0.12 m outer area (RoboCupJunior soccer-rules field_specification: the mouth on the outer field line, 74 mm
// deep), so a ray towards a goal ends on the goal's back wall, 0.046 m before the outer wall behind it.
#pragma once

#include <array>
#include <cstdint>

#include "kickscope/core/control/vec.h"

namespace kickscope::firmware::rcj {

using control::Vec2f;

struct FieldModel {
  float half_length_m = 1.215f;         ///< centre to the end wall (|x|)
  float half_width_m = 0.91f;           ///< centre to the side wall (|y|)
  float goal_half_width_m = 0.30f;      ///< centre line to a goal's side wall (|y|)
  float goal_line_x_m = 1.095f;         ///< |x| of the goal mouth (inner edge of the goal's side walls)
  float goal_back_x_m = 1.169f;         ///< |x| of the goal's back wall
  float goal_wall_thickness_m = 0.02f;  ///< the side walls' front faces span |y| in [half width, + thickness]
};

/// The eight corners of the goals' side-wall front faces (x = +-goal_line_x, |y| = goal_half_width and
/// goal_half_width + thickness): point-like reflectors for a sonar.
std::array<Vec2f, 8> goal_posts(const FieldModel& field);

/// Which known surface a ray ends on.
enum class WallKind : uint8_t {
  kNone,      ///< the ray leaves the model (origin outside the walls)
  kEndWall,   ///< x = +-half_length (the outer wall at a goal end)
  kSideWall,  ///< y = +-half_width
  kGoalBack,  ///< x = +-goal_back_x, |y| < goal_half_width
  kGoalSide,  ///< y = +-goal_half_width between goal line and goal back
};

struct WallHit {
  WallKind kind = WallKind::kNone;
  float distance_m = 0.0f;    ///< along the ray
  float wall_coord_m = 0.0f;  ///< the wall's x (end wall, goal back) or y (side wall, goal side), signed
};

/// First known surface hit by the ray from `origin_m` in field direction `angle_rad`.
WallHit cast_ray(const FieldModel& field, const Vec2f& origin_m, float angle_rad);

/// The range a sonar at `sensor_m` with axis `axis_rad` and full cone `cone_rad` should read from the known
/// surfaces alone: the nearest wall point in the cone (rays at most 1 degree apart) or goal post (the mouth's
/// corners) inside it.
float expected_cone_range(const FieldModel& field, const Vec2f& sensor_m, float axis_rad, float cone_rad);

/// Distance from `p_m` to the nearest known surface (outer walls and the goals' three walls).
float distance_to_walls(const FieldModel& field, const Vec2f& p_m);

/// True when `p_m` lies inside the outer walls shrunk by `margin_m` (and not inside a goal).
bool inside_field(const FieldModel& field, const Vec2f& p_m, float margin_m);

}  // namespace kickscope::firmware::rcj
