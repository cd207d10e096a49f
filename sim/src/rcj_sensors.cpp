// Simulated RoboCupJunior sensors: sonar cone casting, compass, camera projection, line modules (see rcj_sensors.h).
#include "kickscope/sim/rcj_sensors.h"

#include <algorithm>
#include <cmath>

namespace kickscope::sim {

namespace {

/// Smallest t >= 0 with origin + t u on segment ab.
std::optional<double> ray_segment(const Vec2& o, const Vec2& u, const SonarSegment& s) {
  const Vec2 e = s.b_m - s.a_m;
  const double den = u.x() * e.y() - u.y() * e.x();
  if (std::abs(den) < 1e-12) return std::nullopt;
  const Vec2 w = s.a_m - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / den;
  const double k = (w.x() * u.y() - w.y() * u.x()) / den;
  if (t < 0.0 || k < 0.0 || k > 1.0) return std::nullopt;
  return t;
}

/// Smallest t >= 0 with origin + t u inside the circle (0 when the origin is inside).
std::optional<double> ray_circle(const Vec2& o, const Vec2& u, const SonarCircle& c) {
  const Vec2 m = o - c.center_m;
  const double b = m.dot(u);
  const double cc = m.squaredNorm() - c.radius_m * c.radius_m;
  if (cc <= 0.0) return 0.0;
  if (b > 0.0) return std::nullopt;
  const double disc = b * b - cc;
  if (disc < 0.0) return std::nullopt;
  return -b - std::sqrt(disc);
}

bool in_cone(const Vec2& o, const Vec2& axis, double cos_half, const Vec2& q) {
  const Vec2 d = q - o;
  const double n = d.norm();
  if (n < 1e-12) return true;
  return d.dot(axis) >= cos_half * n;
}

void keep_min(std::optional<double>& best, std::optional<double> v) {
  if (v && (!best || *v < *best)) best = v;
}

}  // namespace

std::vector<SonarSegment> rcj_sonar_faces(const std::vector<WallSegment>& walls) {
  std::vector<SonarSegment> faces;
  for (const WallSegment& w : walls) {
    if (w.half_thickness_m == 0.0) {
      faces.push_back({w.a_m, w.b_m});
      continue;
    }
    const Vec2 d = (w.b_m - w.a_m).normalized();
    const Vec2 n = Vec2(-d.y(), d.x()) * w.half_thickness_m;
    const Vec2 a = w.a_m - d * w.half_thickness_m;
    const Vec2 b = w.b_m + d * w.half_thickness_m;
    faces.push_back({a + n, b + n});
    faces.push_back({b + n, b - n});
    faces.push_back({b - n, a - n});
    faces.push_back({a - n, a + n});
  }
  return faces;
}

std::optional<double> sonar_cone_range(const Vec2& o, double axis_rad, double cone_rad,
                                       const std::vector<SonarSegment>& faces, const std::vector<SonarCircle>& circles,
                                       double max_range_m) {
  // The part of a segment (or disc) inside the convex cone is convex; the distance to o along it has its minimum
  // at the unconstrained closest point if that lies in the cone, else on the cone's border: an edge ray's hit
  // or (segments) an endpoint inside the cone.
  const double half = 0.5 * cone_rad;
  const double cos_half = std::cos(half);
  const Vec2 axis(std::cos(axis_rad), std::sin(axis_rad));
  const Vec2 left(std::cos(axis_rad + half), std::sin(axis_rad + half));
  const Vec2 right(std::cos(axis_rad - half), std::sin(axis_rad - half));
  std::optional<double> best;
  for (const SonarSegment& s : faces) {
    const Vec2 e = s.b_m - s.a_m;
    const double t = std::clamp((o - s.a_m).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Vec2 q = s.a_m + t * e;
    if (in_cone(o, axis, cos_half, q)) {
      keep_min(best, (q - o).norm());
      continue;
    }
    if (in_cone(o, axis, cos_half, s.a_m)) keep_min(best, (s.a_m - o).norm());
    if (in_cone(o, axis, cos_half, s.b_m)) keep_min(best, (s.b_m - o).norm());
    keep_min(best, ray_segment(o, left, s));
    keep_min(best, ray_segment(o, right, s));
  }
  for (const SonarCircle& c : circles) {
    const Vec2 d = c.center_m - o;
    const double dist = d.norm();
    if (dist <= c.radius_m) {
      keep_min(best, 0.0);
      continue;
    }
    const Vec2 q = o + d * ((dist - c.radius_m) / dist);
    if (in_cone(o, axis, cos_half, q)) {
      keep_min(best, dist - c.radius_m);
      continue;
    }
    keep_min(best, ray_circle(o, left, c));
    keep_min(best, ray_circle(o, right, c));
  }
  if (best && *best > max_range_m) return std::nullopt;
  return best;
}

std::array<std::optional<double>, rcj::kSonarCount> true_sonar_ranges(const RcjWorld& world, size_t i,
                                                                      const std::vector<SonarSegment>& faces) {
  const RcjRobot& r = world.robots()[i];
  const rcj::RobotGeometry& g = world.robot_params().geometry;
  std::vector<SonarCircle> others;
  for (size_t j = 0; j < world.robots().size(); ++j) {
    if (j != i) others.push_back({world.robots()[j].pos_m, g.radius_m});
  }
  std::array<std::optional<double>, rcj::kSonarCount> out{};
  for (int k = 0; k < rcj::kSonarCount; ++k) {
    const double a = r.theta_rad + k * static_cast<double>(rcj::kSonarSpacingRad);
    const Vec2 mount = r.pos_m + g.sonar_mount_radius_m * Vec2(std::cos(a), std::sin(a));
    out[static_cast<size_t>(k)] = sonar_cone_range(mount, a, g.sonar_cone_rad, faces, others, rcj::kSonarMaxRangeM);
  }
  return out;
}

double compass_reading(double theta_rad, const std::array<float, rcj::kMotorCount>& duty, const RcjSensorNoise& noise,
                       Rng& rng) {
  double total = 0.0;
  for (float d : duty) total += std::min(1.0, std::abs(static_cast<double>(d)));
  return wrap_angle(theta_rad + noise.compass_bias_rad_per_duty * total + rng.normal(0.0, noise.compass_sigma_rad));
}

std::optional<Blob> project_ball(const rcj::CameraModel& cam, double tilt_rad, const Vec2& ball_local_m,
                                 double ball_radius_m) {
  const Vec3 p(ball_local_m.x(), ball_local_m.y(), ball_radius_m - cam.height_m);
  const Vec3 axis(std::cos(tilt_rad), 0.0, std::sin(tilt_rad));
  const Vec3 up(-std::sin(tilt_rad), 0.0, std::cos(tilt_rad));
  const double depth = p.dot(axis);
  if (depth <= 1e-3) return std::nullopt;
  const double fx = 0.5 * cam.width_px / std::tan(0.5 * cam.hfov_rad);
  const double fy = 0.5 * cam.height_px / std::tan(0.5 * cam.vfov_rad);
  Blob b;
  b.x_px = 0.5 * cam.width_px + fx * (-p.y()) / depth;
  b.y_px = 0.5 * cam.height_px + fy * (-p.dot(up)) / depth;
  b.width_px = 2.0 * ball_radius_m * fx / depth;
  b.height_px = 2.0 * ball_radius_m * fy / depth;
  if (b.x_px < 0.0 || b.x_px > cam.width_px || b.y_px < 0.0 || b.y_px > cam.height_px) return std::nullopt;
  return b;
}

bool on_white_line(const FieldGeometry& f, const Vec2& p) {
  const double hl = f.half_length();
  const double hw = f.half_width();
  const double lw = f.line_width_m;
  const double ax = std::abs(p.x());
  const double ay = std::abs(p.y());
  if (ax > hl || ay > hw) return false;
  if (ax >= hl - lw || ay >= hw - lw) return true;  // the outer line
  const double dd = f.defense_depth_m;
  const double dw = 0.5 * f.defense_width_m;
  if (ax >= hl - dd && ax <= hl - dd + lw && ay <= dw) return true;  // penalty-area front line
  if (ax >= hl - dd && ay <= dw && ay >= dw - lw) return true;       // penalty-area sides
  return false;
}

std::array<Vec2, rcj::kLineSensorCount> line_sensor_positions(const rcj::RobotGeometry& g) {
  const double r = 0.7 * g.radius_m;
  return {Vec2(r, 0.0), Vec2(0.0, r), Vec2(0.0, -r)};
}

rcj::Sensors RcjSensorModel::read(const RcjWorld& world, size_t i, const std::vector<SonarSegment>& faces, double t_s,
                                  double dt_s) {
  const RcjRobot& r = world.robots()[i];
  const rcj::RobotGeometry& g = world.robot_params().geometry;
  const rcj::CameraModel& cam = g.camera;
  rcj::Sensors s;
  s.t_s = static_cast<float>(t_s);

  // Sonars: a new set every period (all fire together), held in between.
  if (t_s + 1e-9 >= next_sonar_s_) {
    next_sonar_s_ = t_s + noise_.sonar_period_s;
    const auto truth = true_sonar_ranges(world, i, faces);
    std::array<float, rcj::kSonarCount> fresh{};
    for (int k = 0; k < rcj::kSonarCount; ++k) {
      const auto& own = truth[static_cast<size_t>(k)];
      double range = own ? *own : 0.0;
      // Crosstalk: an earlier echo of a neighbour reaches this receiver first.
      for (int off : {-2, -1, 1, 2}) {
        const auto& nb = truth[static_cast<size_t>((k + off + rcj::kSonarCount) % rcj::kSonarCount)];
        if (nb && (!own || *nb < range) && rng_.chance(noise_.sonar_crosstalk_rate)) range = *nb;
      }
      if (range > 0.0) {
        range = rng_.normal(range, noise_.sonar_sigma_m + noise_.sonar_sigma_rel * range);
        if (range <= 0.0 || range > rcj::kSonarMaxRangeM) range = 0.0;
      }
      if (rng_.chance(noise_.sonar_loss_rate)) range = 0.0;
      fresh[static_cast<size_t>(k)] = static_cast<float>(range);
    }
    sonar_m_ = fresh;
  }
  s.sonar_range_m = sonar_m_;

  s.compass_rad = static_cast<float>(compass_reading(r.theta_rad, r.command.motor_duty, noise_, rng_));

  // Camera on the servo: the servo moves towards the command at its rate limit.
  const double cmd = std::clamp(static_cast<double>(r.command.camera_tilt_cmd_rad),
                                static_cast<double>(cam.tilt_min_rad), static_cast<double>(cam.tilt_max_rad));
  const double max_step = noise_.servo_rate_radps * dt_s;
  tilt_rad_ += std::clamp(cmd - tilt_rad_, -max_step, max_step);
  s.camera_tilt_rad = static_cast<float>(tilt_rad_);
  const double c = std::cos(r.theta_rad);
  const double sn = std::sin(r.theta_rad);
  const Vec2 rel = world.ball().pos_m - r.pos_m;
  const Vec2 local(c * rel.x() + sn * rel.y(), -sn * rel.x() + c * rel.y());
  const double br = world.ball_params().radius_m;
  const bool camera_miss = rng_.chance(noise_.camera_miss_rate);
  if (auto blob = project_ball(cam, tilt_rad_, local, br); blob && !camera_miss) {
    bool occluded = false;
    for (size_t j = 0; j < world.robots().size() && !occluded; ++j) {
      if (j == i) continue;
      // The line of sight from the camera (on the robot's axis) to the ball centre through another robot's body
      // (robots are taller than the camera mount).
      const Vec2 q = world.robots()[j].pos_m - r.pos_m;
      const double t = std::clamp(q.dot(rel) / std::max(1e-12, rel.squaredNorm()), 0.0, 1.0);
      occluded = (q - t * rel).norm() < g.radius_m;
    }
    if (!occluded) {
      const double w = rng_.normal(blob->width_px, noise_.camera_size_sigma_px);
      const double h = rng_.normal(blob->height_px, noise_.camera_size_sigma_px);
      if (w >= noise_.camera_min_blob_px && h >= noise_.camera_min_blob_px) {
        s.ball_seen = true;
        s.ball_x_px = static_cast<float>(
            std::clamp(rng_.normal(blob->x_px, noise_.camera_sigma_px), 0.0, static_cast<double>(cam.width_px)));
        s.ball_y_px = static_cast<float>(
            std::clamp(rng_.normal(blob->y_px, noise_.camera_sigma_px), 0.0, static_cast<double>(cam.height_px)));
        s.ball_width_px = static_cast<float>(w);
        s.ball_height_px = static_cast<float>(h);
      }
    }
  }

  const auto modules = line_sensor_positions(g);
  for (size_t k = 0; k < modules.size(); ++k) {
    const Vec2 p = r.pos_m + Vec2(c * modules[k].x() - sn * modules[k].y(), sn * modules[k].x() + c * modules[k].y());
    s.line[k] = on_white_line(world.field(), p);
  }
  s.ball_in_mouth = world.ball_in_mouth(i);
  return s;
}

}  // namespace kickscope::sim
