// Waypoint stack and the path to the ball around a circle (see waypoints.h).
#include "kickscope/firmware/rcj/waypoints.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware::rcj {

bool WaypointStack::push(const Vec2f& p_m) {
  if (size_ >= kMaxWaypoints) return false;
  points_[static_cast<size_t>(size_)] = p_m;
  ++size_;
  return true;
}

bool WaypointStack::advance(const Vec2f& pos_m) {
  while (size_ > 0 && (top() - pos_m).norm() <= tolerance_m_) pop();
  return size_ > 0;
}

float WaypointStack::direction_from(const Vec2f& pos_m) const {
  const Vec2f d = top() - pos_m;
  return std::atan2(d.y(), d.x());
}

namespace {

/// Angle in [0, 2 pi).
float wrap_positive(float a) {
  const float two_pi = 2.0f * control::kPiF;
  float r = std::fmod(a, two_pi);
  if (r < 0.0f) r += two_pi;
  return r;
}

Vec2f on_circle(const Vec2f& centre, float radius, float angle) {
  return centre + radius * Vec2f(std::cos(angle), std::sin(angle));
}

}  // namespace

int plan_ball_path(const Vec2f& robot_m, const Vec2f& ball_m, const Vec2f& goal_m, const BallPathConfig& config,
                   WaypointStack* path) {
  path->clear();
  Vec2f u = goal_m - ball_m;
  u = u.norm() > 1e-6f ? Vec2f(u / u.norm()) : Vec2f(1.0f, 0.0f);
  const float r = config.circle_radius_m;
  const Vec2f behind = ball_m - r * u;
  const float theta_b = std::atan2(-u.y(), -u.x());
  const Vec2f rel = robot_m - ball_m;
  const float d = rel.norm();
  const float theta_r = std::atan2(rel.y(), rel.x());

  // Where the arc starts and which way it runs (+1 CCW, -1 CW), and how long it is.
  float arc_start = theta_r;
  float arc_len = 0.0f;
  float arc_dir = 1.0f;
  bool straight_to_behind = false;
  if (d > r) {
    const float gamma = std::acos(r / d);
    if (std::abs(control::wrap_angle_f(theta_r - theta_b)) <= gamma) {
      straight_to_behind = true;  // the point behind the ball is in sight: no arc needed
    } else {
      const float ccw = wrap_positive(theta_b - (theta_r + gamma));
      const float cw = wrap_positive((theta_r - gamma) - theta_b);
      arc_dir = ccw <= cw ? 1.0f : -1.0f;
      arc_start = theta_r + arc_dir * gamma;
      arc_len = ccw <= cw ? ccw : cw;
    }
  } else {
    const float ccw = wrap_positive(theta_b - theta_r);
    arc_dir = ccw <= control::kPiF ? 1.0f : -1.0f;
    arc_len = ccw <= control::kPiF ? ccw : 2.0f * control::kPiF - ccw;
  }

  const float max_x = config.half_length_m - config.wall_margin_m;
  const float max_y = config.half_width_m - config.wall_margin_m;
  auto push = [&](const Vec2f& p) {
    return path->push(Vec2f(std::clamp(p.x(), -max_x, max_x), std::clamp(p.y(), -max_y, max_y)));
  };
  bool ok = push(ball_m + config.push_through_m * u);
  ok = ok && push(behind);
  Vec2f line_end = behind;
  if (!straight_to_behind) {
    // Arc points between the start and the point behind the ball, pushed from the far end back.
    const int arc_points = static_cast<int>(arc_len / config.arc_step_rad);
    for (int k = arc_points; k >= 1 && ok; --k) {
      const float a = arc_start + arc_dir * config.arc_step_rad * static_cast<float>(k);
      if (std::abs(a - (arc_start + arc_dir * arc_len)) < 0.5f * config.arc_step_rad) continue;
      ok = push(on_circle(ball_m, r, a));
    }
    line_end = on_circle(ball_m, r, arc_start);
    ok = ok && push(line_end);
  }
  // Straight part from the robot to the tangent point (or to the point behind the ball).
  const Vec2f leg = line_end - robot_m;
  const float leg_len = leg.norm();
  if (d > r && leg_len > config.line_spacing_m) {
    const Vec2f dir = leg / leg_len;
    const int n = static_cast<int>(leg_len / config.line_spacing_m);
    for (int k = n; k >= 1 && ok; --k) {
      const float s = config.line_spacing_m * static_cast<float>(k);
      if (leg_len - s < 0.5f * config.line_spacing_m) continue;
      ok = push(robot_m + s * dir);
    }
  }
  if (!ok) {
    path->clear();
    return 0;
  }
  return path->size();
}

}  // namespace kickscope::firmware::rcj
