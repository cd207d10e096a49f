// The localisation experiment in the simulator (see localization_run.h).
#include "kickscope/evaluation/localization_run.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "kickscope/core/control/omni.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/sim/firmware_io.h"
#include "kickscope/sim/robot_model.h"

namespace kickscope::evaluation {
namespace {

double wrap_pi(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

/// Range along a ray to a disc (centre c, radius r), or +inf.
double ray_disc(const Vec2& o, const Vec2& d, const Vec2& c, double r) {
  const Vec2 oc = o - c;
  const double b = oc.dot(d);
  const double disc = b * b - (oc.squaredNorm() - r * r);
  if (disc < 0.0) return std::numeric_limits<double>::infinity();
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : std::numeric_limits<double>::infinity();
}

}  // namespace

LocalizationRunSpec localization_spec(FieldKind kind) {
  LocalizationRunSpec spec;
  switch (kind) {
    case FieldKind::kSslDivisionA:
      spec.field = ssl_2024::division_a();
      spec.max_range_m = 8.0;
      spec.path_period_s = 24.0;
      break;
    case FieldKind::kSslDivisionB:
      spec.field = ssl_2024::division_b();
      spec.max_range_m = 6.0;
      spec.path_period_s = 20.0;
      break;
    case FieldKind::kRoboCupJunior:
    case FieldKind::kFromLog:
      spec.field = rcj_2024::soccer_field();
      spec.max_range_m = 3.0;
      break;
  }
  return spec;
}

vision::PseudoScan simulate_scan(const vision::WallMap& map, const vision::Pose2& pose,
                                 const std::vector<Vec2>& occluders_m, double occluder_radius_m,
                                 const LocalizationRunSpec& spec, double t_s, sim::Rng& rng) {
  vision::PseudoScan scan;
  scan.t_s = t_s;
  scan.max_range_m = spec.max_range_m;
  const bool full_circle = spec.fov_rad >= 2.0 * std::numbers::pi - 1e-9;
  const int n = std::max(1, spec.scan_rays);
  const Vec2 origin = pose.pos_m;
  for (int k = 0; k < n; ++k) {
    const double bearing = full_circle ? -std::numbers::pi + 2.0 * std::numbers::pi * k / n
                                       : (n == 1 ? 0.0 : -0.5 * spec.fov_rad + spec.fov_rad * k / (n - 1));
    const double angle = pose.theta_rad + bearing;
    double range = vision::cast_ray(map, origin, angle, spec.max_range_m);
    const Vec2 d(std::cos(angle), std::sin(angle));
    for (const Vec2& c : occluders_m) {
      const double t = ray_disc(origin, d, c, occluder_radius_m);
      if (t <= spec.max_range_m && (range <= 0.0 || t < range)) range = t;
    }
    const bool dropped = rng.chance(spec.dropout);
    if (range > 0.0 && !dropped) {
      range += rng.normal(0.0, spec.range_sigma_m + spec.range_sigma_fraction * range);
      if (range <= 0.0 || range > spec.max_range_m) range = 0.0;
    } else {
      range = 0.0;
    }
    scan.rays.push_back({bearing, range});
  }
  return scan;
}

namespace {

/// The run's figures from its samples: convergence (the first sample from which the estimate stays within the
/// spec's bounds to the end), mean absolute deviations after it and over the whole run, and the final errors.
void summarise(const LocalizationRunSpec& spec, LocalizationRunResult& out) {
  const auto pos_err = [](const LocalizationSample& s) { return (s.estimate.pos_m - s.truth.pos_m).norm(); };
  const auto head_err = [](const LocalizationSample& s) {
    return std::abs(wrap_pi(s.estimate.theta_rad - s.truth.theta_rad));
  };
  size_t first_good = out.samples.size();
  for (size_t i = out.samples.size(); i-- > 0;) {
    if (pos_err(out.samples[i]) >= spec.converged_pos_m || head_err(out.samples[i]) >= spec.converged_heading_rad) {
      break;
    }
    first_good = i;
  }
  double sx = 0.0, sy = 0.0, sx_all = 0.0, sy_all = 0.0, sth = 0.0;
  for (size_t i = 0; i < out.samples.size(); ++i) {
    const LocalizationSample& s = out.samples[i];
    const Vec2 err = (s.estimate.pos_m - s.truth.pos_m).cwiseAbs();
    const double ex = err.x(), ey = err.y();
    sx_all += ex;
    sy_all += ey;
    if (i >= first_good) {
      sx += ex;
      sy += ey;
      sth += head_err(s);
    }
  }
  if (!out.samples.empty()) {
    const auto n_all = static_cast<double>(out.samples.size());
    out.mad_x_all_m = sx_all / n_all;
    out.mad_y_all_m = sy_all / n_all;
    const LocalizationSample& last = out.samples.back();
    out.final_pos_error_m = pos_err(last);
    out.final_heading_error_rad = head_err(last);
    out.odometry_final_pos_error_m = (last.odometry.pos_m - last.truth.pos_m).norm();
  }
  if (first_good < out.samples.size()) {
    const auto n = static_cast<double>(out.samples.size() - first_good);
    out.convergence_time_s = out.samples[first_good].t_s;
    out.mad_x_m = sx / n;
    out.mad_y_m = sy / n;
    out.mad_theta_rad = sth / n;
  }
}

}  // namespace

LocalizationRunResult run_localization(const LocalizationRunSpec& spec) {
  LocalizationRunResult out;
  const vision::WallMap map = vision::make_wall_map(spec.field);
  sim::Rng rng(spec.seed);
  sim::Rng scan_rng = rng.split();

  const double control_dt = spec.physics_dt_s * spec.physics_steps_per_control;
  const firmware::ControllerConfig cc = sim::at_control_period(firmware::ControllerConfig::match(), control_dt);
  firmware::RobotController controller(cc);
  sim::RobotParams params;
  const sim::DriveModel drive = sim::make_drive(cc.geometry, params);
  // The odometry's kinematics believe in a slightly wrong wheel radius.
  control::WheelGeometry odo_geometry = cc.geometry;
  odo_geometry.wheel_radius_m = static_cast<float>(cc.geometry.wheel_radius_m * (1.0 + spec.wheel_radius_error));
  const control::OmniKinematics odo_kinematics(odo_geometry);

  const double ax = spec.path_fraction * spec.field.half_length();
  const double ay = spec.path_fraction * spec.field.half_width();
  const double w = 2.0 * std::numbers::pi / spec.path_period_s;
  const auto path = [&](double t) { return Vec2(ax * std::cos(w * t), ay * std::sin(w * t)); };
  const auto path_vel = [&](double t) { return Vec2(-ax * w * std::sin(w * t), ay * w * std::cos(w * t)); };

  sim::RobotBody body;
  body.set_pose(path(0.0), 0.0);
  sim::Sensors sensors;

  // Other robots parked inside the playing area, away from the path's start.
  std::vector<Vec2> occluders;
  const double occluder_r = 0.09;
  while (static_cast<int>(occluders.size()) < spec.occluders) {
    const Vec2 c(rng.uniform(-spec.field.half_length(), spec.field.half_length()),
                 rng.uniform(-spec.field.half_width(), spec.field.half_width()));
    bool clear = true;
    for (double t = 0.0; t < spec.path_period_s; t += 0.1) clear = clear && (c - path(t)).norm() > 0.3;
    if (clear) occluders.push_back(c);
  }

  // The filter's belief at the start: the truth moved by start_offset_m (along +x then rotated by a seeded angle)
  // and start_heading_offset_rad.
  const double offset_dir = rng.uniform(0.0, 2.0 * std::numbers::pi);
  const vision::Pose2 believed{body.pos_m + spec.start_offset_m * Vec2(std::cos(offset_dir), std::sin(offset_dir)),
                               wrap_pi(body.theta_rad + spec.start_heading_offset_rad)};
  vision::ParticleFilterConfig fc = spec.filter;
  vision::ParticleFilter filter(map, fc);
  filter.init_around(believed, spec.init_sigma_xy_m, spec.init_sigma_theta_rad);
  vision::Pose2 dead_reckoning = believed;

  vision::OdometryDelta pending;  // accumulated since the last scan, in the robot frame at the last scan
  double odo_theta = 0.0;         // heading change since the last scan (gyro)
  const auto steps = static_cast<long>(std::lround(spec.duration_s / spec.physics_dt_s));
  const auto scan_every = std::max<long>(1, std::lround(1.0 / (spec.scan_rate_hz * control_dt)));
  std::array<float, control::kMaxWheels> setpoints{};
  long control_tick = 0;
  for (long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * spec.physics_dt_s;
    if (step % spec.physics_steps_per_control == 0) {
      const sim::SensorReading r = sensors.read(body, params, cc.geometry.num_wheels, control_dt, rng);
      if (control_tick > 0) {
        // Odometry over the control period just ended: body velocity from the encoders, heading from the gyro.
        const control::BodyVelocity v = odo_kinematics.body_velocity(r.wheel_speed_radps);
        const double mid = odo_theta + 0.5 * r.gyro_z_radps * control_dt;
        const double dx = v.vx_mps * control_dt, dy = v.vy_mps * control_dt;
        pending.dx_m += std::cos(mid) * dx - std::sin(mid) * dy;
        pending.dy_m += std::sin(mid) * dx + std::cos(mid) * dy;
        odo_theta += r.gyro_z_radps * control_dt;
        pending.dtheta_rad = odo_theta;
      }
      if (control_tick > 0 && control_tick % scan_every == 0) {
        filter.predict(pending);
        dead_reckoning = vision::compose(dead_reckoning, pending);
        pending = {};
        odo_theta = 0.0;
        const vision::Pose2 truth{body.pos_m, body.theta_rad};
        filter.update(simulate_scan(map, truth, occluders, occluder_r, spec, t, scan_rng));
        out.samples.push_back({t, truth, filter.estimate(), dead_reckoning});
      }
      // Path following (the truth drives; the filter never steers): feed-forward plus a position correction.
      const Vec2 v_field = path_vel(t) + 2.0 * (path(t) - body.pos_m);
      const double c = std::cos(body.theta_rad), s = std::sin(body.theta_rad);
      firmware::MotionCommand cmd;
      cmd.vx_mps = static_cast<float>(c * v_field.x() + s * v_field.y());
      cmd.vy_mps = static_cast<float>(-s * v_field.x() + c * v_field.y());
      cmd.omega_radps = static_cast<float>(spec.omega_radps);
      const firmware::RobotSensors fs = sim::firmware_sensors(r, t, true);
      setpoints = controller.tick(cmd, fs, static_cast<float>(control_dt)).wheel_speed_radps;
      ++control_tick;
    }
    sim::step_robot(body, drive, setpoints, spec.physics_dt_s);
  }

  summarise(spec, out);
  return out;
}

}  // namespace kickscope::evaluation
