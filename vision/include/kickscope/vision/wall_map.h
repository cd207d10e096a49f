// The field's walls as line segments (boundary walls and the goals' side and back walls), ray casting against
// them, and a precomputed distance-to-wall grid for the particle filter's likelihood-field measurement model.
#pragma once

#include <vector>

#include "kickscope/core/field.h"

namespace kickscope::vision {

/// One wall segment in the field frame (metres). Segments are two-sided: a ray hits them from either side.
struct WallSegment {
  Vec2 a_m = Vec2::Zero();
  Vec2 b_m = Vec2::Zero();
};

struct WallMap {
  FieldKind kind = FieldKind::kSslDivisionB;
  Rect bounds;  ///< inside of the boundary walls (FieldGeometry::wall_area())
  std::vector<WallSegment> segments;
};

/// The walls of `field`: the four boundary walls (FieldGeometry::wall_area()) and, for each goal, its two side
/// walls (from the inner posts on the goal line, goal_depth_m deep) and its back wall. Wall thickness is ignored
/// (each wall is the line of its inner face).
WallMap make_wall_map(const FieldGeometry& field);

/// Range in metres from `origin_m` along the field-frame direction `angle_rad` to the nearest wall, or 0 when no
/// wall is hit within `max_range_m` (the PseudoScan convention for "no return").
double cast_ray(const WallMap& map, const Vec2& origin_m, double angle_rad, double max_range_m);

/// Distance in metres from `p_m` to the nearest wall segment.
double distance_to_walls(const WallMap& map, const Vec2& p_m);

/// Distance to the nearest wall sampled on a square grid covering the map's bounds plus `margin_m`, cell centres
/// at min + (i + 0.5) * resolution. Lookups outside the grid return `outside_m`.
class DistanceGrid {
 public:
  DistanceGrid(const WallMap& map, double resolution_m, double margin_m = 0.1);

  /// Distance at the cell containing `p_m` (nearest-cell lookup).
  double at(const Vec2& p_m) const;
  double resolution_m() const { return resolution_m_; }
  int cols() const { return cols_; }
  int rows() const { return rows_; }

  static constexpr double kOutsideM = 1.0;  ///< returned for points off the grid

 private:
  Vec2 origin_m_;
  double resolution_m_;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<float> dist_m_;  ///< row-major, row = y
};

}  // namespace kickscope::vision
