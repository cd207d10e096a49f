// Conversion between SSL protobuf payloads and core types; mm -> m and us -> s happen here and only here.
#include "kickscope/importers/ssl_messages.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

#include "google/protobuf/arena.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/message.h"
#include "google/protobuf/wire_format_lite.h"
#include "kickscope/core/units.h"
#include "kickscope_telemetry.pb.h"
#include "ssl_gc_referee_message.pb.h"
#include "ssl_vision_legacy.pb.h"
#include "ssl_vision_tracked.pb.h"
#include "ssl_vision_wrapper.pb.h"
#include "wire_reader.h"

namespace kickscope::ssl_log {

namespace {

// ---------------------------------------------------------------------------------------------------------
// Small helpers

TeamColor team_from_pb(int t) {
  return t == 1 ? TeamColor::kYellow : t == 2 ? TeamColor::kBlue : TeamColor::kUnknown;
}
::Team team_to_pb(TeamColor t) {
  return t == TeamColor::kYellow ? ::YELLOW : t == TeamColor::kBlue ? ::BLUE : ::UNKNOWN;
}
Vec2 m_from(const ::Vector2& v) {
  return Vec2(v.x(), v.y());
}
void m_to(const Vec2& v, ::Vector2* out) {
  out->set_x(static_cast<float>(v.x()));
  out->set_y(static_cast<float>(v.y()));
}
Vec3 m_from(const ::Vector3& v) {
  return Vec3(v.x(), v.y(), v.z());
}
void m_to(const Vec3& v, ::Vector3* out) {
  out->set_x(static_cast<float>(v.x()));
  out->set_y(static_cast<float>(v.y()));
  out->set_z(static_cast<float>(v.z()));
}
Vec2 mm_from(float x, float y) {
  return Vec2(mm_to_m(x), mm_to_m(y));
}
float f_mm(double m) {
  return static_cast<float>(m_to_mm(m));
}
int32_t i_mm(double m) {
  return static_cast<int32_t>(std::lround(m_to_mm(m)));
}

// ParsePartial + our own required-field check: protobuf's ParseFromArray would also log to stderr.
Status parse(google::protobuf::MessageLite& msg, std::span<const uint8_t> payload, const char* name) {
  if (payload.size() > static_cast<size_t>(INT32_MAX) ||
      !msg.ParsePartialFromArray(payload.data(), static_cast<int>(payload.size()))) {
    return Error{std::string("payload (") + std::to_string(payload.size()) + " bytes) does not parse as " + name};
  }
  if (!msg.IsInitialized()) {
    std::string missing = msg.InitializationErrorString();
    if (missing.size() > 200) missing = missing.substr(0, 200) + "...";
    return Error{std::string("payload (") + std::to_string(payload.size()) + " bytes) is not a complete " + name +
                 " (missing required fields: " + missing + ")"};
  }
  return Ok{};
}

// ---------------------------------------------------------------------------------------------------------
// Vision

void detection_from_pb(const ::SSL_DetectionFrame& f, DetectionFrame& out) {
  out.camera_id = f.camera_id();
  out.frame_number = f.frame_number();
  out.t_capture_s = f.t_capture();
  out.t_sent_s = f.t_sent();
  out.t_capture_camera_s = f.has_t_capture_camera() ? std::optional<double>(f.t_capture_camera()) : std::nullopt;
  out.balls.resize(static_cast<size_t>(f.balls_size()));
  for (int i = 0; i < f.balls_size(); ++i) {
    const auto& b = f.balls(i);
    auto& o = out.balls[static_cast<size_t>(i)];
    o.confidence = b.confidence();
    o.pos_m = mm_from(b.x(), b.y());
    o.z_m = b.has_z() ? std::optional<double>(mm_to_m(b.z())) : std::nullopt;
    o.area_px = b.has_area() ? std::optional<uint32_t>(b.area()) : std::nullopt;
    o.pixel = Vec2(b.pixel_x(), b.pixel_y());
  }
  out.robots.resize(static_cast<size_t>(f.robots_yellow_size() + f.robots_blue_size()));
  size_t n = 0;
  auto add = [&](const ::SSL_DetectionRobot& r, TeamColor team) {
    auto& o = out.robots[n++];
    o.team = team;
    o.id = r.has_robot_id() ? std::optional<uint32_t>(r.robot_id()) : std::nullopt;
    o.confidence = r.confidence();
    o.pos_m = mm_from(r.x(), r.y());
    o.orientation_rad = r.has_orientation() ? std::optional<double>(r.orientation()) : std::nullopt;
    o.height_m = r.has_height() ? std::optional<double>(mm_to_m(r.height())) : std::nullopt;
    o.pixel = Vec2(r.pixel_x(), r.pixel_y());
  };
  for (const auto& r : f.robots_yellow()) add(r, TeamColor::kYellow);
  for (const auto& r : f.robots_blue()) add(r, TeamColor::kBlue);
}

void detection_to_pb(const DetectionFrame& d, ::SSL_DetectionFrame* f) {
  f->set_frame_number(d.frame_number);
  f->set_t_capture(d.t_capture_s);
  f->set_t_sent(d.t_sent_s);
  if (d.t_capture_camera_s) f->set_t_capture_camera(*d.t_capture_camera_s);
  f->set_camera_id(d.camera_id);
  for (const auto& b : d.balls) {
    auto* o = f->add_balls();
    o->set_confidence(static_cast<float>(b.confidence));
    if (b.area_px) o->set_area(*b.area_px);
    o->set_x(f_mm(b.pos_m.x()));
    o->set_y(f_mm(b.pos_m.y()));
    if (b.z_m) o->set_z(f_mm(*b.z_m));
    o->set_pixel_x(static_cast<float>(b.pixel.x()));
    o->set_pixel_y(static_cast<float>(b.pixel.y()));
  }
  for (const auto& r : d.robots) {
    auto* o = r.team == TeamColor::kBlue ? f->add_robots_blue() : f->add_robots_yellow();
    o->set_confidence(static_cast<float>(r.confidence));
    if (r.id) o->set_robot_id(*r.id);
    o->set_x(f_mm(r.pos_m.x()));
    o->set_y(f_mm(r.pos_m.y()));
    if (r.orientation_rad) o->set_orientation(static_cast<float>(*r.orientation_rad));
    if (r.height_m) o->set_height(f_mm(*r.height_m));
    o->set_pixel_x(static_cast<float>(r.pixel.x()));
    o->set_pixel_y(static_cast<float>(r.pixel.y()));
  }
}

void calibration_from_pb(const ::SSL_GeometryCameraCalibration& c, CameraCalibration& o) {
  o.camera_id = c.camera_id();
  o.focal_length = c.focal_length();
  o.principal_point_x = c.principal_point_x();
  o.principal_point_y = c.principal_point_y();
  o.distortion = c.distortion();
  o.q0 = c.q0();
  o.q1 = c.q1();
  o.q2 = c.q2();
  o.q3 = c.q3();
  o.t_m = Vec3(mm_to_m(c.tx()), mm_to_m(c.ty()), mm_to_m(c.tz()));
  if (c.has_derived_camera_world_tx() || c.has_derived_camera_world_ty() || c.has_derived_camera_world_tz()) {
    o.derived_camera_world_t_m = Vec3(mm_to_m(c.derived_camera_world_tx()), mm_to_m(c.derived_camera_world_ty()),
                                      mm_to_m(c.derived_camera_world_tz()));
  } else {
    o.derived_camera_world_t_m.reset();
  }
  o.pixel_image_width = c.has_pixel_image_width() ? std::optional<uint32_t>(c.pixel_image_width()) : std::nullopt;
  o.pixel_image_height = c.has_pixel_image_height() ? std::optional<uint32_t>(c.pixel_image_height()) : std::nullopt;
}

void calibration_to_pb(const CameraCalibration& o, ::SSL_GeometryCameraCalibration* c) {
  c->set_camera_id(o.camera_id);
  c->set_focal_length(static_cast<float>(o.focal_length));
  c->set_principal_point_x(static_cast<float>(o.principal_point_x));
  c->set_principal_point_y(static_cast<float>(o.principal_point_y));
  c->set_distortion(static_cast<float>(o.distortion));
  c->set_q0(static_cast<float>(o.q0));
  c->set_q1(static_cast<float>(o.q1));
  c->set_q2(static_cast<float>(o.q2));
  c->set_q3(static_cast<float>(o.q3));
  c->set_tx(f_mm(o.t_m.x()));
  c->set_ty(f_mm(o.t_m.y()));
  c->set_tz(f_mm(o.t_m.z()));
  if (o.derived_camera_world_t_m) {
    c->set_derived_camera_world_tx(f_mm(o.derived_camera_world_t_m->x()));
    c->set_derived_camera_world_ty(f_mm(o.derived_camera_world_t_m->y()));
    c->set_derived_camera_world_tz(f_mm(o.derived_camera_world_t_m->z()));
  }
  if (o.pixel_image_width) c->set_pixel_image_width(*o.pixel_image_width);
  if (o.pixel_image_height) c->set_pixel_image_height(*o.pixel_image_height);
}

void geometry_from_pb(const ::SSL_GeometryData& g, GeometryPacket& out) {
  const auto& f = g.field();
  FieldGeometry& fg = out.field;
  fg.length_m = mm_to_m(f.field_length());
  fg.width_m = mm_to_m(f.field_width());
  fg.goal_width_m = mm_to_m(f.goal_width());
  fg.goal_depth_m = mm_to_m(f.goal_depth());
  fg.boundary_width_m = mm_to_m(f.boundary_width());
  fg.boundary_goal_line_m =
      f.has_boundary_width_goal_line() ? mm_to_m(f.boundary_width_goal_line()) : fg.boundary_width_m;
  fg.kind = classify_field(fg);
  // Optional sizes: when absent, take the rule-book value of the recognised division.
  const FieldGeometry rules = fg.kind == FieldKind::kSslDivisionA    ? ssl_2024::division_a()
                              : fg.kind == FieldKind::kRoboCupJunior ? rcj_2024::soccer_field()
                                                                     : ssl_2024::division_b();
  fg.defense_depth_m = f.has_penalty_area_depth() ? mm_to_m(f.penalty_area_depth()) : rules.defense_depth_m;
  fg.defense_width_m = f.has_penalty_area_width() ? mm_to_m(f.penalty_area_width()) : rules.defense_width_m;
  fg.center_circle_radius_m =
      f.has_center_circle_radius() ? mm_to_m(f.center_circle_radius()) : rules.center_circle_radius_m;
  fg.line_width_m = f.has_line_thickness() ? mm_to_m(f.line_thickness()) : rules.line_width_m;
  fg.penalty_mark_from_goal_m =
      f.has_goal_center_to_penalty_mark() ? mm_to_m(f.goal_center_to_penalty_mark()) : rules.penalty_mark_from_goal_m;
  fg.goal_height_m = f.has_goal_height() ? mm_to_m(f.goal_height()) : rules.goal_height_m;
  fg.ball_radius_m = f.has_ball_radius() ? mm_to_m(f.ball_radius()) : rules.ball_radius_m;
  fg.max_robot_radius_m = f.has_max_robot_radius() ? mm_to_m(f.max_robot_radius()) : rules.max_robot_radius_m;
  out.legacy = false;
  out.lines.resize(static_cast<size_t>(f.field_lines_size()));
  for (int i = 0; i < f.field_lines_size(); ++i) {
    const auto& l = f.field_lines(i);
    auto& o = out.lines[static_cast<size_t>(i)];
    o.name = l.name();
    o.p1_m = mm_from(l.p1().x(), l.p1().y());
    o.p2_m = mm_from(l.p2().x(), l.p2().y());
    o.thickness_m = mm_to_m(l.thickness());
    o.shape_type = l.has_type() ? std::optional<int>(l.type()) : std::nullopt;
  }
  out.arcs.resize(static_cast<size_t>(f.field_arcs_size()));
  for (int i = 0; i < f.field_arcs_size(); ++i) {
    const auto& a = f.field_arcs(i);
    auto& o = out.arcs[static_cast<size_t>(i)];
    o.name = a.name();
    o.center_m = mm_from(a.center().x(), a.center().y());
    o.radius_m = mm_to_m(a.radius());
    o.a1_rad = a.a1();
    o.a2_rad = a.a2();
    o.thickness_m = mm_to_m(a.thickness());
    o.shape_type = a.has_type() ? std::optional<int>(a.type()) : std::nullopt;
  }
  out.calibrations.resize(static_cast<size_t>(g.calib_size()));
  for (int i = 0; i < g.calib_size(); ++i) calibration_from_pb(g.calib(i), out.calibrations[static_cast<size_t>(i)]);
  out.ball_model.reset();
  out.chip_model.reset();
  if (g.has_models()) {
    if (g.models().has_straight_two_phase()) {
      const auto& m = g.models().straight_two_phase();
      out.ball_model = BallModel{m.acc_slide(), m.acc_roll(), m.k_switch()};
    }
    if (g.models().has_chip_fixed_loss()) {
      const auto& m = g.models().chip_fixed_loss();
      out.chip_model = ChipModel{m.damping_xy_first_hop(), m.damping_xy_other_hops(), m.damping_z()};
    }
  }
}

void geometry_to_pb(const GeometryPacket& p, ::SSL_GeometryData* g) {
  auto* f = g->mutable_field();
  const FieldGeometry& fg = p.field;
  f->set_field_length(i_mm(fg.length_m));
  f->set_field_width(i_mm(fg.width_m));
  f->set_goal_width(i_mm(fg.goal_width_m));
  f->set_goal_depth(i_mm(fg.goal_depth_m));
  f->set_boundary_width(i_mm(fg.boundary_width_m));
  for (const auto& l : p.lines) {
    auto* o = f->add_field_lines();
    o->set_name(l.name);
    o->mutable_p1()->set_x(f_mm(l.p1_m.x()));
    o->mutable_p1()->set_y(f_mm(l.p1_m.y()));
    o->mutable_p2()->set_x(f_mm(l.p2_m.x()));
    o->mutable_p2()->set_y(f_mm(l.p2_m.y()));
    o->set_thickness(f_mm(l.thickness_m));
    if (l.shape_type) o->set_type(static_cast<::SSL_FieldShapeType>(*l.shape_type));
  }
  for (const auto& a : p.arcs) {
    auto* o = f->add_field_arcs();
    o->set_name(a.name);
    o->mutable_center()->set_x(f_mm(a.center_m.x()));
    o->mutable_center()->set_y(f_mm(a.center_m.y()));
    o->set_radius(f_mm(a.radius_m));
    o->set_a1(static_cast<float>(a.a1_rad));
    o->set_a2(static_cast<float>(a.a2_rad));
    o->set_thickness(f_mm(a.thickness_m));
    if (a.shape_type) o->set_type(static_cast<::SSL_FieldShapeType>(*a.shape_type));
  }
  f->set_penalty_area_depth(i_mm(fg.defense_depth_m));
  f->set_penalty_area_width(i_mm(fg.defense_width_m));
  f->set_center_circle_radius(i_mm(fg.center_circle_radius_m));
  f->set_line_thickness(i_mm(fg.line_width_m));
  f->set_goal_center_to_penalty_mark(i_mm(fg.penalty_mark_from_goal_m));
  f->set_goal_height(i_mm(fg.goal_height_m));
  f->set_ball_radius(f_mm(fg.ball_radius_m));
  f->set_max_robot_radius(f_mm(fg.max_robot_radius_m));
  f->set_boundary_width_goal_line(i_mm(fg.boundary_goal_line_m));
  for (const auto& c : p.calibrations) calibration_to_pb(c, g->add_calib());
  if (p.ball_model) {
    auto* m = g->mutable_models()->mutable_straight_two_phase();
    m->set_acc_slide(p.ball_model->acc_slide_mps2);
    m->set_acc_roll(p.ball_model->acc_roll_mps2);
    m->set_k_switch(p.ball_model->k_switch);
  }
  if (p.chip_model) {
    auto* m = g->mutable_models()->mutable_chip_fixed_loss();
    m->set_damping_xy_first_hop(p.chip_model->damping_xy_first_hop);
    m->set_damping_xy_other_hops(p.chip_model->damping_xy_other_hops);
    m->set_damping_z(p.chip_model->damping_z);
  }
}

// The 2010 layout: a defense area made of quarter circles of `defense_radius` joined by a `defense_stretch`;
// kickscope approximates it by its bounding rectangle (depth = radius, width = 2 radius + stretch).
void legacy_geometry_from_pb(const RoboCup2014Legacy::SSL_GeometryData& g, GeometryPacket& out) {
  const auto& f = g.field();
  FieldGeometry& fg = out.field;
  fg.length_m = mm_to_m(f.field_length());
  fg.width_m = mm_to_m(f.field_width());
  fg.goal_width_m = mm_to_m(f.goal_width());
  fg.goal_depth_m = mm_to_m(f.goal_depth());
  fg.boundary_width_m = mm_to_m(f.boundary_width());
  fg.boundary_goal_line_m = fg.boundary_width_m;
  fg.line_width_m = mm_to_m(f.line_width());
  fg.center_circle_radius_m = mm_to_m(f.center_circle_radius());
  fg.defense_depth_m = mm_to_m(f.defense_radius());
  fg.defense_width_m = mm_to_m(2.0 * f.defense_radius() + f.defense_stretch());
  fg.penalty_mark_from_goal_m = mm_to_m(f.penalty_spot_from_field_line_dist());
  fg.kind = classify_field(fg);
  out.legacy = true;
  out.lines.clear();
  out.arcs.clear();
  out.calibrations.resize(static_cast<size_t>(g.calib_size()));
  for (int i = 0; i < g.calib_size(); ++i) calibration_from_pb(g.calib(i), out.calibrations[static_cast<size_t>(i)]);
  out.ball_model.reset();
  out.chip_model.reset();
}

void legacy_geometry_to_pb(const GeometryPacket& p, RoboCup2014Legacy::SSL_GeometryData* g) {
  auto* f = g->mutable_field();
  const FieldGeometry& fg = p.field;
  const double radius = fg.defense_depth_m;
  f->set_line_width(i_mm(fg.line_width_m));
  f->set_field_length(i_mm(fg.length_m));
  f->set_field_width(i_mm(fg.width_m));
  f->set_boundary_width(i_mm(fg.boundary_width_m));
  f->set_referee_width(0);
  f->set_goal_width(i_mm(fg.goal_width_m));
  f->set_goal_depth(i_mm(fg.goal_depth_m));
  f->set_goal_wall_width(20);
  f->set_center_circle_radius(i_mm(fg.center_circle_radius_m));
  f->set_defense_radius(i_mm(radius));
  f->set_defense_stretch(i_mm(fg.defense_width_m - 2.0 * radius));
  f->set_free_kick_from_defense_dist(200);
  f->set_penalty_spot_from_field_line_dist(i_mm(fg.penalty_mark_from_goal_m));
  f->set_penalty_line_from_spot_dist(400);
  for (const auto& c : p.calibrations) calibration_to_pb(c, g->add_calib());
}

// ---------------------------------------------------------------------------------------------------------
// Game events: one generic mapping for every payload message, by the fields it has.

template <class M>
void from_pb(const M& m, GameEvent& e) {
  if constexpr (requires { m.by_team(); }) e.by_team = team_from_pb(m.by_team());
  if constexpr (requires { m.has_by_bot(); }) {
    if (m.has_by_bot()) e.by_bot = m.by_bot();
  }
  if constexpr (requires { m.has_kicking_bot(); }) {
    if (m.has_kicking_bot()) e.by_bot = m.kicking_bot();
  }
  if constexpr (requires { m.has_violator(); }) {
    if (m.has_violator()) e.by_bot = m.violator();
  }
  if constexpr (requires { m.has_bot_yellow(); }) {
    if (m.has_bot_yellow()) e.by_bot = m.bot_yellow();
  }
  if constexpr (requires { m.has_victim(); }) {
    if (m.has_victim()) e.other_bot = m.victim();
  }
  if constexpr (requires { m.has_bot_blue(); }) {
    if (m.has_bot_blue()) e.other_bot = m.bot_blue();
  }
  if constexpr (requires { m.has_kicking_team(); }) {
    if (m.has_kicking_team()) e.kicking_team = team_from_pb(m.kicking_team());
  }
  if constexpr (requires { m.has_location(); }) {
    if (m.has_location()) e.location_m = m_from(m.location());
  }
  if constexpr (requires { m.has_start(); }) {
    if (m.has_start()) e.location_m = m_from(m.start());
  }
  if constexpr (requires { m.has_end(); }) {
    if (m.has_end()) e.end_location_m = m_from(m.end());
  }
  if constexpr (requires { m.has_kick_location(); }) {
    if (m.has_kick_location()) e.kick_location_m = m_from(m.kick_location());
  }
  if constexpr (requires { m.has_ball_location(); }) {
    if (m.has_ball_location()) e.kick_location_m = m_from(m.ball_location());
  }
  if constexpr (requires { m.has_max_ball_height(); }) {
    if (m.has_max_ball_height()) e.max_ball_height_m = m.max_ball_height();
  }
  if constexpr (requires { m.has_crash_speed(); }) {
    if (m.has_crash_speed()) e.speed_mps = m.crash_speed();
  }
  if constexpr (requires { m.has_initial_ball_speed(); }) {
    if (m.has_initial_ball_speed()) e.speed_mps = m.initial_ball_speed();
  }
  if constexpr (requires { m.has_speed(); }) {
    if (m.has_speed()) e.speed_mps = m.speed();
  }
  if constexpr (requires { m.has_distance(); }) {
    if (m.has_distance()) e.distance_m = m.distance();
  }
  if constexpr (requires { m.has_pushed_distance(); }) {
    if (m.has_pushed_distance()) e.distance_m = m.pushed_distance();
  }
  if constexpr (requires { m.has_remaining_distance(); }) {
    if (m.has_remaining_distance()) e.distance_m = m.remaining_distance();
  }
  if constexpr (requires { m.has_duration(); }) {
    if (m.has_duration()) e.duration_s = m.duration();
  }
  if constexpr (requires { m.has_time(); }) {
    if (m.has_time()) e.duration_s = m.time();
  }
  if constexpr (requires { m.has_time_taken(); }) {
    if (m.has_time_taken()) e.duration_s = m.time_taken();
  }
  if constexpr (requires { m.has_reason(); }) {
    if (m.has_reason()) e.message = m.reason();
  }
  if constexpr (requires { m.has_message(); }) {
    if (m.has_message()) e.message = m.message();
  }
}

template <class M>
void to_pb(const GameEvent& e, M* m) {
  if constexpr (requires { m->set_by_team(::YELLOW); }) m->set_by_team(team_to_pb(e.by_team));
  if constexpr (requires { m->set_by_bot(0u); }) {
    if (e.by_bot) m->set_by_bot(*e.by_bot);
  }
  if constexpr (requires { m->set_kicking_bot(0u); }) {
    if (e.by_bot) m->set_kicking_bot(*e.by_bot);
  }
  if constexpr (requires { m->set_violator(0u); }) {
    if (e.by_bot) m->set_violator(*e.by_bot);
  }
  if constexpr (requires { m->set_bot_yellow(0u); }) {
    if (e.by_bot) m->set_bot_yellow(*e.by_bot);
  }
  if constexpr (requires { m->set_victim(0u); }) {
    if (e.other_bot) m->set_victim(*e.other_bot);
  }
  if constexpr (requires { m->set_bot_blue(0u); }) {
    if (e.other_bot) m->set_bot_blue(*e.other_bot);
  }
  if constexpr (requires { m->set_kicking_team(::YELLOW); }) {
    if (e.kicking_team) m->set_kicking_team(team_to_pb(*e.kicking_team));
  }
  if constexpr (requires { m->mutable_location(); }) {
    if (e.location_m) m_to(*e.location_m, m->mutable_location());
  }
  if constexpr (requires { m->mutable_start(); }) {
    if (e.location_m) m_to(*e.location_m, m->mutable_start());
  }
  if constexpr (requires { m->mutable_end(); }) {
    if (e.end_location_m) m_to(*e.end_location_m, m->mutable_end());
  }
  if constexpr (requires { m->mutable_kick_location(); }) {
    if (e.kick_location_m) m_to(*e.kick_location_m, m->mutable_kick_location());
  }
  if constexpr (requires { m->mutable_ball_location(); }) {
    if (e.kick_location_m) m_to(*e.kick_location_m, m->mutable_ball_location());
  }
  auto f = [](const std::optional<double>& v) { return static_cast<float>(*v); };
  if constexpr (requires { m->set_max_ball_height(0.f); }) {
    if (e.max_ball_height_m) m->set_max_ball_height(f(e.max_ball_height_m));
  }
  if constexpr (requires { m->set_crash_speed(0.f); }) {
    if (e.speed_mps) m->set_crash_speed(f(e.speed_mps));
  }
  if constexpr (requires { m->set_initial_ball_speed(0.f); }) {
    if (e.speed_mps) m->set_initial_ball_speed(f(e.speed_mps));
  }
  if constexpr (requires { m->set_speed(0.f); }) {
    if (e.speed_mps) m->set_speed(f(e.speed_mps));
  }
  if constexpr (requires { m->set_distance(0.f); }) {
    if (e.distance_m) m->set_distance(f(e.distance_m));
  }
  if constexpr (requires { m->set_pushed_distance(0.f); }) {
    if (e.distance_m) m->set_pushed_distance(f(e.distance_m));
  }
  if constexpr (requires { m->set_remaining_distance(0.f); }) {
    if (e.distance_m) m->set_remaining_distance(f(e.distance_m));
  }
  if constexpr (requires { m->set_duration(0.f); }) {
    if (e.duration_s) m->set_duration(f(e.duration_s));
  }
  if constexpr (requires { m->set_time(0.f); }) {
    if (e.duration_s) m->set_time(f(e.duration_s));
  }
  if constexpr (requires { m->set_time_taken(0.f); }) {
    if (e.duration_s) m->set_time_taken(f(e.duration_s));
  }
  if constexpr (requires { m->set_reason(std::string()); }) {
    // `reason` is required in the unsporting-behaviour messages.
    m->set_reason(e.message.value_or(""));
  }
  if constexpr (requires { m->set_message(std::string()); }) {
    if (e.message) m->set_message(*e.message);
  }
  if constexpr (requires { m->set_accepted(true); }) m->set_accepted(false);
}

void game_event_from_pb(const ::GameEvent& ev, GameEvent& e) {
  e = GameEvent{};
  if (ev.has_id()) e.id = ev.id();
  e.origin.assign(ev.origin().begin(), ev.origin().end());
  if (ev.has_created_timestamp()) e.created_t_s = us_to_s(static_cast<double>(ev.created_timestamp()));
  switch (ev.event_case()) {
#include "game_event_decode_cases.inc"
    case ::GameEvent::EVENT_NOT_SET:
      break;
  }
  // The explicit type wins over the oneof (they agree in well-formed packets; some senders set only one).
  if (ev.has_type()) e.type = static_cast<GameEventType>(ev.type());
}

void game_event_to_pb(const GameEvent& e, ::GameEvent* ev) {
  if (e.id) ev->set_id(*e.id);
  if (::GameEvent::Type_IsValid(static_cast<int>(e.type))) ev->set_type(static_cast<::GameEvent::Type>(e.type));
  for (const auto& o : e.origin) ev->add_origin(o);
  if (e.created_t_s) ev->set_created_timestamp(static_cast<uint64_t>(s_to_us(*e.created_t_s)));
  switch (e.type) {
#include "game_event_encode_cases.inc"
    default:
      break;
  }
}

// ---------------------------------------------------------------------------------------------------------
// Referee

void team_from_pb(const ::Referee::TeamInfo& t, TeamInfo& o) {
  o.name = t.name();
  o.score = t.score();
  o.red_cards = t.red_cards();
  o.yellow_card_times_s.resize(static_cast<size_t>(t.yellow_card_times_size()));
  for (int i = 0; i < t.yellow_card_times_size(); ++i) {
    o.yellow_card_times_s[static_cast<size_t>(i)] = us_to_s(t.yellow_card_times(i));
  }
  o.yellow_cards = t.yellow_cards();
  o.timeouts = t.timeouts();
  o.timeout_time_s = us_to_s(t.timeout_time());
  o.goalkeeper = t.goalkeeper();
  o.foul_counter = t.has_foul_counter() ? std::optional<uint32_t>(t.foul_counter()) : std::nullopt;
  o.ball_placement_failures =
      t.has_ball_placement_failures() ? std::optional<uint32_t>(t.ball_placement_failures()) : std::nullopt;
  o.can_place_ball = t.has_can_place_ball() ? std::optional<bool>(t.can_place_ball()) : std::nullopt;
  o.max_allowed_bots = t.has_max_allowed_bots() ? std::optional<uint32_t>(t.max_allowed_bots()) : std::nullopt;
  o.bot_substitution_intent =
      t.has_bot_substitution_intent() ? std::optional<bool>(t.bot_substitution_intent()) : std::nullopt;
  o.ball_placement_failures_reached =
      t.has_ball_placement_failures_reached() ? std::optional<bool>(t.ball_placement_failures_reached()) : std::nullopt;
  o.bot_substitution_allowed =
      t.has_bot_substitution_allowed() ? std::optional<bool>(t.bot_substitution_allowed()) : std::nullopt;
  o.bot_substitutions_left =
      t.has_bot_substitutions_left() ? std::optional<uint32_t>(t.bot_substitutions_left()) : std::nullopt;
}

void team_to_pb(const TeamInfo& o, ::Referee::TeamInfo* t) {
  t->set_name(o.name);
  t->set_score(o.score);
  t->set_red_cards(o.red_cards);
  for (double s : o.yellow_card_times_s) t->add_yellow_card_times(static_cast<uint32_t>(s_to_us(s)));
  t->set_yellow_cards(o.yellow_cards);
  t->set_timeouts(o.timeouts);
  t->set_timeout_time(static_cast<uint32_t>(s_to_us(o.timeout_time_s)));
  t->set_goalkeeper(o.goalkeeper);
  if (o.foul_counter) t->set_foul_counter(*o.foul_counter);
  if (o.ball_placement_failures) t->set_ball_placement_failures(*o.ball_placement_failures);
  if (o.can_place_ball) t->set_can_place_ball(*o.can_place_ball);
  if (o.max_allowed_bots) t->set_max_allowed_bots(*o.max_allowed_bots);
  if (o.bot_substitution_intent) t->set_bot_substitution_intent(*o.bot_substitution_intent);
  if (o.ball_placement_failures_reached) t->set_ball_placement_failures_reached(*o.ball_placement_failures_reached);
  if (o.bot_substitution_allowed) t->set_bot_substitution_allowed(*o.bot_substitution_allowed);
  if (o.bot_substitutions_left) t->set_bot_substitutions_left(*o.bot_substitutions_left);
}

/// The referee's clock fields in seconds, from their values on the wire (shared by referee_from_pb and the repeat
/// of decode_referee, so that both give the same doubles).
double referee_packet_t_s(uint64_t packet_timestamp_us) {
  return us_to_s(static_cast<double>(packet_timestamp_us));
}
double referee_time_s(int64_t us) {
  return us_to_s(static_cast<double>(us));
}

void referee_from_pb(const ::Referee& r, RefereeMessage& o) {
  o.packet_t_s = referee_packet_t_s(r.packet_timestamp());
  o.stage = static_cast<Stage>(r.stage());
  o.stage_time_left_s =
      r.has_stage_time_left() ? std::optional<double>(referee_time_s(r.stage_time_left())) : std::nullopt;
  o.command = static_cast<Command>(r.command());
  o.command_counter = r.command_counter();
  o.command_t_s = us_to_s(static_cast<double>(r.command_timestamp()));
  team_from_pb(r.yellow(), o.yellow);
  team_from_pb(r.blue(), o.blue);
  o.designated_position_m = r.has_designated_position()
                                ? std::optional<Vec2>(mm_from(r.designated_position().x(), r.designated_position().y()))
                                : std::nullopt;
  o.blue_team_on_positive_half =
      r.has_blue_team_on_positive_half() ? std::optional<bool>(r.blue_team_on_positive_half()) : std::nullopt;
  o.next_command = r.has_next_command() ? std::optional<Command>(static_cast<Command>(r.next_command())) : std::nullopt;
  o.current_action_time_remaining_s = r.has_current_action_time_remaining()
                                          ? std::optional<double>(referee_time_s(r.current_action_time_remaining()))
                                          : std::nullopt;
  o.game_events.resize(static_cast<size_t>(r.game_events_size()));
  for (int i = 0; i < r.game_events_size(); ++i)
    game_event_from_pb(r.game_events(i), o.game_events[static_cast<size_t>(i)]);
  o.source_identifier = r.has_source_identifier() ? std::optional<std::string>(r.source_identifier()) : std::nullopt;
  o.match_type = r.has_match_type() ? std::optional<int32_t>(r.match_type()) : std::nullopt;
  o.status_message = r.has_status_message() ? std::optional<std::string>(r.status_message()) : std::nullopt;
}

// ---------------------------------------------------------------------------------------------------------
// Tracker

void tracker_from_pb(const ::TrackerWrapperPacket& w, TrackedFrame& o) {
  o.uuid = w.uuid();  // assignments into the kept strings: no allocation per frame
  if (w.has_source_name()) {
    if (!o.source_name) o.source_name.emplace();
    *o.source_name = w.source_name();
  } else {
    o.source_name.reset();
  }
  const auto& f = w.tracked_frame();
  o.frame_number = f.frame_number();
  o.t_s = f.timestamp();
  o.balls.resize(static_cast<size_t>(f.balls_size()));
  for (int i = 0; i < f.balls_size(); ++i) {
    const auto& b = f.balls(i);
    auto& ob = o.balls[static_cast<size_t>(i)];
    ob.pos_m = m_from(b.pos());
    ob.vel_mps = b.has_vel() ? std::optional<Vec3>(m_from(b.vel())) : std::nullopt;
    ob.visibility = b.has_visibility() ? std::optional<double>(b.visibility()) : std::nullopt;
  }
  o.robots.resize(static_cast<size_t>(f.robots_size()));
  for (int i = 0; i < f.robots_size(); ++i) {
    const auto& r = f.robots(i);
    auto& orb = o.robots[static_cast<size_t>(i)];
    orb.team = team_from_pb(r.robot_id().team());
    orb.id = r.robot_id().id();
    orb.pos_m = m_from(r.pos());
    orb.orientation_rad = r.orientation();
    orb.vel_mps = r.has_vel() ? std::optional<Vec2>(m_from(r.vel())) : std::nullopt;
    orb.vel_angular_radps = r.has_vel_angular() ? std::optional<double>(r.vel_angular()) : std::nullopt;
    orb.visibility = r.has_visibility() ? std::optional<double>(r.visibility()) : std::nullopt;
  }
  if (f.has_kicked_ball()) {
    const auto& k = f.kicked_ball();
    KickedBall kb;
    kb.pos_m = m_from(k.pos());
    kb.vel_mps = m_from(k.vel());
    kb.start_t_s = k.start_timestamp();
    if (k.has_stop_timestamp()) kb.stop_t_s = k.stop_timestamp();
    if (k.has_stop_pos()) kb.stop_pos_m = m_from(k.stop_pos());
    if (k.has_robot_id()) {
      if (k.robot_id().has_team()) kb.robot_team = team_from_pb(k.robot_id().team());
      if (k.robot_id().has_id()) kb.robot_id = k.robot_id().id();
    }
    o.kicked_ball = kb;
  } else {
    o.kicked_ball.reset();
  }
  o.capabilities.assign(f.capabilities().begin(), f.capabilities().end());
}

}  // namespace

// -------------------------------------------------------------------------------------------------------------
// Public API

FieldKind classify_field(const FieldGeometry& field) {
  auto near = [](double a, double b) { return std::abs(a - b) <= 0.1 * b; };
  const FieldGeometry a = ssl_2024::division_a();
  const FieldGeometry b = ssl_2024::division_b();
  if (near(field.length_m, a.length_m) && near(field.width_m, a.width_m)) return FieldKind::kSslDivisionA;
  if (near(field.length_m, b.length_m) && near(field.width_m, b.width_m)) return FieldKind::kSslDivisionB;
  const FieldGeometry j = rcj_2024::soccer_field();
  if (near(field.length_m, j.length_m) && near(field.width_m, j.width_m)) return FieldKind::kRoboCupJunior;
  return FieldKind::kFromLog;
}

namespace {

/// A top-level field of a serialised message: its tag and where its value's bytes lie (a length-delimited
/// field's length included), as offsets into the message.
struct WireField {
  uint32_t tag = 0;
  uint32_t begin = 0, end = 0;
};

}  // namespace

struct MessageDecoder::Impl {
  ::SSL_WrapperPacket wrapper;
  std::vector<RobotDetection> blue_robots;  ///< scan_vision's blue robots, before they follow the yellow ones
  RoboCup2014Legacy::SSL_WrapperPacket legacy_wrapper;
  ::Referee referee;
  /// The last referee packet decoded (see decode_referee): its bytes, its top-level fields and what it decoded
  /// to; `referee_known` false when there is none or the last decode failed.
  std::string referee_bytes;
  std::vector<WireField> referee_fields, referee_next_fields;
  RefereeMessage referee_decoded;
  bool referee_known = false;
  ::TrackerWrapperPacket tracker;
  kickscope::pb::RobotTelemetryPacket telemetry;
};

MessageDecoder::MessageDecoder() : impl_(std::make_unique<Impl>()) {}
MessageDecoder::~MessageDecoder() = default;
MessageDecoder::MessageDecoder(MessageDecoder&&) noexcept = default;
MessageDecoder& MessageDecoder::operator=(MessageDecoder&&) noexcept = default;

namespace {

/// The times, positions, orientations, confidences and velocities of camera and tracker packets must be numbers:
/// one NaN position would turn every estimate it reaches into NaN (and a NaN cannot be stored). ssl-vision and the
/// trackers never send one; a packet that has one is damaged and is rejected whole, like one that does not parse.
Status finite(double v, const char* what) {
  if (std::isfinite(v)) return Ok{};
  return Error{std::string(what) + " is not a finite number (" + std::to_string(v) + ")"};
}

/// A detected ball or robot: position, confidence and the optional height or orientation.
bool detection_is_finite(const Vec2& pos_m, double confidence, const std::optional<double>& extra) {
  return pos_m.allFinite() && std::isfinite(confidence) && (!extra || std::isfinite(*extra));
}

Status check_finite(const DetectionFrame& f) {
  const std::string camera = "detection frame of camera " + std::to_string(f.camera_id) + ": ";
  for (const auto& [v, what] : {std::pair{f.t_capture_s, "t_capture"}, std::pair{f.t_sent_s, "t_sent"}}) {
    if (Status st = finite(v, what); !st) return Error{camera + st.error().message};
  }
  for (size_t i = 0; i < f.balls.size(); ++i) {
    if (!detection_is_finite(f.balls[i].pos_m, f.balls[i].confidence, f.balls[i].z_m)) {
      return Error{camera + "ball " + std::to_string(i) + " has a value that is not a finite number"};
    }
  }
  for (const auto& r : f.robots) {
    if (!detection_is_finite(r.pos_m, r.confidence, r.orientation_rad)) {
      return Error{camera + std::string(to_string(r.team)) + " robot " + (r.id ? std::to_string(*r.id) : "?") +
                   " has a value that is not a finite number"};
    }
  }
  return Ok{};
}

Status check_finite(const TrackedFrame& f) {
  if (Status st = finite(f.t_s, "tracked frame: timestamp"); !st) return st;
  const auto all_finite = [](const auto& v) { return v.allFinite(); };
  for (size_t i = 0; i < f.balls.size(); ++i) {
    const auto& b = f.balls[i];
    if (!all_finite(b.pos_m) || (b.vel_mps && !all_finite(*b.vel_mps))) {
      return Error{"tracked frame: ball " + std::to_string(i) + " has a value that is not a finite number"};
    }
  }
  for (const auto& r : f.robots) {
    if (!all_finite(r.pos_m) || !std::isfinite(r.orientation_rad) || (r.vel_mps && !all_finite(*r.vel_mps)) ||
        (r.vel_angular_radps && !std::isfinite(*r.vel_angular_radps))) {
      return Error{"tracked frame: " + std::string(to_string(r.team)) + " robot " + std::to_string(r.id) +
                   " has a value that is not a finite number"};
    }
  }
  return Ok{};
}

/// The telemetry values the analyses use (time, commanded and estimated velocity, estimated pose): a sample with a
/// value that is not finite rejects its packet, as a bad camera or tracker packet does.
Status check_finite(const std::vector<RobotTelemetry>& samples) {
  for (const auto& o : samples) {
    if (std::isfinite(o.t_s) && o.cmd_local_vel.allFinite() && (!o.est_local_vel || o.est_local_vel->allFinite()) &&
        (!o.est_pose || o.est_pose->allFinite())) {
      continue;  // (the robot's name is built only for a message)
    }
    const std::string robot = "telemetry of " + std::string(to_string(o.team)) + " robot " + std::to_string(o.id);
    if (Status st = finite(o.t_s, (robot + ": t").c_str()); !st) return st;
    return Error{robot + " has a velocity or pose that is not a finite number"};
  }
  return Ok{};
}

}  // namespace

namespace {

bool scan_vision(std::span<const uint8_t> payload, VisionPacket& out, std::vector<RobotDetection>* blue);

/// The detection and geometry of a parsed wrapper (current or 2010 legacy) into out; a detection with a value that
/// is not finite is an error.
template <class Wrapper>
Status vision_from_wrapper(const Wrapper& w, VisionPacket& out) {
  if (w.has_detection()) {
    if (!out.detection) out.detection.emplace();
    detection_from_pb(w.detection(), *out.detection);
    if (Status st = check_finite(*out.detection); !st) return st;
  } else {
    out.detection.reset();
  }
  if (w.has_geometry()) {
    if (!out.geometry) out.geometry.emplace();
    if constexpr (std::is_same_v<Wrapper, ::SSL_WrapperPacket>) {
      geometry_from_pb(w.geometry(), *out.geometry);
    } else {
      legacy_geometry_from_pb(w.geometry(), *out.geometry);
    }
  } else {
    out.geometry.reset();
  }
  return Ok{};
}

}  // namespace

Status MessageDecoder::decode_vision(std::span<const uint8_t> payload, bool legacy, VisionPacket& out) {
  if (!legacy) {
    if (scan_vision(payload, out, &impl_->blue_robots)) return Ok{};
    return decode_vision_parsed(payload, out);
  }
  auto& w = impl_->legacy_wrapper;
  if (auto s = parse(w, payload, "SSL_WrapperPacket (2010 legacy geometry)"); !s) return s;
  if (Status st = vision_from_wrapper(w, out); !st) return st;
  out.source.reset();
  return Ok{};
}

Status MessageDecoder::decode_vision_parsed(std::span<const uint8_t> payload, VisionPacket& out) {
  auto& w = impl_->wrapper;
  if (auto s = parse(w, payload, "SSL_WrapperPacket"); !s) return s;
  if (Status st = vision_from_wrapper(w, out); !st) return st;
  out.source = w.has_source() ? std::optional<int>(w.source()) : std::nullopt;
  return Ok{};
}

namespace {

/// One ball or robot of a detection frame (the message `in` is in) checked as the full parser would judge it,
/// without building it: the wire structure, and the required fields confidence, x, y, pixel_x and pixel_y
/// (1, 3, 4, 6, 7, floats), which SSL_DetectionBall and SSL_DetectionRobot share. False also for what the
/// scan does not take (the full decoder judges those).
bool detection_object_is_valid(WireReader& in) {
  constexpr unsigned kRequired = (1u << 1) | (1u << 3) | (1u << 4) | (1u << 6) | (1u << 7);
  unsigned seen = 0;
  while (!in.at_end()) {
    uint32_t tag = 0;
    if (!in.tag(tag)) return false;
    const uint32_t field = tag >> 3;
    // The fields of a ball or robot are floats and varints: anything else goes to the full decoder.
    if ((tag & 7u) == 5u) {
      if (field < 8) seen |= 1u << field;
      uint32_t bits = 0;
      if (!in.fixed32(bits)) return false;
      if ((bits & 0x7f800000u) == 0x7f800000u) return false;  // NaN or infinite: the full decoder judges it
    } else if ((tag & 7u) == 0u) {
      uint64_t v = 0;
      if (!in.varint(v)) return false;
    } else {
      return false;
    }
  }
  return (seen & kRequired) == kRequired;
}

/// A float field's value, false for NaN and infinities (the full decoder judges those).
bool finite_float(WireReader& in, float& out) {
  uint32_t bits = 0;
  if (!in.fixed32(bits) || (bits & 0x7f800000u) == 0x7f800000u) return false;
  out = std::bit_cast<float>(bits);
  return true;
}

/// One ball (`robot` null) or robot of a detection frame read as the generated parser and detection_from_pb
/// read it: each field by the schema's number and wire type (a field given twice: the last value), the
/// required ones (confidence, x, y, pixel_x, pixel_y) there. False for anything else: an unknown field, a value
/// that is not finite, an id or area beyond 32 bits.
bool detection_object(WireReader& in, BallDetection* ball, RobotDetection* robot) {
  constexpr unsigned kRequired = (1u << 1) | (1u << 3) | (1u << 4) | (1u << 6) | (1u << 7);
  unsigned seen = 0;
  float v[9] = {};
  uint32_t number = 0;  // area or robot_id
  while (!in.at_end()) {
    uint32_t tag = 0;
    if (!in.tag(tag)) return false;
    const uint32_t field = tag >> 3, wire = tag & 7u;
    if (field == 2 && wire == 0) {
      if (!in.uint32(number)) return false;
    } else if (wire == 5 && field >= 1 && field <= (robot != nullptr ? 8u : 7u) && field != 2) {
      if (!finite_float(in, v[field])) return false;
    } else {
      return false;
    }
    seen |= 1u << field;
  }
  if ((seen & kRequired) != kRequired) return false;
  const auto has = [&](uint32_t field) { return (seen >> field & 1u) != 0; };
  if (ball != nullptr) {
    ball->confidence = v[1];
    ball->pos_m = mm_from(v[3], v[4]);
    ball->z_m = has(5) ? std::optional<double>(mm_to_m(v[5])) : std::nullopt;
    ball->area_px = has(2) ? std::optional<uint32_t>(number) : std::nullopt;
    ball->pixel = Vec2(v[6], v[7]);
  } else {
    robot->id = has(2) ? std::optional<uint32_t>(number) : std::nullopt;
    robot->confidence = v[1];
    robot->pos_m = mm_from(v[3], v[4]);
    robot->orientation_rad = has(5) ? std::optional<double>(v[5]) : std::nullopt;
    robot->height_m = has(8) ? std::optional<double>(mm_to_m(v[8])) : std::nullopt;
    robot->pixel = Vec2(v[6], v[7]);
  }
  return true;
}

/// The fields of a detection frame: false for anything the scan does not take. With `blue`, the balls and robots
/// are read into `f` (the blue robots into `blue` first, cleared here, for the caller to append after the
/// yellow ones); without, they are only checked. `seen` gets the bits frame_number, t_capture, t_sent,
/// camera_id (the required fields).
bool detection_frame_fields(WireReader& in, DetectionFrame& f, unsigned& seen, std::vector<RobotDetection>* blue) {
  while (!in.at_end()) {
    uint32_t tag = 0;
    if (!in.tag(tag)) return false;
    const uint32_t field = tag >> 3, wire = tag & 7u;
    bool ok = true;
    if (field == 1 && wire == 0) {
      ok = in.uint32(f.frame_number);
      seen |= 1u;
    } else if ((field == 2 || field == 3 || field == 8) && wire == 1) {
      uint64_t bits = 0;
      ok = in.fixed64(bits);
      const double v = std::bit_cast<double>(bits);
      ok = ok && std::isfinite(v);  // NaN or infinite: the full decoder judges it
      if (field == 2) {
        f.t_capture_s = v;
        seen |= 2u;
      } else if (field == 3) {
        f.t_sent_s = v;
        seen |= 4u;
      } else {
        f.t_capture_camera_s = v;
      }
    } else if (field == 4 && wire == 0) {
      ok = in.uint32(f.camera_id);
      seen |= 8u;
    } else if (field >= 5 && field <= 7 && wire == 2 && blue == nullptr) {
      ok = in.nested([&] { return detection_object_is_valid(in); });
    } else if (field == 5 && wire == 2) {
      ok = in.nested([&] { return detection_object(in, &f.balls.emplace_back(), nullptr); });
    } else if ((field == 6 || field == 7) && wire == 2) {
      RobotDetection& r = field == 6 ? f.robots.emplace_back() : blue->emplace_back();
      r.team = field == 6 ? TeamColor::kYellow : TeamColor::kBlue;
      ok = in.nested([&] { return detection_object(in, nullptr, &r); });
    } else {
      ok = false;  // an unknown field or a wire type we do not expect: let the full parser judge
    }
    if (!ok) return false;
  }
  return true;
}

/// A type-4 packet of the usual shape (a detection frame, a source, no geometry) read from its wire format into
/// `out` as decode_vision_parsed reads it; with `blue` null the frame's balls and robots are checked, not read
/// (the frame-only decode). False for anything else, `out` then perhaps partly written: the packet is left to
/// the generated parser, which also gives the errors (the scan takes only finite values, which pass
/// check_finite).
bool scan_vision(std::span<const uint8_t> payload, VisionPacket& out, std::vector<RobotDetection>* blue) {
  if (payload.size() > static_cast<size_t>(INT32_MAX)) return false;
  WireReader in(payload);
  if (!out.detection) out.detection.emplace();
  DetectionFrame& f = *out.detection;
  f.t_capture_camera_s.reset();
  f.balls.clear();
  f.robots.clear();
  if (blue != nullptr) blue->clear();
  bool have_detection = false;
  unsigned seen = 0;
  std::optional<int> source;
  while (!in.at_end()) {
    uint32_t tag = 0;
    if (!in.tag(tag)) return false;
    if (tag == ((1u << 3) | 2u) && !have_detection) {
      if (!in.nested([&] { return detection_frame_fields(in, f, seen, blue); })) return false;
      have_detection = true;
    } else if (tag == (3u << 3)) {
      uint32_t v = 0;
      if (!in.uint32(v)) return false;
      source = static_cast<int>(v);
    } else {
      return false;  // geometry (or something unexpected): the full decode
    }
  }
  if ((have_detection && seen != 15u) || (source && !::SSL_Source_IsValid(*source))) return false;
  out.geometry.reset();
  if (have_detection) {
    if (blue != nullptr) f.robots.insert(f.robots.end(), blue->begin(), blue->end());
  } else {
    out.detection.reset();
  }
  out.source = source;
  return true;
}

}  // namespace

Status MessageDecoder::decode_vision_frame_only(std::span<const uint8_t> payload, VisionPacket& out) {
  if (scan_vision(payload, out, nullptr)) return Ok{};
  return decode_vision_parsed(payload, out);
}

namespace {

/// The first float or double field of `m` or of a message inside it (walked through protobuf's reflection, so
/// every such field of the referee schema and of its game events, now and as they are added) whose value is not
/// a finite number, as "referee: designated_position.x is not a finite number (nan)", with the names from the
/// .proto and [index] for repeated fields; `prefix` is the name of `m` ("" at the top).
Status check_finite_fields(const google::protobuf::Message& m, const std::string& prefix) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::Reflection* reflection = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(m, &fields);  // the fields that are set
  for (const FieldDescriptor* field : fields) {
    const auto type = field->cpp_type();
    if (type != FieldDescriptor::CPPTYPE_FLOAT && type != FieldDescriptor::CPPTYPE_DOUBLE &&
        type != FieldDescriptor::CPPTYPE_MESSAGE) {
      continue;
    }
    const int n = field->is_repeated() ? reflection->FieldSize(m, field) : 1;
    for (int i = 0; i < n; ++i) {
      const std::string name =
          prefix + field->name() + (field->is_repeated() ? "[" + std::to_string(i) + "]" : std::string());
      if (type == FieldDescriptor::CPPTYPE_MESSAGE) {
        const auto& sub =
            field->is_repeated() ? reflection->GetRepeatedMessage(m, field, i) : reflection->GetMessage(m, field);
        if (Status st = check_finite_fields(sub, name + "."); !st) return st;
        continue;
      }
      double v = 0.0;
      if (type == FieldDescriptor::CPPTYPE_FLOAT) {
        v = field->is_repeated() ? reflection->GetRepeatedFloat(m, field, i) : reflection->GetFloat(m, field);
      } else {
        v = field->is_repeated() ? reflection->GetRepeatedDouble(m, field, i) : reflection->GetDouble(m, field);
      }
      if (Status st = finite(v, name.c_str()); !st) return Error{"referee: " + st.error().message};
    }
  }
  return Ok{};
}

/// Whether every float or double field set in `m` and in the messages inside it is a finite number: the quick
/// test of every referee packet (no names built); check_finite_fields names the first one that is not.
bool all_fields_finite(const google::protobuf::Message& m) {
  using google::protobuf::FieldDescriptor;
  const google::protobuf::Reflection* reflection = m.GetReflection();
  std::vector<const FieldDescriptor*> fields;
  reflection->ListFields(m, &fields);
  for (const FieldDescriptor* field : fields) {
    const int n = field->is_repeated() ? reflection->FieldSize(m, field) : 1;
    for (int i = 0; i < n; ++i) {
      switch (field->cpp_type()) {
        case FieldDescriptor::CPPTYPE_MESSAGE:
          if (!all_fields_finite(field->is_repeated() ? reflection->GetRepeatedMessage(m, field, i)
                                                      : reflection->GetMessage(m, field))) {
            return false;
          }
          break;
        case FieldDescriptor::CPPTYPE_FLOAT:
          if (!std::isfinite(field->is_repeated() ? reflection->GetRepeatedFloat(m, field, i)
                                                  : reflection->GetFloat(m, field))) {
            return false;
          }
          break;
        case FieldDescriptor::CPPTYPE_DOUBLE:
          if (!std::isfinite(field->is_repeated() ? reflection->GetRepeatedDouble(m, field, i)
                                                  : reflection->GetDouble(m, field))) {
            return false;
          }
          break;
        default:
          break;
      }
    }
  }
  return true;
}

/// What wire_values_finite found in a run of bytes.
enum class WireScan : uint8_t {
  kFinite,      ///< a message whose every 32- and 64-bit value (at any depth) is a finite float and double
  kMaybe,       ///< a message with a value that is not (or perhaps is not)
  kNotMessage,  ///< bytes that no protobuf parser reads as a message (a string, or a packed array)
};

/// Whether every float and double anywhere in a message that parsed is finite, read from its wire format: every
/// fixed32 and fixed64 value (the wire types of float and double; of fixed-size integers too, which makes the
/// answer cautious, never wrong) whose bits are not those of a finite number, and every length-delimited field's
/// bytes read as a packed array of either (a packed float field is such a field), give kMaybe; a
/// length-delimited field is also scanned as a message unless it cannot be one. The scan accepts at least what
/// protobuf's parser accepts (tags and varints up to ten bytes, groups whether they balance or not), so a
/// sub-message is never taken for a string.
WireScan wire_values_finite(std::span<const uint8_t> bytes, int depth) {
  const auto finite32 = [](const uint8_t* q) {
    uint32_t bits = 0;
    std::memcpy(&bits, q, 4);
    return (bits & 0x7f800000u) != 0x7f800000u;
  };
  const auto finite64 = [](const uint8_t* q) {
    uint64_t bits = 0;
    std::memcpy(&bits, q, 8);
    return (bits & 0x7ff0000000000000ull) != 0x7ff0000000000000ull;
  };
  if (depth > 100) return WireScan::kMaybe;  // (protobuf's own recursion limit)
  WireReader in(bytes);
  bool maybe = false;
  std::span<const uint8_t> body;
  while (!in.at_end()) {
    uint32_t tag = 0;
    if (!in.tag(tag)) return WireScan::kNotMessage;
    switch (tag & 7u) {
      case 0: {
        uint64_t v = 0;
        if (!in.varint(v)) return WireScan::kNotMessage;
        break;
      }
      case 1: {
        uint64_t bits = 0;
        if (!in.fixed64(bits)) return WireScan::kNotMessage;
        maybe = maybe || (bits & 0x7ff0000000000000ull) == 0x7ff0000000000000ull;
        break;
      }
      case 5: {
        uint32_t bits = 0;
        if (!in.fixed32(bits)) return WireScan::kNotMessage;
        maybe = maybe || (bits & 0x7f800000u) == 0x7f800000u;
        break;
      }
      case 2: {
        if (!in.bytes(body)) return WireScan::kNotMessage;
        if (body.size() % 4 == 0) {
          for (size_t q = 0; q < body.size(); q += 4) maybe = maybe || !finite32(body.data() + q);
        }
        if (body.size() % 8 == 0) {
          for (size_t q = 0; q < body.size(); q += 8) maybe = maybe || !finite64(body.data() + q);
        }
        if (maybe) break;
        if (wire_values_finite(body, depth + 1) == WireScan::kMaybe) maybe = true;
        break;
      }
      case 3:
      case 4:
        break;  // a group's start and end: its fields are scanned as if they were the message's
      default:
        return WireScan::kNotMessage;
    }
  }
  return maybe ? WireScan::kMaybe : WireScan::kFinite;
}

}  // namespace

namespace {

/// The top-level fields of `bytes` into `out`; false for a group, a wire type protobuf does not have, a field
/// number 0 or bytes that end inside a field.
bool split_fields(std::span<const uint8_t> bytes, std::vector<WireField>& out) {
  out.clear();
  WireReader in(bytes);
  while (!in.at_end()) {
    WireField f;
    if (!in.tag(f.tag)) return false;
    f.begin = static_cast<uint32_t>(in.position());
    uint64_t v = 0;
    uint32_t v32 = 0;
    std::span<const uint8_t> body;
    bool ok = false;
    switch (f.tag & 7u) {
      case 0:
        ok = in.varint(v);
        break;
      case 1:
        ok = in.fixed64(v);
        break;
      case 2:
        ok = in.bytes(body);
        break;
      case 5:
        ok = in.fixed32(v32);
        break;
      default:
        break;
    }
    if (!ok) return false;
    f.end = static_cast<uint32_t>(in.position());
    out.push_back(f);
  }
  return true;
}

/// The referee's clock fields, which are all that changes from one packet to the next most of the time:
/// packet_timestamp (1, uint64), stage_time_left (3, sint64) and current_action_time_remaining (15, int64), as
/// varint tags.
constexpr uint32_t kPacketTimestampTag = 1u << 3, kStageTimeLeftTag = 3u << 3, kActionTimeTag = 15u << 3;

/// A clock field's value as protobuf's parser reads it (CodedInputStream, through WireReader), or nullopt unless
/// the field's bytes are exactly one varint that drops no bits (a 10th byte of 0 or 1; readers may differ on more).
std::optional<uint64_t> field_varint(std::span<const uint8_t> b) {
  if (b.size() == 10 && b[9] > 1u) return std::nullopt;
  WireReader in(b);
  uint64_t v = 0;
  if (!in.varint(v) || !in.at_end()) return std::nullopt;
  return v;
}

/// `decoded` (what `old_bytes` decoded to, fields `old_fields`) made into what `bytes` (fields `fields`) decodes
/// to, when the two differ only in the values of the clock fields, each given once: the same fields in the same
/// order, every other field's bytes identical. Then the generated parser would read the same message but for
/// those three integers (no float differs, so the finite check answers as before), and referee_from_pb would
/// convert them as done here. False (and `decoded` unchanged) otherwise.
bool repeat_referee(std::span<const uint8_t> bytes, const std::vector<WireField>& fields, const std::string& old_bytes,
                    const std::vector<WireField>& old_fields, RefereeMessage& decoded) {
  if (fields.size() != old_fields.size()) return false;
  std::optional<uint64_t> clock[3];
  for (size_t i = 0; i < fields.size(); ++i) {
    const WireField& f = fields[i];
    const WireField& o = old_fields[i];
    if (f.tag != o.tag) return false;
    const int k = f.tag == kPacketTimestampTag ? 0 : f.tag == kStageTimeLeftTag ? 1 : f.tag == kActionTimeTag ? 2 : -1;
    if (k >= 0) {
      if (clock[k]) return false;  // given twice: the parser takes the last one; not worth the care
      clock[k] = field_varint(bytes.subspan(f.begin, f.end - f.begin));
      if (!clock[k]) return false;
      continue;
    }
    if (f.end - f.begin != o.end - o.begin ||
        std::memcmp(bytes.data() + f.begin, old_bytes.data() + o.begin, f.end - f.begin) != 0) {
      return false;
    }
  }
  if (clock[0]) decoded.packet_t_s = referee_packet_t_s(*clock[0]);
  if (clock[1]) {
    const uint64_t z = *clock[1];
    decoded.stage_time_left_s = referee_time_s(google::protobuf::internal::WireFormatLite::ZigZagDecode64(z));
  }
  if (clock[2]) decoded.current_action_time_remaining_s = referee_time_s(static_cast<int64_t>(*clock[2]));
  return true;
}

}  // namespace

Status MessageDecoder::decode_referee(std::span<const uint8_t> payload, RefereeMessage& out) {
  // A packet that repeats the last one but for the clock is made from that one's decoding (repeat_referee); the
  // others are parsed in full.
  Impl& m = *impl_;
  const bool split = payload.size() <= static_cast<size_t>(INT32_MAX) && split_fields(payload, m.referee_next_fields);
  if (split && m.referee_known &&
      repeat_referee(payload, m.referee_next_fields, m.referee_bytes, m.referee_fields, m.referee_decoded)) {
    out = m.referee_decoded;
    m.referee_bytes.assign(reinterpret_cast<const char*>(payload.data()), payload.size());
    std::swap(m.referee_fields, m.referee_next_fields);
    return Ok{};
  }
  m.referee_known = false;
  if (Status st = decode_referee_in_full(payload, out); !st) return st;
  if (split) {
    m.referee_decoded = out;
    m.referee_bytes.assign(reinterpret_cast<const char*>(payload.data()), payload.size());
    std::swap(m.referee_fields, m.referee_next_fields);
    m.referee_known = true;
  }
  return Ok{};
}

Status MessageDecoder::decode_referee_in_full(std::span<const uint8_t> payload, RefereeMessage& out) {
  if (auto s = parse(impl_->referee, payload, "Referee"); !s) return s;
  // A ball placement position, a game event's location or any other float that is not a number would reach the
  // statistics and the stored rows as a camera packet's would: such a packet is rejected whole, like those. The
  // wire scan answers for almost every packet; reflection decides when it cannot.
  const bool scan_finite =
      payload.size() <= static_cast<size_t>(INT32_MAX) && wire_values_finite(payload, 0) == WireScan::kFinite;
  if (!scan_finite && !all_fields_finite(impl_->referee)) {
    if (Status st = check_finite_fields(impl_->referee, ""); !st) return st;
  }
  referee_from_pb(impl_->referee, out);
  return Ok{};
}

namespace {

/// A scan of a tracker packet's wire format straight into a TrackedFrame, for the packets a tracker sends: every
/// field at most once (a repeated one in order), with the wire type of the schema, and nothing the scan does not
/// know. On such a packet it gives exactly what the generated parser and tracker_from_pb give; on anything else
/// (a field twice, an unknown field, a kicked ball, packed capabilities, an enum or uint32 value outside the
/// schema's range, a string that is not plain ASCII, a missing required field, a truncated message) it says
/// false, having perhaps written part of `out`, and the caller decodes the packet with the generated parser
/// instead, which also gives the errors. (Unlike that parser it builds no nested message objects: the tracker's
/// 24 nested messages per robot-and-ball frame were most of its cost.)
class TrackerScan {
 public:
  explicit TrackerScan(std::span<const uint8_t> payload) : in_(payload) {}

  bool frame(TrackedFrame& out) {
    bool uuid = false, source = false, frame = false;
    while (!in_.at_end()) {
      uint32_t tag = 0;
      if (!read_tag(tag)) return false;
      if (tag == Tag(1, kLen) && !uuid) {
        if (!ascii(out.uuid)) return false;
        uuid = true;
      } else if (tag == Tag(2, kLen) && !source) {
        if (!out.source_name) out.source_name.emplace();
        if (!ascii(*out.source_name)) return false;
        source = true;
      } else if (tag == Tag(3, kLen) && !frame) {
        if (!nested([&] { return tracked_frame(out); })) return false;
        frame = true;
      } else {
        return false;
      }
    }
    if (!source) out.source_name.reset();
    return uuid && frame;
  }

 private:
  enum Wire : uint32_t { kVarint = 0, kFixed64 = 1, kLen = 2, kFixed32 = 5 };
  static constexpr uint32_t Tag(uint32_t field, Wire wire) { return (field << 3) | wire; }

  bool read_tag(uint32_t& tag) { return in_.tag(tag); }
  bool varint(uint64_t& v) { return in_.varint(v); }
  bool uint32(uint32_t& out) { return in_.uint32(out); }
  template <class Body>
  bool nested(Body&& body) {
    return in_.nested(std::forward<Body>(body));
  }
  bool ascii(std::string& out) {
    return in_.bytes(out) &&
           std::all_of(out.begin(), out.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80u; });
  }
  bool read_float(double& out) {
    uint32_t bits = 0;
    if (!in_.fixed32(bits)) return false;
    out = static_cast<double>(std::bit_cast<float>(bits));
    return true;
  }
  /// Vector2 (n = 2) or Vector3 (n = 3): every coordinate once.
  template <int n>
  bool vector(Eigen::Matrix<double, n, 1>& out) {
    return nested([&] {
      unsigned seen = 0;
      while (!in_.at_end()) {
        uint32_t tag = 0;
        if (!read_tag(tag) || (tag & 7u) != kFixed32) return false;
        const uint32_t field = tag >> 3;
        if (field < 1 || field > n || (seen >> field & 1u)) return false;
        seen |= 1u << field;
        if (!read_float(out(static_cast<Eigen::Index>(field) - 1))) return false;
      }
      return seen == (2u << n) - 2u;
    });
  }
  bool ball(TrackedBall& b) {
    b.vel_mps.reset();
    b.visibility.reset();
    bool pos = false;
    while (!in_.at_end()) {
      uint32_t tag = 0;
      if (!read_tag(tag)) return false;
      if (tag == Tag(1, kLen) && !pos) {
        if (!vector<3>(b.pos_m)) return false;
        pos = true;
      } else if (tag == Tag(2, kLen) && !b.vel_mps) {
        if (!vector<3>(b.vel_mps.emplace())) return false;
      } else if (tag == Tag(3, kFixed32) && !b.visibility) {
        if (!read_float(b.visibility.emplace())) return false;
      } else {
        return false;
      }
    }
    return pos;
  }
  bool robot_id(TrackedRobot& r) {
    return nested([&] {
      bool id = false, team = false;
      r.id = 0;
      r.team = TeamColor::kUnknown;
      while (!in_.at_end()) {
        uint32_t tag = 0;
        if (!read_tag(tag)) return false;
        if (tag == Tag(1, kVarint) && !id) {
          if (!uint32(r.id)) return false;
          id = true;
        } else if (tag == Tag(2, kVarint) && !team) {
          uint64_t v = 0;
          if (!varint(v) || v > 2) return false;  // Team: UNKNOWN 0, YELLOW 1, BLUE 2
          r.team = team_from_pb(static_cast<int>(v));
          team = true;
        } else {
          return false;
        }
      }
      return true;
    });
  }
  bool robot(TrackedRobot& r) {
    r.vel_mps.reset();
    r.vel_angular_radps.reset();
    r.visibility.reset();
    bool id = false, pos = false, orientation = false;
    while (!in_.at_end()) {
      uint32_t tag = 0;
      if (!read_tag(tag)) return false;
      if (tag == Tag(1, kLen) && !id) {
        if (!robot_id(r)) return false;
        id = true;
      } else if (tag == Tag(2, kLen) && !pos) {
        if (!vector<2>(r.pos_m)) return false;
        pos = true;
      } else if (tag == Tag(3, kFixed32) && !orientation) {
        if (!read_float(r.orientation_rad)) return false;
        orientation = true;
      } else if (tag == Tag(4, kLen) && !r.vel_mps) {
        if (!vector<2>(r.vel_mps.emplace())) return false;
      } else if (tag == Tag(5, kFixed32) && !r.vel_angular_radps) {
        if (!read_float(r.vel_angular_radps.emplace())) return false;
      } else if (tag == Tag(6, kFixed32) && !r.visibility) {
        if (!read_float(r.visibility.emplace())) return false;
      } else {
        return false;
      }
    }
    return id && pos && orientation;
  }
  bool tracked_frame(TrackedFrame& f) {
    bool number = false, timestamp = false;
    size_t balls = 0, robots = 0;  // (repeated fields in the order of their own elements, as protobuf appends)
    f.capabilities.clear();
    while (!in_.at_end()) {
      uint32_t tag = 0;
      if (!read_tag(tag)) return false;
      if (tag == Tag(1, kVarint) && !number) {
        if (!uint32(f.frame_number)) return false;
        number = true;
      } else if (tag == Tag(2, kFixed64) && !timestamp) {
        uint64_t bits = 0;
        if (!in_.fixed64(bits)) return false;
        f.t_s = std::bit_cast<double>(bits);
        timestamp = true;
      } else if (tag == Tag(3, kLen)) {
        if (balls == f.balls.size()) f.balls.emplace_back();
        if (!nested([&] { return ball(f.balls[balls]); })) return false;
        ++balls;
      } else if (tag == Tag(4, kLen)) {
        if (robots == f.robots.size()) f.robots.emplace_back();
        if (!nested([&] { return robot(f.robots[robots]); })) return false;
        ++robots;
      } else if (tag == Tag(6, kVarint)) {
        uint64_t v = 0;
        if (!varint(v) || v > 3) return false;  // Capability: 0..3
        f.capabilities.push_back(static_cast<int>(v));
      } else {
        return false;
      }
    }
    f.balls.resize(balls);
    f.robots.resize(robots);
    f.kicked_ball.reset();
    return number && timestamp;
  }

  WireReader in_;
};

}  // namespace

Status MessageDecoder::decode_tracker(std::span<const uint8_t> payload, TrackedFrame& out) {
  if (payload.size() <= static_cast<size_t>(INT32_MAX) && TrackerScan(payload).frame(out)) return check_finite(out);
  return decode_tracker_parsed(payload, out);
}

Status MessageDecoder::decode_tracker_parsed(std::span<const uint8_t> payload, TrackedFrame& out) {
  if (auto s = parse(impl_->tracker, payload, "TrackerWrapperPacket"); !s) return s;
  tracker_from_pb(impl_->tracker, out);
  return check_finite(out);
}

Status MessageDecoder::decode_telemetry(std::span<const uint8_t> payload, std::vector<RobotTelemetry>& out) {
  auto& p = impl_->telemetry;
  if (auto s = parse(p, payload, "kickscope RobotTelemetryPacket"); !s) return s;
  out.resize(static_cast<size_t>(p.samples_size()));
  for (int i = 0; i < p.samples_size(); ++i) {
    const auto& s = p.samples(i);
    auto& o = out[static_cast<size_t>(i)];
    o = RobotTelemetry{};
    o.t_s = s.t();
    o.team = team_from_pb(static_cast<int>(s.team()));
    o.id = s.robot_id();
    o.cmd_local_vel = Vec3(s.cmd_vx(), s.cmd_vy(), s.cmd_omega());
    o.cmd_kick_speed_mps = s.cmd_kick_speed();
    o.cmd_chip = s.cmd_chip();
    o.cmd_dribbler_rpm = s.cmd_dribbler_rpm();
    o.num_wheels = std::min(s.wheel_speed_size(), kMaxWheels);
    for (int w = 0; w < o.num_wheels; ++w) o.wheel_speed_radps[static_cast<size_t>(w)] = s.wheel_speed(w);
    o.gyro_z_radps = s.gyro_z();
    o.accel_local_mps2 = Vec2(s.accel_x(), s.accel_y());
    if (s.has_est_vx() && s.has_est_vy() && s.has_est_omega()) {
      o.est_local_vel = Vec3(s.est_vx(), s.est_vy(), s.est_omega());
    }
    o.battery_v = s.battery_v();
    o.status = static_cast<RobotStatus>(std::min<uint32_t>(s.status(), 3));
    if (s.has_est_x() && s.has_est_y() && s.has_est_heading()) {
      o.est_pose = Vec3(s.est_x(), s.est_y(), s.est_heading());
    }
  }
  return check_finite(out);
}

namespace {

/// Fills a message built on an arena whose first block is on the stack and serialises it: encoding a packet
/// allocates nothing but its output string (larger packets take further arena blocks from the heap).
template <class Message, class Fill>
std::string encode_on_arena(Fill&& fill) {
  alignas(16) char block[32768];
  google::protobuf::ArenaOptions options;
  options.initial_block = block;
  options.initial_block_size = sizeof block;
  google::protobuf::Arena arena(options);
  Message* m = google::protobuf::Arena::CreateMessage<Message>(&arena);
  fill(*m);
  return m->SerializeAsString();
}

void vision_to_pb(const VisionPacket& packet, ::SSL_WrapperPacket& w) {
  if (packet.detection) detection_to_pb(*packet.detection, w.mutable_detection());
  if (packet.geometry) geometry_to_pb(*packet.geometry, w.mutable_geometry());
  if (packet.source && ::SSL_Source_IsValid(*packet.source)) w.set_source(static_cast<::SSL_Source>(*packet.source));
}

void legacy_vision_to_pb(const VisionPacket& packet, RoboCup2014Legacy::SSL_WrapperPacket& w) {
  if (packet.detection) detection_to_pb(*packet.detection, w.mutable_detection());
  if (packet.geometry) legacy_geometry_to_pb(*packet.geometry, w.mutable_geometry());
}

void telemetry_to_pb(std::span<const RobotTelemetry> samples, kickscope::pb::RobotTelemetryPacket& p) {
  p.mutable_samples()->Reserve(static_cast<int>(samples.size()));
  for (const auto& s : samples) {
    auto* o = p.add_samples();
    o->set_t(s.t_s);
    o->set_team(static_cast<uint32_t>(s.team));
    o->set_robot_id(s.id);
    o->set_cmd_vx(static_cast<float>(s.cmd_local_vel.x()));
    o->set_cmd_vy(static_cast<float>(s.cmd_local_vel.y()));
    o->set_cmd_omega(static_cast<float>(s.cmd_local_vel.z()));
    o->set_cmd_kick_speed(static_cast<float>(s.cmd_kick_speed_mps));
    o->set_cmd_chip(s.cmd_chip);
    o->set_cmd_dribbler_rpm(static_cast<float>(s.cmd_dribbler_rpm));
    o->mutable_wheel_speed()->Reserve(std::min(s.num_wheels, kMaxWheels));
    for (int w = 0; w < std::min(s.num_wheels, kMaxWheels); ++w) {
      o->add_wheel_speed(static_cast<float>(s.wheel_speed_radps[static_cast<size_t>(w)]));
    }
    o->set_gyro_z(static_cast<float>(s.gyro_z_radps));
    o->set_accel_x(static_cast<float>(s.accel_local_mps2.x()));
    o->set_accel_y(static_cast<float>(s.accel_local_mps2.y()));
    if (s.est_local_vel) {
      o->set_est_vx(static_cast<float>(s.est_local_vel->x()));
      o->set_est_vy(static_cast<float>(s.est_local_vel->y()));
      o->set_est_omega(static_cast<float>(s.est_local_vel->z()));
    }
    o->set_battery_v(static_cast<float>(s.battery_v));
    o->set_status(static_cast<uint32_t>(s.status));
    if (s.est_pose) {
      o->set_est_x(static_cast<float>(s.est_pose->x()));
      o->set_est_y(static_cast<float>(s.est_pose->y()));
      o->set_est_heading(static_cast<float>(s.est_pose->z()));
    }
  }
}

}  // namespace

std::string encode_vision(const VisionPacket& packet, bool legacy) {
  if (legacy) {
    return encode_on_arena<RoboCup2014Legacy::SSL_WrapperPacket>([&](auto& w) { legacy_vision_to_pb(packet, w); });
  }
  return encode_on_arena<::SSL_WrapperPacket>([&](::SSL_WrapperPacket& w) { vision_to_pb(packet, w); });
}

std::string encode_referee(const RefereeMessage& m) {
  return encode_on_arena<::Referee>([&](::Referee& r) {
    r.set_packet_timestamp(static_cast<uint64_t>(s_to_us(m.packet_t_s)));
    r.set_stage(static_cast<::Referee::Stage>(m.stage));
    if (m.stage_time_left_s) r.set_stage_time_left(s_to_us(*m.stage_time_left_s));
    r.set_command(static_cast<::Referee::Command>(m.command));
    r.set_command_counter(m.command_counter);
    r.set_command_timestamp(static_cast<uint64_t>(s_to_us(m.command_t_s)));
    team_to_pb(m.yellow, r.mutable_yellow());
    team_to_pb(m.blue, r.mutable_blue());
    if (m.designated_position_m) {
      r.mutable_designated_position()->set_x(f_mm(m.designated_position_m->x()));
      r.mutable_designated_position()->set_y(f_mm(m.designated_position_m->y()));
    }
    if (m.blue_team_on_positive_half) r.set_blue_team_on_positive_half(*m.blue_team_on_positive_half);
    if (m.next_command) r.set_next_command(static_cast<::Referee::Command>(*m.next_command));
    if (m.current_action_time_remaining_s)
      r.set_current_action_time_remaining(s_to_us(*m.current_action_time_remaining_s));
    for (const auto& e : m.game_events) game_event_to_pb(e, r.add_game_events());
    if (m.source_identifier) r.set_source_identifier(*m.source_identifier);
    if (m.match_type && ::MatchType_IsValid(*m.match_type)) r.set_match_type(static_cast<::MatchType>(*m.match_type));
    if (m.status_message) r.set_status_message(*m.status_message);
  });
}

std::string encode_tracker(const TrackedFrame& t) {
  return encode_on_arena<::TrackerWrapperPacket>([&](::TrackerWrapperPacket& w) {
    w.set_uuid(t.uuid);
    if (t.source_name) w.set_source_name(*t.source_name);
    auto* f = w.mutable_tracked_frame();
    f->set_frame_number(t.frame_number);
    f->set_timestamp(t.t_s);
    for (const auto& b : t.balls) {
      auto* o = f->add_balls();
      m_to(b.pos_m, o->mutable_pos());
      if (b.vel_mps) m_to(*b.vel_mps, o->mutable_vel());
      if (b.visibility) o->set_visibility(static_cast<float>(*b.visibility));
    }
    for (const auto& r : t.robots) {
      auto* o = f->add_robots();
      o->mutable_robot_id()->set_id(r.id);
      o->mutable_robot_id()->set_team(team_to_pb(r.team));
      m_to(r.pos_m, o->mutable_pos());
      o->set_orientation(static_cast<float>(r.orientation_rad));
      if (r.vel_mps) m_to(*r.vel_mps, o->mutable_vel());
      if (r.vel_angular_radps) o->set_vel_angular(static_cast<float>(*r.vel_angular_radps));
      if (r.visibility) o->set_visibility(static_cast<float>(*r.visibility));
    }
    if (t.kicked_ball) {
      const auto& k = *t.kicked_ball;
      auto* o = f->mutable_kicked_ball();
      m_to(k.pos_m, o->mutable_pos());
      m_to(k.vel_mps, o->mutable_vel());
      o->set_start_timestamp(k.start_t_s);
      if (k.stop_t_s) o->set_stop_timestamp(*k.stop_t_s);
      if (k.stop_pos_m) m_to(*k.stop_pos_m, o->mutable_stop_pos());
      if (k.robot_team) o->mutable_robot_id()->set_team(team_to_pb(*k.robot_team));
      if (k.robot_id) o->mutable_robot_id()->set_id(*k.robot_id);
    }
    for (int c : t.capabilities) {
      if (::Capability_IsValid(c)) f->add_capabilities(static_cast<::Capability>(c));
    }
  });
}

std::string encode_telemetry(std::span<const RobotTelemetry> samples) {
  return encode_on_arena<kickscope::pb::RobotTelemetryPacket>(
      [&](kickscope::pb::RobotTelemetryPacket& p) { telemetry_to_pb(samples, p); });
}

struct MessageEncoder::Impl {
  ::SSL_WrapperPacket wrapper;
  kickscope::pb::RobotTelemetryPacket telemetry;
};

MessageEncoder::MessageEncoder() : impl_(std::make_unique<Impl>()) {}
MessageEncoder::~MessageEncoder() = default;
MessageEncoder::MessageEncoder(MessageEncoder&&) noexcept = default;
MessageEncoder& MessageEncoder::operator=(MessageEncoder&&) noexcept = default;

std::string MessageEncoder::vision(const VisionPacket& packet) {
  impl_->wrapper.Clear();
  vision_to_pb(packet, impl_->wrapper);
  return impl_->wrapper.SerializeAsString();
}

std::string MessageEncoder::telemetry(std::span<const RobotTelemetry> samples) {
  impl_->telemetry.Clear();
  telemetry_to_pb(samples, impl_->telemetry);
  return impl_->telemetry.SerializeAsString();
}

}  // namespace kickscope::ssl_log
