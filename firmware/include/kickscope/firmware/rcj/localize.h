// Localisation from the 12 sonar ranges and the compass (docs/sources.md, "Determine location"): per field
// axis, one candidate coordinate from each sonar whose cone ends on a wall perpendicular to that axis,
// consensus voting, the mean of the survivors, and rejection of jumps with a tolerance that grows while
// nothing is accepted.
//
// Candidate of sonar i (field direction alpha = heading + i * 30 degrees, range r from the mount circle of
// radius m): at the last estimate, rays about 1 degree apart across the cone find the nearest known surface
// and the direction a_n it lies in (field_model.h); the sonar's echo is taken to come from there. A goal post
// (the goal side walls' front faces) in or within 3 cm of the cone, a goal side wall, or an axis more than 50
// degrees off the wall's normal gives no candidate. For a wall x = X (end wall or goal back) the
// sensor-to-wall distance is d = r |cos a_n| (for a plane wall a_n is the cone direction nearest the normal:
// d = r cos(max(0, beta - h)) with beta the axis' angle to the normal and h the half cone; the cone
// correction), and x = X - sign(cos a_n) d - m cos alpha (the mount correction). The seed's "182 - reading"
// for sonars on the right is the same formula for the far wall. Likewise for y with the side walls.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "kickscope/firmware/rcj/field_model.h"
#include "kickscope/firmware/rcj/robot_io.h"

namespace kickscope::firmware::rcj {

/// Seed's voting: values[j] is kept when at least `min_support` OTHER values lie within `tolerance`
/// (|a - b| < tolerance) of it. Writes keep[j] for every j (keep.size() >= values.size()) and returns the
/// number kept. Seed example: [92, 45, 50, 87, 90, 120, 93], tolerance 7, min_support 2 keeps 92, 87, 90, 93.
int consensus_filter(std::span<const float> values, float tolerance, int min_support, std::span<bool> keep);

struct LocalizerConfig {
  float vote_tolerance_m = 0.07f;  ///< the seed's "7" (cm)
  /// Others that must agree (lowered to n - 1 when fewer candidates exist); a lone candidate is accepted only
  /// within vote_tolerance_m of the last estimate (which then acts as its second voter), plus what the gate has
  /// grown since the last fix, at most twice the vote tolerance (one blocked sonar must not move the estimate
  /// far).
  int min_support = 2;
  float max_off_axis_rad = 0.8726646f;  ///< 50 degrees: steeper rays are too sensitive to the heading
  float gate_m = 0.15f;                 ///< jump rejection around the last estimate
  float gate_growth_mps = 0.2f;         ///< gate growth while nothing is accepted (seed: a 100 ms thread)
  float gate_max_m = 2.5f;
  float min_range_m = 0.02f;  ///< shorter echoes are treated as lost
};

/// The candidates of one axis, with the sonar each came from.
struct AxisCandidates {
  std::array<float, kSonarCount> value_m{};
  std::array<int8_t, kSonarCount> sonar{};
  int count = 0;
};

/// Candidates for x and y from one set of ranges, given the heading and the last position estimate (which
/// decides the surface each sonar sees).
void sonar_candidates(const FieldModel& field, const RobotGeometry& geometry, const LocalizerConfig& config,
                      std::span<const float, kSonarCount> range_m, float heading_rad, const Vec2f& prior_m,
                      AxisCandidates* xs, AxisCandidates* ys);

/// One axis: voting, gating against the last estimate, averaging; the gate grows while nothing is accepted.
class AxisTracker {
 public:
  explicit AxisTracker(const LocalizerConfig& config = {}) : config_(config), gate_m_(config.gate_m) {}
  void reset(float value_m) {
    value_m_ = value_m;
    gate_m_ = config_.gate_m;
  }
  /// Nothing known yet: the gate starts wide open (gate_max_m around `value_m`).
  void reset_unknown(float value_m) {
    value_m_ = value_m;
    gate_m_ = config_.gate_max_m;
  }
  /// Shifts the estimate by a predicted motion (dead reckoning between fixes).
  void predict(float delta_m) { value_m_ += delta_m; }
  /// Keeps the estimate within [lo_m, hi_m] (where the robot can be).
  void clamp(float lo_m, float hi_m) { value_m_ = value_m_ < lo_m ? lo_m : (value_m_ > hi_m ? hi_m : value_m_); }
  /// Returns true when a new value was accepted from `candidates`. `can_move`: the gate grows only while the
  /// robot could have moved (not while it is held by hand before a kick-off).
  bool update(const AxisCandidates& candidates, float dt_s, bool can_move = true);
  float value() const { return value_m_; }
  float gate() const { return gate_m_; }
  int accepted() const { return accepted_; }  ///< candidates averaged in the last update

 private:
  LocalizerConfig config_;
  float value_m_ = 0.0f;
  float gate_m_;
  int accepted_ = 0;
};

/// Both axes.
class SonarLocalizer {
 public:
  SonarLocalizer(const FieldModel& field, const RobotGeometry& geometry, const LocalizerConfig& config = {})
      : field_(field), geometry_(geometry), config_(config), x_(config), y_(config) {}
  void reset(float x_m, float y_m) {
    x_.reset(x_m);
    y_.reset(y_m);
  }
  void reset_unknown() {
    x_.reset_unknown(0.0f);
    y_.reset_unknown(0.0f);
  }
  void predict(const Vec2f& delta_m) {
    x_.predict(delta_m.x());
    y_.predict(delta_m.y());
  }
  /// Keeps the estimate where a robot of radius `radius_m` can be: inside the walls, and deeper than the goal
  /// line only within a goal mouth.
  void clamp_to_field(float radius_m);
  /// One set of ranges at compass heading `heading_rad`; returns how many axes accepted a fix (0..2).
  int update(std::span<const float, kSonarCount> range_m, float heading_rad, float dt_s, bool can_move = true);
  Vec2f position() const { return {x_.value(), y_.value()}; }
  const AxisTracker& x() const { return x_; }
  const AxisTracker& y() const { return y_; }
  const AxisCandidates& last_x_candidates() const { return xs_; }
  const AxisCandidates& last_y_candidates() const { return ys_; }

 private:
  FieldModel field_;
  RobotGeometry geometry_;
  LocalizerConfig config_;
  AxisTracker x_;
  AxisTracker y_;
  AxisCandidates xs_;
  AxisCandidates ys_;
};

}  // namespace kickscope::firmware::rcj
