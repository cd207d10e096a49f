// Line escape, kick decision (see line_kick.h).
#include "kickscope/firmware/rcj/line_kick.h"

#include <cmath>

namespace kickscope::firmware::rcj {

bool LineGuard::update(const std::array<bool, kLineSensorCount>& line, float dt_s) {
  Vec2f sum(0.0f, 0.0f);
  int seen = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    if (!line[i]) continue;
    sum += Vec2f(std::cos(kLineSensorAngleRad[i]), std::sin(kLineSensorAngleRad[i]));
    ++seen;
  }
  if (seen > 0) {
    // Left and right together cancel: then the line runs under the robot's middle and backing off is safest.
    escape_rad_ = sum.norm() > 1e-3f ? std::atan2(-sum.y(), -sum.x()) : control::kPiF;
    remaining_s_ = config_.hold_s;
  } else if (remaining_s_ > 0.0f) {
    remaining_s_ -= dt_s;
  }
  return active();
}

bool LineGuard::update_towards(bool seen, float escape_body_rad, float dt_s) {
  if (seen) {
    escape_rad_ = escape_body_rad;
    remaining_s_ = config_.hold_s;
  } else if (remaining_s_ > 0.0f) {
    remaining_s_ -= dt_s;
  }
  return active();
}

bool outer_line_escape(const Vec2f& pos_m, float half_length_line_m, float half_width_line_m, float near_m,
                       float* escape_field_rad) {
  Vec2f away(0.0f, 0.0f);
  if (std::abs(pos_m.x()) > half_length_line_m - near_m) away.x() = pos_m.x() > 0.0f ? -1.0f : 1.0f;
  if (std::abs(pos_m.y()) > half_width_line_m - near_m) away.y() = pos_m.y() > 0.0f ? -1.0f : 1.0f;
  if (away.x() == 0.0f && away.y() == 0.0f) return false;
  *escape_field_rad = std::atan2(away.y(), away.x());
  return true;
}

bool should_kick(bool ball_in_mouth, const Vec2f& pos_m, float heading_rad, int attack_sign, float goal_line_x_m,
                 float goal_half_width_m, const KickConfig& config) {
  if (!ball_in_mouth) return false;
  const float goal_x = static_cast<float>(attack_sign) * goal_line_x_m;
  const float dx = std::cos(heading_rad);
  const float dy = std::sin(heading_rad);
  if (!(std::abs(dx) > 1e-3f)) return false;
  const float t = (goal_x - pos_m.x()) / dx;  // along the heading ray to the goal line
  if (!(t > 0.0f) || t > config.max_distance_m) return false;
  return std::abs(pos_m.y() + t * dy) < goal_half_width_m - config.post_margin_m;
}

}  // namespace kickscope::firmware::rcj
