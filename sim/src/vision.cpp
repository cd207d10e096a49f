// Simulated SSL-Vision cameras and the geometry packet.
#include "kickscope/sim/vision.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "kickscope/core/units.h"

namespace kickscope::sim {

namespace {

constexpr double kImageWidthPx = 1280.0;
constexpr double kImageHeightPx = 1024.0;

Vec2 to_pixel(const Camera& cam, const Vec2& p_m) {
  const CameraCalibration& c = cam.calibration;
  const Vec3 centre = c.derived_camera_world_t_m.value_or(Vec3::Zero());
  // Pinhole looking straight down, no distortion; image y grows towards -y of the field.
  const double u = c.principal_point_x + c.focal_length * (p_m.x() - centre.x()) / centre.z();
  const double v = c.principal_point_y - c.focal_length * (p_m.y() - centre.y()) / centre.z();
  return Vec2(u, v);
}

}  // namespace

std::vector<Camera> make_cameras(const FieldGeometry& field, double overlap_m) {
  std::vector<Camera> cams;
  const Rect all = field.wall_area();
  const double h = field.kind == FieldKind::kSslDivisionA ? 6.0 : 4.0;
  const double o = 0.5 * overlap_m;
  std::vector<Rect> views;
  if (field.kind == FieldKind::kSslDivisionA) {
    // Quadrants, numbered like ssl-vision: 0 (-x,-y), 1 (+x,-y), 2 (+x,+y), 3 (-x,+y).
    views.push_back({Vec2(all.min_m.x(), all.min_m.y()), Vec2(o, o)});
    views.push_back({Vec2(-o, all.min_m.y()), Vec2(all.max_m.x(), o)});
    views.push_back({Vec2(-o, -o), Vec2(all.max_m.x(), all.max_m.y())});
    views.push_back({Vec2(all.min_m.x(), -o), Vec2(o, all.max_m.y())});
  } else {
    views.push_back({Vec2(all.min_m.x(), all.min_m.y()), Vec2(o, all.max_m.y())});
    views.push_back({Vec2(-o, all.min_m.y()), Vec2(all.max_m.x(), all.max_m.y())});
  }
  for (size_t i = 0; i < views.size(); ++i) {
    Camera cam;
    cam.id = static_cast<uint32_t>(i);
    cam.view_m = views[i];
    cam.offset_s = 0.0013 * static_cast<double>(i);
    cam.frame_number = 100000u * static_cast<uint32_t>(i + 1);
    const Vec2 centre = 0.5 * (views[i].min_m + views[i].max_m);
    const Vec2 half = 0.5 * (views[i].max_m - views[i].min_m);
    CameraCalibration& c = cam.calibration;
    c.camera_id = cam.id;
    c.focal_length = std::min(0.5 * kImageWidthPx / half.x(), 0.5 * kImageHeightPx / half.y()) * h;
    c.principal_point_x = 0.5 * kImageWidthPx;
    c.principal_point_y = 0.5 * kImageHeightPx;
    c.distortion = 0.0;
    // Rotation by 180 degrees about the x axis (camera z looks down); quaternion (x, y, z, w).
    c.q0 = 1.0;
    c.q1 = 0.0;
    c.q2 = 0.0;
    c.q3 = 0.0;
    c.t_m = Vec3(-centre.x(), centre.y(), h);
    c.derived_camera_world_t_m = Vec3(centre.x(), centre.y(), h);
    c.pixel_image_width = static_cast<uint32_t>(kImageWidthPx);
    c.pixel_image_height = static_cast<uint32_t>(kImageHeightPx);
    cams.push_back(cam);
  }
  return cams;
}

Vec2 seen_on_ground(const Camera& camera, const Vec2& pos_m, double z_m) {
  if (z_m <= 0.0) return pos_m;
  const Vec3 cam = camera.calibration.derived_camera_world_t_m.value_or(Vec3::Zero());
  const double h = cam.z();
  if (h <= 0.0) return pos_m;
  const double z = std::min(z_m, 0.99 * h);
  const Vec2 c(cam.x(), cam.y());
  return c + (pos_m - c) * (h / (h - z));
}

DetectionFrame detect(Camera& camera, double t_capture_s, double processing_s, const BallState& ball,
                      const std::vector<VisionRobot>& robots, const VisionNoise& noise, Rng& rng) {
  DetectionFrame f;
  f.camera_id = camera.id;
  f.frame_number = camera.frame_number++;
  f.t_capture_s = t_capture_s;
  f.t_sent_s = t_capture_s + processing_s;
  f.t_capture_camera_s = t_capture_s;
  f.balls.reserve(2);
  f.robots.reserve(robots.size());
  const Vec2 seen = seen_on_ground(camera, ball.pos_m, ball.z_m);
  if (camera.view_m.contains(seen) && !rng.chance(noise.miss_rate)) {
    BallDetection b;
    b.pos_m = Vec2(rng.normal(seen.x(), noise.position_sigma_m), rng.normal(seen.y(), noise.position_sigma_m));
    b.confidence = rng.uniform(0.85, 1.0);
    b.area_px = 60u + rng.below(20);
    b.pixel = to_pixel(camera, b.pos_m);
    f.balls.push_back(b);
  }
  if (rng.chance(noise.false_ball_rate)) {
    BallDetection b;
    b.pos_m = Vec2(rng.uniform(camera.view_m.min_m.x(), camera.view_m.max_m.x()),
                   rng.uniform(camera.view_m.min_m.y(), camera.view_m.max_m.y()));
    b.confidence = rng.uniform(0.05, 0.3);
    b.area_px = 5u + rng.below(10);
    b.pixel = to_pixel(camera, b.pos_m);
    f.balls.push_back(b);
  }
  for (TeamColor team : {TeamColor::kYellow, TeamColor::kBlue}) {
    for (const VisionRobot& r : robots) {
      if (r.team != team || !camera.view_m.contains(r.pos_m) || rng.chance(noise.miss_rate)) continue;
      RobotDetection d;
      d.team = team;
      d.id = r.id;
      d.confidence = rng.uniform(0.9, 1.0);
      d.pos_m = Vec2(rng.normal(r.pos_m.x(), noise.position_sigma_m), rng.normal(r.pos_m.y(), noise.position_sigma_m));
      d.orientation_rad = wrap_angle(rng.normal(r.theta_rad, noise.orientation_sigma_rad));
      d.height_m = 0.15;
      d.pixel = to_pixel(camera, d.pos_m);
      f.robots.push_back(d);
    }
  }
  return f;
}

GeometryPacket geometry_packet(const FieldGeometry& field, const std::vector<Camera>& cameras, const BallParams& ball) {
  GeometryPacket g;
  g.field = field;
  const double hl = field.half_length();
  const double hw = field.half_width();
  const double dd = field.defense_depth_m;
  const double dw = 0.5 * field.defense_width_m;
  const double t = field.line_width_m;
  auto line = [&](std::string name, Vec2 a, Vec2 b, int shape) {
    g.lines.push_back(FieldLine{std::move(name), a, b, t, shape});
  };
  // Names and shape types (ssl_vision_geometry.proto SSL_FieldShapeType) as ssl-vision sends them.
  line("TopTouchLine", Vec2(-hl, hw), Vec2(hl, hw), 1);
  line("BottomTouchLine", Vec2(-hl, -hw), Vec2(hl, -hw), 2);
  line("LeftGoalLine", Vec2(-hl, -hw), Vec2(-hl, hw), 3);
  line("RightGoalLine", Vec2(hl, -hw), Vec2(hl, hw), 4);
  const bool rcj = field.kind == FieldKind::kRoboCupJunior;  // no halfway line, no chip kicks
  if (!rcj) {
    line("HalfwayLine", Vec2(0, -hw), Vec2(0, hw), 5);
    line("CenterLine", Vec2(-hl, 0), Vec2(hl, 0), 6);
  }
  line("LeftPenaltyStretch", Vec2(-hl + dd, -dw), Vec2(-hl + dd, dw), 7);
  line("RightPenaltyStretch", Vec2(hl - dd, -dw), Vec2(hl - dd, dw), 8);
  line("LeftFieldLeftPenaltyStretch", Vec2(-hl, -dw), Vec2(-hl + dd, -dw), 9);
  line("LeftFieldRightPenaltyStretch", Vec2(-hl, dw), Vec2(-hl + dd, dw), 10);
  line("RightFieldLeftPenaltyStretch", Vec2(hl, -dw), Vec2(hl - dd, -dw), 11);
  line("RightFieldRightPenaltyStretch", Vec2(hl, dw), Vec2(hl - dd, dw), 12);
  g.arcs.push_back(FieldArc{"CenterCircle", Vec2::Zero(), field.center_circle_radius_m, 0.0, 2.0 * kPi, t, 13});
  for (const Camera& c : cameras) g.calibrations.push_back(c.calibration);
  g.ball_model = BallModel{-ball.acc_slide_mps2, -ball.acc_roll_mps2, ball.k_switch};
  if (!rcj) g.chip_model = ChipModel{ball.chip_damping_xy, ball.chip_damping_xy, ball.chip_damping_z};
  return g;
}

}  // namespace kickscope::sim
