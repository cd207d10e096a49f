// The beacon method of the thesis (docs/sources.md, sections 3.1-3.2): position from the distance to a wall and the
// bearing to a beacon of known position on that wall, heading from a compass; plus the two-rangefinder wall
// reading and a two-wall fix. Closed forms, no state.
#pragma once

#include <optional>

#include "kickscope/core/field.h"

namespace kickscope::vision {

/// A straight wall as the line {p : normal . p = offset_m}; `normal` is a unit vector pointing from the field
/// towards the wall (so a point in the field has normal . p < offset_m).
struct WallLine {
  Vec2 normal = Vec2::UnitX();
  double offset_m = 0.0;
};

/// The wall line through `on_wall_m` whose outward normal is `normal` (normalised here).
WallLine wall_line(const Vec2& on_wall_m, const Vec2& normal);

/// Distance and relative angle to a wall from two parallel rangefinders on one side of the robot (thesis
/// section 3.2, sensors (1) and (2) of its Figure 6), `spacing_m` apart along the robot's side and `offset_m`
/// from the robot's centre to the sensor line. `angle_rad` is the robot's rotation away from parallel
/// (atan((r_rear - r_front) / spacing), 0 when both read the same: the thesis's "perpendicular" criterion).
struct WallReading {
  double distance_m = 0.0;  ///< from the robot's centre to the wall, along the wall's normal
  double angle_rad = 0.0;
};
WallReading wall_from_side_rangefinders(double r_front_m, double r_rear_m, double spacing_m, double offset_m);

/// Thesis Eq. (3.1) generalised to any heading: the robot is `distance_m` from `wall` (along its normal), its
/// compass gives `heading_rad` (field frame) and its camera sees the beacon at `bearing_rad` (robot frame, CCW
/// from forward). With u the field-frame direction heading + bearing, the beacon lies at range
/// rho = distance / (normal . u) and the robot at beacon - rho u. For the thesis's set-up (robot facing along the
/// wall normal, beacon at the origin) this is y = x tan(phi1). Empty when the ray to the beacon does not run
/// towards the wall (normal . u <= 1e-9).
std::optional<Vec2> beacon_fix(const WallLine& wall, const Vec2& beacon_m, double distance_m, double heading_rad,
                               double bearing_rad);

/// Position from the distances to two non-parallel walls (e.g. a side wall and an end wall at a corner).
/// Empty when the walls are (nearly) parallel.
std::optional<Vec2> two_wall_fix(const WallLine& wall_a, double distance_a_m, const WallLine& wall_b,
                                 double distance_b_m);

/// Heading (field frame) of a robot at `pos_m` that sees the beacon at `bearing_rad`: atan2(beacon - pos) -
/// bearing, wrapped to [-pi, pi). Replaces the compass when the position is known from two walls.
double heading_from_beacon(const Vec2& pos_m, const Vec2& beacon_m, double bearing_rad);

}  // namespace kickscope::vision
