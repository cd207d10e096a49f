// Obstacle avoidance by circles propagated left and right (see avoid.h).
#include "kickscope/firmware/rcj/avoid.h"

#include <cmath>

#include "kickscope/firmware/skills.h"

namespace kickscope::firmware::rcj {

namespace {

bool circle_free(const Vec2f& centre, std::span<const Vec2f> obstacles, const AvoidConfig& config,
                 const FieldModel* field) {
  if (field != nullptr && !inside_field(*field, centre, config.wall_margin_m)) return false;
  const float c2 = config.clearance_m * config.clearance_m;
  for (const Vec2f& o : obstacles) {
    if ((o - centre).squaredNorm() < c2) return false;
  }
  return true;
}

}  // namespace

CircleTrajectory propagate_circles(const Vec2f& start_m, const Vec2f& target_m, std::span<const Vec2f> obstacles,
                                   AvoidSide side, const AvoidConfig& config, const FieldModel* field) {
  CircleTrajectory t;
  const float turn_sign = side == AvoidSide::kRight ? -1.0f : 1.0f;  // right: clockwise
  const int max_circles = config.max_circles < kMaxCircles ? config.max_circles : kMaxCircles;
  Vec2f current = start_m;
  while (t.count < max_circles) {
    const Vec2f to_target = target_m - current;
    if (to_target.norm() <= config.step_m) {
      t.centre[static_cast<size_t>(t.count++)] = target_m;
      t.reached = true;
      break;
    }
    const float base = std::atan2(to_target.y(), to_target.x());
    // The new centre walks around the previous ("green") circle from the target direction until free.
    bool found = false;
    Vec2f next = current;
    for (int k = 0; static_cast<float>(k) * config.angle_step_rad <= config.max_turn_rad; ++k) {
      const float a = base + turn_sign * config.angle_step_rad * static_cast<float>(k);
      next = current + config.step_m * Vec2f(std::cos(a), std::sin(a));
      if (circle_free(next, obstacles, config, field)) {
        found = true;
        break;
      }
    }
    if (!found) {
      t.blocked = true;
      break;
    }
    t.centre[static_cast<size_t>(t.count++)] = next;
    current = next;
  }
  return t;
}

AvoidResult avoid_obstacles_circles(const Vec2f& start_m, const Vec2f& target_m, std::span<const Vec2f> obstacles,
                                    const AvoidConfig& config, const FieldModel* field, AvoidSide previous) {
  AvoidResult result;
  if (lane_clearance(start_m, target_m, obstacles) >= config.clearance_m) {
    result.side = AvoidSide::kStraight;
    result.next_m = target_m;
    return result;
  }
  const CircleTrajectory left = propagate_circles(start_m, target_m, obstacles, AvoidSide::kLeft, config, field);
  const CircleTrajectory right = propagate_circles(start_m, target_m, obstacles, AvoidSide::kRight, config, field);
  auto end_distance = [&](const CircleTrajectory& t) {
    const Vec2f end = t.count > 0 ? t.centre[static_cast<size_t>(t.count - 1)] : start_m;
    return (end - target_m).norm();
  };
  const float dl = end_distance(left);
  const float dr = end_distance(right);
  bool take_left = dl < dr;
  if (std::abs(dl - dr) < 1e-3f) take_left = left.count <= right.count;
  if (previous == AvoidSide::kLeft && dr > dl - config.switch_margin_m) take_left = true;
  if (previous == AvoidSide::kRight && dl > dr - config.switch_margin_m) take_left = false;
  result.side = take_left ? AvoidSide::kLeft : AvoidSide::kRight;
  result.trajectory = take_left ? left : right;
  result.next_m = result.trajectory.count > 0 ? result.trajectory.centre[0] : start_m;
  return result;
}

bool point_clear(const Vec2f& p_m, std::span<const Vec2f> obstacles, float clearance_m) {
  const float c2 = clearance_m * clearance_m;
  for (const Vec2f& o : obstacles) {
    if ((o - p_m).squaredNorm() < c2) return false;
  }
  return true;
}

}  // namespace kickscope::firmware::rcj
