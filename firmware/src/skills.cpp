// Team AI building blocks (see skills.h).
#include "kickscope/firmware/skills.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kickscope::firmware {

namespace {

float cross(const Vec2f& a, const Vec2f& b) {
  return a.x() * b.y() - a.y() * b.x();
}

/// A ball rolling straight and slowing at a constant rate, with what does not depend on the time computed once.
struct BallPath {
  Vec2f pos_m;
  Vec2f dir;
  float speed_mps;
  float decel_mps2;
  float t_stop_s;
  /// `v_mps` is |ball_vel_mps| > 0, `ball_decel_mps2` >= 0.
  BallPath(const Vec2f& ball_pos_m, const Vec2f& ball_vel_mps, float v_mps, float ball_decel_mps2)
      : pos_m(ball_pos_m),
        dir(ball_vel_mps / v_mps),
        speed_mps(v_mps),
        decel_mps2(ball_decel_mps2),
        t_stop_s(ball_decel_mps2 > 0.0f ? v_mps / ball_decel_mps2 : std::numeric_limits<float>::infinity()) {}
  Vec2f at(float t_s) const {
    if (t_s <= 0.0f) return pos_m;
    const float t = std::min(t_s, t_stop_s);
    return pos_m + dir * (speed_mps * t - 0.5f * decel_mps2 * t * t);
  }
};

/// The segment from a to b with what every distance to it needs computed once (the same operations as
/// distance_to_segment, so the same bits).
struct Segment {
  Vec2f a;
  Vec2f ab;
  float len2;
  Segment(const Vec2f& from, const Vec2f& to) : a(from), ab(to - from), len2(ab.squaredNorm()) {}
  /// Squared distance of p; its square root is distance_to_segment's result (norm() is sqrt(squaredNorm())).
  float squared_distance(const Vec2f& p) const {
    if (len2 <= 0.0f) return (p - a).squaredNorm();
    const float t = std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f);
    return (p - (a + t * ab)).squaredNorm();
  }
};

}  // namespace

float distance_to_segment(const Vec2f& p, const Vec2f& a, const Vec2f& b) {
  return std::sqrt(Segment(a, b).squared_distance(p));
}

float lane_clearance(const Vec2f& from, const Vec2f& to, std::span<const Vec2f> obstacles) {
  // The square root of the smallest squared distance: sqrt is correctly rounded, hence monotonic, so this is
  // the smallest of the distances.
  const Segment lane(from, to);
  float best = std::numeric_limits<float>::infinity();
  for (const Vec2f& o : obstacles) best = std::min(best, lane.squared_distance(o));
  return std::sqrt(best);
}

Vec2f avoid_obstacles(const Vec2f& from, const Vec2f& to, std::span<const Vec2f> obstacles, float clearance_m) {
  const Vec2f path = to - from;
  const float len = path.norm();
  if (len <= 1e-4f) return to;
  const Vec2f dir = path / len;
  const Segment lane(from, to);
  // First obstacle along the path that comes too close, ignoring ones at the start or at the goal itself.
  int blocking = -1;
  float blocking_s = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const Vec2f& o = obstacles[i];
    const float s = (o - from).dot(dir);
    if (s <= 0.0f || s >= len + clearance_m) continue;
    if ((o - to).norm() < clearance_m) continue;
    if (std::sqrt(lane.squared_distance(o)) >= clearance_m) continue;
    if (s < blocking_s) {
      blocking_s = s;
      blocking = static_cast<int>(i);
    }
  }
  if (blocking < 0) return to;
  const Vec2f o = obstacles[static_cast<size_t>(blocking)];
  const Vec2f normal(-dir.y(), dir.x());
  // Pass on the side the obstacle is not on (smaller deviation); try the other side when that one is blocked.
  const float side = cross(dir, o - from) > 0.0f ? -1.0f : 1.0f;
  const float offset = 1.3f * clearance_m;
  const Vec2f first = o + side * offset * normal;
  const Vec2f second = o - side * offset * normal;
  if (lane_clearance(from, first, obstacles) >= 0.8f * clearance_m) return first;
  if (lane_clearance(from, second, obstacles) >= 0.8f * clearance_m) return second;
  return first;
}

Vec2f velocity_to(const Vec2f& pos_m, const Vec2f& target_m, const control::ProfileLimits& limits, float tol_m,
                  float gain_per_s) {
  const Vec2f d = target_m - pos_m;
  const float dist = d.norm();
  if (dist <= tol_m) return Vec2f::Zero();
  const float speed = std::min({limits.max_vel_mps, std::sqrt(2.0f * limits.max_acc_mps2 * dist), gain_per_s * dist});
  return d * (speed / dist);
}

float omega_to(float heading_rad, float target_rad, float gain_per_s, float max_omega_radps) {
  const float e = control::wrap_angle_f(target_rad - heading_rad);
  return std::clamp(gain_per_s * e, -max_omega_radps, max_omega_radps);
}

Vec2f ball_position_after(const Vec2f& ball_pos_m, const Vec2f& ball_vel_mps, float ball_decel_mps2, float t_s) {
  ball_decel_mps2 = std::abs(ball_decel_mps2);  // either sign convention means slowing down
  const float v = ball_vel_mps.norm();
  if (v <= 1e-4f || t_s <= 0.0f) return ball_pos_m;
  return BallPath(ball_pos_m, ball_vel_mps, v, ball_decel_mps2).at(t_s);
}

Vec2f intercept_point(const Vec2f& robot_pos_m, float robot_speed_mps, const Vec2f& ball_pos_m,
                      const Vec2f& ball_vel_mps, float ball_decel_mps2) {
  ball_decel_mps2 = std::abs(ball_decel_mps2);
  const float v = ball_vel_mps.norm();
  if (v < 0.1f || robot_speed_mps <= 0.0f) return ball_pos_m;
  const float t_stop = ball_decel_mps2 > 0.0f ? v / ball_decel_mps2 : 5.0f;
  constexpr int kSteps = 60;
  const float horizon_s = std::min(t_stop, 5.0f);
  const BallPath path(ball_pos_m, ball_vel_mps, v, ball_decel_mps2);
  float fails_before_s = -std::numeric_limits<float>::infinity();  // steps before it fail the test for certain
  for (int i = 0; i <= kSteps; ++i) {
    const float t = horizon_s * static_cast<float>(i) / static_cast<float>(kSteps);
    if (t < fails_before_s) continue;
    const Vec2f p = path.at(t);
    const float d = (p - robot_pos_m).norm();
    if (d / robot_speed_mps <= t) return p;
    // The ball moves at most v_ball per second along its path, so at a later t' its distance is at least
    // d - v_ball (t' - t), which stays above the robot's reach v t' (by 1 mm and 0.1 %, far above the float
    // roundings of about 1e-5 m in positions within a few tens of metres) for t' < (d - 1 mm + v_ball t) /
    // (v_ball + 1.001 v): those steps are skipped, with the same result.
    fails_before_s = (d - 1e-3f + path.speed_mps * t) / (path.speed_mps + 1.001f * robot_speed_mps);
  }
  return path.at(horizon_s);
}

ShotChoice choose_shot(const Vec2f& ball_m, const Vec2f& goal_center_m, float goal_width_m,
                       std::span<const Vec2f> blockers, float clearance_m) {
  constexpr int kSamples = 21;
  // Samples across the mouth, inset so that a ball aimed at the outermost one still goes in.
  const float inset = std::min(0.1f * goal_width_m, 0.08f);
  const float usable = goal_width_m - 2.0f * inset;
  std::array<bool, kSamples> free{};
  std::array<float, kSamples> clear{};
  for (int i = 0; i < kSamples; ++i) {
    const float y = goal_center_m.y() - 0.5f * usable + usable * static_cast<float>(i) / (kSamples - 1);
    const Vec2f p(goal_center_m.x(), y);
    clear[i] = lane_clearance(ball_m, p, blockers);
    free[i] = clear[i] >= clearance_m;
  }
  int best_start = -1, best_len = 0;
  for (int i = 0; i < kSamples;) {
    if (!free[i]) {
      ++i;
      continue;
    }
    int j = i;
    while (j < kSamples && free[j]) ++j;
    if (j - i > best_len) {
      best_len = j - i;
      best_start = i;
    }
    i = j;
  }
  const float step = usable / (kSamples - 1);
  ShotChoice c;
  if (best_len > 0) {
    const float mid = static_cast<float>(best_start) + 0.5f * static_cast<float>(best_len - 1);
    c.target_m = {goal_center_m.x(), goal_center_m.y() - 0.5f * usable + step * mid};
    c.open_width_m = step * static_cast<float>(best_len);
  } else {
    int best = 0;
    for (int i = 1; i < kSamples; ++i)
      if (clear[i] > clear[best]) best = i;
    c.target_m = {goal_center_m.x(), goal_center_m.y() - 0.5f * usable + step * static_cast<float>(best)};
    c.open_width_m = 0.0f;
  }
  return c;
}

Vec2f keeper_position(const Vec2f& ball_m, const Vec2f& goal_center_m, float goal_width_m, int goal_side,
                      float depth_m) {
  const float half = 0.5f * goal_width_m;
  const float line_x = goal_center_m.x() - static_cast<float>(goal_side) * depth_m;
  const Vec2f post_a(goal_center_m.x(), goal_center_m.y() + half);
  const Vec2f post_b(goal_center_m.x(), goal_center_m.y() - half);
  const float y_max = half - 0.05f;
  const float ahead = (line_x - ball_m.x()) * static_cast<float>(goal_side);  // > 0: ball in front of the line
  if (ahead <= 0.02f) {
    return {line_x, std::clamp(ball_m.y(), goal_center_m.y() - y_max, goal_center_m.y() + y_max)};
  }
  const Vec2f da = (post_a - ball_m).normalized();
  const Vec2f db = (post_b - ball_m).normalized();
  Vec2f bis = da + db;
  if (bis.norm() < 1e-5f) bis = goal_center_m - ball_m;
  // Intersect ball + s * bis with x = line_x.
  const float s = (line_x - ball_m.x()) / (std::abs(bis.x()) < 1e-6f ? 1e-6f : bis.x());
  const float y = ball_m.y() + s * bis.y();
  return {line_x, std::clamp(y, goal_center_m.y() - y_max, goal_center_m.y() + y_max)};
}

float pass_speed_mps(float distance_m) {
  return std::clamp(2.0f + 0.4f * distance_m, 2.0f, 4.0f);
}

bool ball_at_dribbler(const Vec2f& robot_pos_m, float orientation_rad, const Vec2f& ball_m, float front_m,
                      float reach_m, float lateral_m) {
  const Vec2f local = control::global_to_local(ball_m - robot_pos_m, orientation_rad);
  return std::abs(local.x() - front_m) <= reach_m && std::abs(local.y()) <= lateral_m;
}

bool facing(const Vec2f& robot_pos_m, float orientation_rad, const Vec2f& target_m, float tol_rad) {
  const Vec2f d = target_m - robot_pos_m;
  if (d.norm() < 1e-4f) return true;
  return std::abs(control::wrap_angle_f(std::atan2(d.y(), d.x()) - orientation_rad)) <= tol_rad;
}

Vec2f clamp_to_field(const Vec2f& p, float half_length_m, float half_width_m, float margin_m) {
  return {std::clamp(p.x(), -(half_length_m - margin_m), half_length_m - margin_m),
          std::clamp(p.y(), -(half_width_m - margin_m), half_width_m - margin_m)};
}

}  // namespace kickscope::firmware
