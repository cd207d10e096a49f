// Field geometry of SSL Division A/B and RoboCupJunior Soccer, and the zone helpers every analysis uses.
//
// Frame: the SSL field frame. Origin at the centre spot, x along the field length (towards a goal line),
// y along the width, metres. Dimensions: SSL rules (ssl-rules playingenvironment.adoc) and RoboCupJunior
// soccer-rules field_specification.adoc, as summarised in docs/fields.md.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>

#include "kickscope/core/result.h"

namespace kickscope {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

enum class FieldKind : uint8_t { kSslDivisionA, kSslDivisionB, kRoboCupJunior, kFromLog };

/// The canonical name of a field: "ssl-div-a", "ssl-div-b", "rcj" (and "from-log").
std::string_view to_string(FieldKind kind);

/// The canonical field names, as every error about a field name lists them.
inline constexpr std::string_view kFieldNames = "ssl-div-a, ssl-div-b or rcj";

/// Parses a field name as every command (`--field`) and the analysis configuration ("field") take it: the
/// canonical names of to_string(FieldKind), and the older spellings "A" and "diva" (Division A), "B" and "divb"
/// (Division B). Never kFromLog. Error, without a location (the caller puts the option or key in front):
/// "expected ssl-div-a, ssl-div-b or rcj, got 'NAME'".
Result<FieldKind> parse_field_name(std::string_view name);

/// Thirds of the field as seen by the team attacking in `attack_dir`.
enum class Third : uint8_t { kDefensive, kMiddle, kAttacking };
/// Lanes as seen by a team facing the goal it attacks: left, centre (within the defense area's width), right.
enum class Lane : uint8_t { kLeft, kCenter, kRight };

std::string_view to_string(Third third);
std::string_view to_string(Lane lane);

/// An axis-aligned rectangle, min/max corners in metres.
struct Rect {
  Vec2 min_m;
  Vec2 max_m;
  bool contains(const Vec2& p, double margin_m = 0.0) const {
    return p.x() >= min_m.x() - margin_m && p.x() <= max_m.x() + margin_m && p.y() >= min_m.y() - margin_m &&
           p.y() <= max_m.y() + margin_m;
  }
};

/// The two inner posts of a goal; `center_m` is on the goal line.
struct GoalMouth {
  Vec2 center_m;
  Vec2 left_post_m;   ///< post at +y
  Vec2 right_post_m;  ///< post at -y
};

/// Dimensions of a field. Lengths in metres. `length_m`/`width_m` are the playing area between the outer
/// edges of the field lines (goal line to goal line, touch line to touch line).
struct FieldGeometry {
  FieldKind kind = FieldKind::kSslDivisionB;
  double length_m = 9.0;
  double width_m = 6.0;
  double goal_width_m = 1.0;  ///< inner post to inner post
  double goal_depth_m = 0.18;
  double goal_height_m = 0.16;
  double boundary_width_m = 0.7;      ///< field line to wall along the touch lines
  double boundary_goal_line_m = 0.7;  ///< field line to wall behind the goal lines
  double defense_depth_m = 1.0;       ///< defense (penalty) area depth from the goal line
  double defense_width_m = 2.0;       ///< defense area width along the goal line
  double center_circle_radius_m = 0.5;
  double penalty_mark_from_goal_m = 6.0;  ///< from the centre of the goal being attacked
  double line_width_m = 0.01;
  double ball_radius_m = 0.0215;
  double max_robot_radius_m = 0.09;

  double half_length() const { return 0.5 * length_m; }
  double half_width() const { return 0.5 * width_m; }

  /// Goal on the side `side` (+1: the goal at +x, -1: at -x).
  GoalMouth goal(int side) const;
  /// Defense area in front of the goal on `side` (+1 / -1).
  Rect defense_area(int side) const;
  /// Playing area (inside the field lines).
  Rect playing_area() const;
  /// Area inside the boundary walls.
  Rect wall_area() const;

  bool inside_field(const Vec2& p, double margin_m = 0.0) const { return playing_area().contains(p, margin_m); }
  bool inside_defense_area(const Vec2& p, int side, double margin_m = 0.0) const {
    return defense_area(side).contains(p, margin_m);
  }
  /// Distance from p to the nearest point of the goal mouth segment on `side`.
  double distance_to_goal(const Vec2& p, int side) const;

  /// p in the frame of a team attacking towards `attack_dir` (+1: towards +x): x grows towards the goal it
  /// attacks, y grows to its left. A point rotated by 180 degrees for attack_dir = -1.
  static Vec2 to_attack_frame(const Vec2& p, int attack_dir) { return p * static_cast<double>(attack_dir); }

  Third third(const Vec2& p, int attack_dir) const;
  Lane lane(const Vec2& p, int attack_dir) const;
  /// "Near" band: level with the attacked defense area (attack-frame x beyond half_length - defense_depth).
  bool in_near_band(const Vec2& p, int attack_dir) const;
};

/// SSL fields as of the 2024 rules; Division A and B.
namespace ssl_2024 {
FieldGeometry division_a();
FieldGeometry division_b();
}  // namespace ssl_2024

/// The rule-book geometry of a named field (kFromLog: the FieldGeometry defaults, which are Division B's).
FieldGeometry field_geometry(FieldKind kind);

/// RoboCupJunior Soccer (Open and Lightweight) field.
namespace rcj_2024 {
FieldGeometry soccer_field();
/// The five neutral spots: centre and four at 0.45 m from it along the field, level with the penalty-area sides.
std::array<Vec2, 5> neutral_spots();
}  // namespace rcj_2024

}  // namespace kickscope
