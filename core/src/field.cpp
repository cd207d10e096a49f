// Field geometry constants and zone helpers (see field.h for sources and frame).
#include "kickscope/core/field.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace kickscope {

std::string_view to_string(FieldKind kind) {
  switch (kind) {
    case FieldKind::kSslDivisionA:
      return "ssl-div-a";
    case FieldKind::kSslDivisionB:
      return "ssl-div-b";
    case FieldKind::kRoboCupJunior:
      return "rcj";
    case FieldKind::kFromLog:
      return "from-log";
  }
  return "?";
}

Result<FieldKind> parse_field_name(std::string_view name) {
  if (name == "ssl-div-a" || name == "A" || name == "diva") return FieldKind::kSslDivisionA;
  if (name == "ssl-div-b" || name == "B" || name == "divb") return FieldKind::kSslDivisionB;
  if (name == "rcj") return FieldKind::kRoboCupJunior;
  return Error{"expected " + std::string(kFieldNames) + ", got '" + std::string(name) + "'"};
}

FieldGeometry field_geometry(FieldKind kind) {
  switch (kind) {
    case FieldKind::kSslDivisionA:
      return ssl_2024::division_a();
    case FieldKind::kSslDivisionB:
      return ssl_2024::division_b();
    case FieldKind::kRoboCupJunior:
      return rcj_2024::soccer_field();
    case FieldKind::kFromLog:
      break;
  }
  return FieldGeometry{};
}

std::string_view to_string(Third third) {
  switch (third) {
    case Third::kDefensive:
      return "DT";
    case Third::kMiddle:
      return "MT";
    case Third::kAttacking:
      return "AT";
  }
  return "?";
}

std::string_view to_string(Lane lane) {
  switch (lane) {
    case Lane::kLeft:
      return "Left";
    case Lane::kCenter:
      return "Center";
    case Lane::kRight:
      return "Right";
  }
  return "?";
}

GoalMouth FieldGeometry::goal(int side) const {
  const double x = side * half_length();
  const double hw = 0.5 * goal_width_m;
  return GoalMouth{Vec2(x, 0.0), Vec2(x, hw), Vec2(x, -hw)};
}

Rect FieldGeometry::defense_area(int side) const {
  const double hw = 0.5 * defense_width_m;
  if (side > 0) return Rect{Vec2(half_length() - defense_depth_m, -hw), Vec2(half_length(), hw)};
  return Rect{Vec2(-half_length(), -hw), Vec2(-half_length() + defense_depth_m, hw)};
}

Rect FieldGeometry::playing_area() const {
  return Rect{Vec2(-half_length(), -half_width()), Vec2(half_length(), half_width())};
}

Rect FieldGeometry::wall_area() const {
  return Rect{Vec2(-half_length() - boundary_goal_line_m, -half_width() - boundary_width_m),
              Vec2(half_length() + boundary_goal_line_m, half_width() + boundary_width_m)};
}

double FieldGeometry::distance_to_goal(const Vec2& p, int side) const {
  const GoalMouth g = goal(side);
  const double y = std::clamp(p.y(), g.right_post_m.y(), g.left_post_m.y());
  return (p - Vec2(g.center_m.x(), y)).norm();
}

Third FieldGeometry::third(const Vec2& p, int attack_dir) const {
  const double x = to_attack_frame(p, attack_dir).x();
  const double third_len = length_m / 3.0;
  if (x < -0.5 * third_len) return Third::kDefensive;
  if (x > 0.5 * third_len) return Third::kAttacking;
  return Third::kMiddle;
}

Lane FieldGeometry::lane(const Vec2& p, int attack_dir) const {
  const double y = to_attack_frame(p, attack_dir).y();
  const double hw = 0.5 * defense_width_m;
  if (y > hw) return Lane::kLeft;
  if (y < -hw) return Lane::kRight;
  return Lane::kCenter;
}

bool FieldGeometry::in_near_band(const Vec2& p, int attack_dir) const {
  return to_attack_frame(p, attack_dir).x() >= half_length() - defense_depth_m;
}

namespace ssl_2024 {

// Total surface 13.4 x 10.4 m around a 12 x 9 m playing area: 0.7 m from each field line to the wall.
FieldGeometry division_a() {
  FieldGeometry f;
  f.kind = FieldKind::kSslDivisionA;
  f.length_m = 12.0;
  f.width_m = 9.0;
  f.goal_width_m = 1.8;
  f.boundary_width_m = 0.7;
  f.boundary_goal_line_m = 0.7;
  f.defense_depth_m = 1.8;
  f.defense_width_m = 3.6;
  f.penalty_mark_from_goal_m = 8.0;
  return f;
}

// Total surface 10.4 x 7.4 m around a 9 x 6 m playing area.
FieldGeometry division_b() {
  FieldGeometry f;
  f.kind = FieldKind::kSslDivisionB;
  return f;
}

}  // namespace ssl_2024

namespace rcj_2024 {

// Playing field 2.19 x 1.58 m inside the white line, 0.12 m outer area: 2.43 x 1.82 m inside the walls.
// Goals 0.60 m wide, 0.074 m deep, 0.10 m high; penalty area 0.25 m deep x 0.80 m wide; centre circle 0.60 m
// diameter; lines 0.02 m. Ball: 42 mm diameter. Robot diameter at most 0.18 m (Open/vision league).
FieldGeometry soccer_field() {
  FieldGeometry f;
  f.kind = FieldKind::kRoboCupJunior;
  f.length_m = 2.19;
  f.width_m = 1.58;
  f.goal_width_m = 0.60;
  f.goal_depth_m = 0.074;
  f.goal_height_m = 0.10;
  f.boundary_width_m = 0.12;
  f.boundary_goal_line_m = 0.12;
  f.defense_depth_m = 0.25;
  f.defense_width_m = 0.80;
  f.center_circle_radius_m = 0.30;
  f.penalty_mark_from_goal_m = 0.0;
  f.line_width_m = 0.02;
  f.ball_radius_m = 0.021;
  f.max_robot_radius_m = 0.09;
  return f;
}

std::array<Vec2, 5> neutral_spots() {
  const double dx = 0.45;
  const double dy = 0.40;  // level with the penalty-area sides (0.80 m wide)
  return {Vec2(0.0, 0.0), Vec2(dx, dy), Vec2(dx, -dy), Vec2(-dx, dy), Vec2(-dx, -dy)};
}

}  // namespace rcj_2024

}  // namespace kickscope
