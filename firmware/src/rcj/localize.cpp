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

bool same_surface(const WallHit& a, const WallHit& b) {
  return a.kind == b.kind && a.wall_coord_m == b.wall_coord_m;
}

/// Posts this close to the cone (sideways, metres) count as inside: the prior position may be a few cm off.
constexpr float kPostMarginM = 0.04f;

/// True when a goal post (the mouth's corners stick out into the field) lies in the cone nearer than
/// `range_m`: its echo, not the wall's, may be the reading.
bool post_in_cone(const FieldModel& f, const Vec2f& sensor, float axis_rad, float half_cone_rad, float range_m) {
  const std::array<Vec2f, 4> posts{
      Vec2f(f.goal_line_x_m, f.goal_half_width_m), Vec2f(f.goal_line_x_m, -f.goal_half_width_m),
      Vec2f(-f.goal_line_x_m, f.goal_half_width_m), Vec2f(-f.goal_line_x_m, -f.goal_half_width_m)};
  for (const Vec2f& p : posts) {
    const Vec2f v = p - sensor;
    const float off = std::abs(control::wrap_angle_f(std::atan2(v.y(), v.x()) - axis_rad));
    const float outside = v.norm() * std::sin(std::max(0.0f, off - half_cone_rad));
    if (off < 1.5f && outside < kPostMarginM && v.norm() < range_m + 0.05f) return true;
  }
  return false;
}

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
    const WallHit centre = cast_ray(field, sensor, alpha);
    if (centre.kind == WallKind::kNone || centre.kind == WallKind::kGoalSide) continue;
    if (!same_surface(centre, cast_ray(field, sensor, alpha - half_cone)) ||
        !same_surface(centre, cast_ray(field, sensor, alpha + half_cone))) {
      continue;  // the cone straddles two surfaces: which one echoed is unknown
    }
    if (post_in_cone(field, sensor, alpha, half_cone, centre.distance_m)) continue;
    const bool x_axis = centre.kind == WallKind::kEndWall || centre.kind == WallKind::kGoalBack;
    const float along = x_axis ? ca : sa;  // cosine of the angle between the ray and the axis
    const float beta = std::acos(std::min(1.0f, std::abs(along)));
    if (beta > config.max_off_axis_rad) continue;
    const float d = r * std::cos(std::max(0.0f, beta - half_cone));
    const float value = centre.wall_coord_m - (along >= 0.0f ? d : -d) - m * along;
    add(x_axis ? xs : ys, value, i);
  }
}

bool AxisTracker::update(const AxisCandidates& candidates, float dt_s) {
  accepted_ = 0;
  const int n = candidates.count;
  if (n >= 2) {
    std::array<bool, kSonarCount> keep{};
    const int support = std::max(1, std::min(config_.min_support, n - 1));
    const auto values = std::span<const float>(candidates.value_m.data(), static_cast<size_t>(n));
    consensus_filter(values, config_.vote_tolerance_m, support, keep);
    float sum = 0.0f;
    for (size_t j = 0; j < values.size(); ++j) {
      if (keep[j] && std::abs(values[j] - value_m_) <= gate_m_) {
        sum += values[j];
        ++accepted_;
      }
    }
    if (accepted_ > 0) {
      value_m_ = sum / static_cast<float>(accepted_);
      gate_m_ = config_.gate_m;
      return true;
    }
  }
  if (dt_s > 0.0f) gate_m_ = std::min(config_.gate_max_m, gate_m_ + config_.gate_growth_mps * dt_s);
  return false;
}

int SonarLocalizer::update(std::span<const float, kSonarCount> range_m, float heading_rad, float dt_s) {
  sonar_candidates(field_, geometry_, config_, range_m, heading_rad, position(), &xs_, &ys_);
  const bool fx = x_.update(xs_, dt_s);
  const bool fy = y_.update(ys_, dt_s);
  return (fx ? 1 : 0) + (fy ? 1 : 0);
}

}  // namespace kickscope::firmware::rcj
