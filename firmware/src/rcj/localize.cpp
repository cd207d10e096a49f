// Sonar localisation by consensus voting (see localize.h).
#include "kickscope/firmware/rcj/localize.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware::rcj {

int consensus_filter(std::span<const float> values, float tolerance, int min_support, std::span<bool> keep) {
  int kept = 0;
  for (size_t j = 0; j < values.size(); ++j) {
    int support = 0;
    for (size_t k = 0; k < values.size(); ++k) {
      if (k != j && std::abs(values[j] - values[k]) < tolerance) ++support;
    }
    keep[j] = support >= min_support;
    if (keep[j]) ++kept;
  }
  return kept;
}

namespace {

void add(AxisCandidates* c, float value, int sonar) {
  if (c->count >= kSonarCount) return;
  c->value_m[static_cast<size_t>(c->count)] = value;
  c->sonar[static_cast<size_t>(c->count)] = static_cast<int8_t>(sonar);
  ++c->count;
}

/// Posts this close to the cone (sideways, metres) count as inside: the prior position may be a few cm off.
constexpr float kPostMarginM = 0.03f;

/// True when a goal post (the front faces of the goal's side walls stick out into the field) lies in or near
/// the cone and about as near as `range_m`: its echo, not the wall's, may be the reading.
bool post_in_cone(const FieldModel& f, const Vec2f& sensor, float axis_rad, float half_cone_rad, float range_m) {
  for (const Vec2f& p : goal_posts(f)) {
    const Vec2f v = p - sensor;
    const float off = std::abs(control::wrap_angle_f(std::atan2(v.y(), v.x()) - axis_rad));
    const float outside = v.norm() * std::sin(std::max(0.0f, off - half_cone_rad));
    if (off < 1.5f && outside < kPostMarginM && v.norm() < range_m + kPostMarginM) return true;
  }
  return false;
}

/// Rays per cone when looking for the nearest known surface (about 1 degree apart for 15 degrees).
constexpr int kConeRays = 16;

}  // namespace

void sonar_candidates(const FieldModel& field, const RobotGeometry& geometry, const LocalizerConfig& config,
                      std::span<const float, kSonarCount> range_m, float heading_rad, const Vec2f& prior_m,
                      AxisCandidates* xs, AxisCandidates* ys) {
  xs->count = 0;
  ys->count = 0;
  const float half_cone = 0.5f * geometry.sonar_cone_rad;
  const float m = geometry.sonar_mount_radius_m;
  for (int i = 0; i < kSonarCount; ++i) {
    const float r = range_m[static_cast<size_t>(i)];
    if (!(r >= config.min_range_m) || r > kSonarMaxRangeM) continue;
    const float alpha = heading_rad + kSonarSpacingRad * static_cast<float>(i);
    const float ca = std::cos(alpha);
    const float sa = std::sin(alpha);
    const Vec2f sensor = prior_m + m * Vec2f(ca, sa);
    // The nearest known surface in the cone at the prior position, and the direction it lies in.
    WallHit nearest;
    float nearest_rad = alpha;
    for (int k = 0; k < kConeRays; ++k) {
      const float a = alpha - half_cone + 2.0f * half_cone * static_cast<float>(k) / static_cast<float>(kConeRays - 1);
      const WallHit h = cast_ray(field, sensor, a);
      if (h.kind != WallKind::kNone && (nearest.kind == WallKind::kNone || h.distance_m < nearest.distance_m)) {
        nearest = h;
        nearest_rad = a;
      }
    }
    if (nearest.kind == WallKind::kNone || nearest.kind == WallKind::kGoalSide) continue;
    if (post_in_cone(field, sensor, alpha, half_cone, nearest.distance_m)) continue;
    const bool x_axis = nearest.kind == WallKind::kEndWall || nearest.kind == WallKind::kGoalBack;
    const float along = x_axis ? ca : sa;  // cosine of the angle between the sonar's axis and the wall normal
    if (std::acos(std::min(1.0f, std::abs(along))) > config.max_off_axis_rad) continue;
    // The echo came along nearest_rad: the sensor-to-wall distance is the range projected on the normal.
    const float c = x_axis ? std::cos(nearest_rad) : std::sin(nearest_rad);
    const float d = r * std::abs(c);
    const float value = nearest.wall_coord_m - (c >= 0.0f ? d : -d) - m * along;
    add(x_axis ? xs : ys, value, i);
  }
}

bool AxisTracker::update(const AxisCandidates& candidates, float dt_s, bool can_move) {
  accepted_ = 0;
  const int n = candidates.count;
  float sum = 0.0f;
  if (n >= 2) {
    std::array<bool, kSonarCount> keep{};
    const int support = std::max(1, std::min(config_.min_support, n - 1));
    const auto values = std::span<const float>(candidates.value_m.data(), static_cast<size_t>(n));
    consensus_filter(values, config_.vote_tolerance_m, support, keep);
    for (size_t j = 0; j < values.size(); ++j) {
      if (keep[j] && std::abs(values[j] - value_m_) <= gate_m_) {
        sum += values[j];
        ++accepted_;
      }
    }
  } else if (n == 1 &&
             std::abs(candidates.value_m[0] - value_m_) <
                 std::min(2.0f * config_.vote_tolerance_m, config_.vote_tolerance_m + (gate_m_ - config_.gate_m))) {
    // A lone candidate has no other sonar to agree with; the last estimate is its second voter, with a
    // tolerance that grows like the gate while nothing is accepted.
    sum = candidates.value_m[0];
    accepted_ = 1;
  }
  if (accepted_ > 0) {
    value_m_ = sum / static_cast<float>(accepted_);
    gate_m_ = config_.gate_m;
    return true;
  }
  if (dt_s > 0.0f && can_move) gate_m_ = std::min(config_.gate_max_m, gate_m_ + config_.gate_growth_mps * dt_s);
  return false;
}

void SonarLocalizer::clamp_to_field(float radius_m) {
  const float wy = field_.half_width_m - radius_m;
  y_.clamp(-wy, wy);
  const bool in_mouth = std::abs(y_.value()) < field_.goal_half_width_m - radius_m;
  const float wx = (in_mouth ? field_.goal_back_x_m : field_.half_length_m) - radius_m;
  x_.clamp(-wx, wx);
}

int SonarLocalizer::update(std::span<const float, kSonarCount> range_m, float heading_rad, float dt_s, bool can_move) {
  sonar_candidates(field_, geometry_, config_, range_m, heading_rad, position(), &xs_, &ys_);
  const bool fx = x_.update(xs_, dt_s, can_move);
  const bool fy = y_.update(ys_, dt_s, can_move);
  return (fx ? 1 : 0) + (fy ? 1 : 0);
}

}  // namespace kickscope::firmware::rcj
