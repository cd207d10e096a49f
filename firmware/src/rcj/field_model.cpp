// Known walls of the RoboCupJunior field: ray casting and distances (see field_model.h).
#include "kickscope/firmware/rcj/field_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace kickscope::firmware::rcj {

namespace {

/// An axis-parallel wall segment: x = c for y in [lo, hi] (vertical) or y = c for x in [lo, hi].
struct Segment {
  bool vertical;
  float c;
  float lo;
  float hi;
  WallKind kind;
};

constexpr size_t kSegments = 14;

std::array<Segment, kSegments> segments(const FieldModel& f) {
  return {{
      {true, f.half_length_m, -f.half_width_m, f.half_width_m, WallKind::kEndWall},
      {true, -f.half_length_m, -f.half_width_m, f.half_width_m, WallKind::kEndWall},
      {false, f.half_width_m, -f.half_length_m, f.half_length_m, WallKind::kSideWall},
      {false, -f.half_width_m, -f.half_length_m, f.half_length_m, WallKind::kSideWall},
      {true, f.goal_back_x_m, -f.goal_half_width_m, f.goal_half_width_m, WallKind::kGoalBack},
      {true, -f.goal_back_x_m, -f.goal_half_width_m, f.goal_half_width_m, WallKind::kGoalBack},
      {false, f.goal_half_width_m, f.goal_line_x_m, f.goal_back_x_m, WallKind::kGoalSide},
      {false, -f.goal_half_width_m, f.goal_line_x_m, f.goal_back_x_m, WallKind::kGoalSide},
      {false, f.goal_half_width_m, -f.goal_back_x_m, -f.goal_line_x_m, WallKind::kGoalSide},
      {false, -f.goal_half_width_m, -f.goal_back_x_m, -f.goal_line_x_m, WallKind::kGoalSide},
      // Outer faces of the goal side walls (seen from the outer area beside a goal).
      {false, f.goal_half_width_m + f.goal_wall_thickness_m, f.goal_line_x_m, f.half_length_m, WallKind::kGoalSide},
      {false, -f.goal_half_width_m - f.goal_wall_thickness_m, f.goal_line_x_m, f.half_length_m, WallKind::kGoalSide},
      {false, f.goal_half_width_m + f.goal_wall_thickness_m, -f.half_length_m, -f.goal_line_x_m, WallKind::kGoalSide},
      {false, -f.goal_half_width_m - f.goal_wall_thickness_m, -f.half_length_m, -f.goal_line_x_m, WallKind::kGoalSide},
  }};
}

}  // namespace

std::array<Vec2f, 8> goal_posts(const FieldModel& f) {
  const float x = f.goal_line_x_m;
  const float y0 = f.goal_half_width_m;
  const float y1 = f.goal_half_width_m + f.goal_wall_thickness_m;
  return {Vec2f(x, y0),  Vec2f(x, y1),  Vec2f(x, -y0),  Vec2f(x, -y1),
          Vec2f(-x, y0), Vec2f(-x, y1), Vec2f(-x, -y0), Vec2f(-x, -y1)};
}

WallHit cast_ray(const FieldModel& field, const Vec2f& origin_m, float angle_rad) {
  const float dx = std::cos(angle_rad);
  const float dy = std::sin(angle_rad);
  WallHit best;
  float best_t = std::numeric_limits<float>::infinity();
  for (const Segment& s : segments(field)) {
    const float d_along = s.vertical ? dx : dy;
    if (std::abs(d_along) < 1e-6f) continue;
    const float o_along = s.vertical ? origin_m.x() : origin_m.y();
    const float t = (s.c - o_along) / d_along;
    if (t <= 1e-5f || t >= best_t) continue;
    const float across = s.vertical ? origin_m.y() + t * dy : origin_m.x() + t * dx;
    if (across < s.lo || across > s.hi) continue;
    best_t = t;
    best = {s.kind, t, s.c};
  }
  return best;
}

float expected_cone_range(const FieldModel& field, const Vec2f& sensor_m, float axis_rad, float cone_rad) {
  const int rays = std::max(2, static_cast<int>(std::ceil(cone_rad / 0.0174533f)) + 1);
  float best = std::numeric_limits<float>::infinity();
  for (int k = 0; k < rays; ++k) {
    const float a = axis_rad - 0.5f * cone_rad + cone_rad * static_cast<float>(k) / static_cast<float>(rays - 1);
    const WallHit h = cast_ray(field, sensor_m, a);
    if (h.kind != WallKind::kNone) best = std::min(best, h.distance_m);
  }
  for (const Vec2f& p : goal_posts(field)) {
    const Vec2f v = p - sensor_m;
    const float off = std::atan2(v.y(), v.x()) - axis_rad;
    if (std::abs(std::remainder(off, 2.0f * control::kPiF)) <= 0.5f * cone_rad) best = std::min(best, v.norm());
  }
  return best;
}

float distance_to_walls(const FieldModel& field, const Vec2f& p_m) {
  float best = std::numeric_limits<float>::infinity();
  for (const Segment& s : segments(field)) {
    const float along = s.vertical ? p_m.x() : p_m.y();
    const float across = s.vertical ? p_m.y() : p_m.x();
    const float da = along - s.c;
    const float dc = across < s.lo ? s.lo - across : (across > s.hi ? across - s.hi : 0.0f);
    best = std::min(best, std::sqrt(da * da + dc * dc));
  }
  return best;
}

bool inside_field(const FieldModel& field, const Vec2f& p_m, float margin_m) {
  const float ax = std::abs(p_m.x());
  const float ay = std::abs(p_m.y());
  if (ax > field.half_length_m - margin_m || ay > field.half_width_m - margin_m) return false;
  // The goal box (mouth to back wall) and the space behind it are no place for the robot.
  return !(ay < field.goal_half_width_m + margin_m && ax > field.goal_line_x_m - margin_m);
}

}  // namespace kickscope::firmware::rcj
