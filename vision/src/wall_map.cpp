// Wall segments of a field, ray casting and the distance-to-wall grid (see wall_map.h).
#include "kickscope/vision/wall_map.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace kickscope::vision {
namespace {

double cross(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double point_segment_distance(const Vec2& p, const WallSegment& s) {
  const Vec2 ab = s.b_m - s.a_m;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - s.a_m).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (s.a_m + u * ab)).norm();
}

}  // namespace

WallMap make_wall_map(const FieldGeometry& field) {
  WallMap map;
  map.kind = field.kind;
  map.bounds = field.wall_area();
  const Vec2 lo = map.bounds.min_m, hi = map.bounds.max_m;
  map.segments.push_back({Vec2(lo.x(), lo.y()), Vec2(hi.x(), lo.y())});
  map.segments.push_back({Vec2(hi.x(), lo.y()), Vec2(hi.x(), hi.y())});
  map.segments.push_back({Vec2(hi.x(), hi.y()), Vec2(lo.x(), hi.y())});
  map.segments.push_back({Vec2(lo.x(), hi.y()), Vec2(lo.x(), lo.y())});
  for (int side : {-1, 1}) {
    const GoalMouth g = field.goal(side);
    const Vec2 back(side * field.goal_depth_m, 0.0);
    map.segments.push_back({g.left_post_m, g.left_post_m + back});
    map.segments.push_back({g.right_post_m, g.right_post_m + back});
    map.segments.push_back({g.left_post_m + back, g.right_post_m + back});
  }
  return map;
}

double cast_ray(const WallMap& map, const Vec2& origin_m, double angle_rad, double max_range_m) {
  const Vec2 d(std::cos(angle_rad), std::sin(angle_rad));
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& s : map.segments) {
    // origin + t d = a + u (b - a), t >= 0, u in [0, 1].
    const Vec2 e = s.b_m - s.a_m;
    const double denom = cross(d, e);
    if (std::abs(denom) < 1e-12) continue;  // parallel: grazing rays see no return
    const Vec2 w = s.a_m - origin_m;
    const double t = cross(w, e) / denom;
    const double u = cross(w, d) / denom;
    if (t >= 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  return best <= max_range_m ? best : 0.0;
}

double distance_to_walls(const WallMap& map, const Vec2& p_m) {
  double best = std::numeric_limits<double>::infinity();
  for (const WallSegment& s : map.segments) best = std::min(best, point_segment_distance(p_m, s));
  return best;
}

DistanceGrid::DistanceGrid(const WallMap& map, double resolution_m, double margin_m)
    : origin_m_(map.bounds.min_m - Vec2(margin_m, margin_m)), resolution_m_(resolution_m) {
  assert(resolution_m > 0.0);
  const Vec2 size = map.bounds.max_m - map.bounds.min_m + Vec2(2.0 * margin_m, 2.0 * margin_m);
  cols_ = static_cast<int>(std::ceil(size.x() / resolution_m));
  rows_ = static_cast<int>(std::ceil(size.y() / resolution_m));
  dist_m_.resize(static_cast<size_t>(cols_) * static_cast<size_t>(rows_));
  for (int r = 0; r < rows_; ++r) {
    for (int c = 0; c < cols_; ++c) {
      const Vec2 p = origin_m_ + resolution_m * Vec2(c + 0.5, r + 0.5);
      dist_m_[static_cast<size_t>(r) * static_cast<size_t>(cols_) + static_cast<size_t>(c)] =
          static_cast<float>(distance_to_walls(map, p));
    }
  }
}

double DistanceGrid::at(const Vec2& p_m) const {
  const Vec2 q = (p_m - origin_m_) / resolution_m_;
  if (!(q.x() >= 0.0 && q.y() >= 0.0)) return kOutsideM;
  const auto c = static_cast<long>(q.x()), r = static_cast<long>(q.y());
  if (c >= cols_ || r >= rows_) return kOutsideM;
  return dist_m_[static_cast<size_t>(r) * static_cast<size_t>(cols_) + static_cast<size_t>(c)];
}

}  // namespace kickscope::vision
