// Omni-wheel robot dynamics with motor torque and traction limits, and the encoder/IMU model.
#include "kickscope/sim/robot_model.h"

#include <algorithm>
#include <cmath>

#include "kickscope/core/units.h"

namespace kickscope::sim {

namespace {

double sign(double x) {
  return x > 0.0 ? 1.0 : x < 0.0 ? -1.0 : 0.0;
}

}  // namespace

DriveModel make_drive(const control::WheelGeometry& geometry, const RobotParams& params) {
  DriveModel d;
  d.geometry = geometry;
  d.params = params;
  for (int i = 0; i < geometry.num_wheels; ++i) {
    d.dir[i] = Vec2(-std::sin(geometry.angle_rad[i]), std::cos(geometry.angle_rad[i]));
  }
  d.inv_wheel_radius = 1.0 / geometry.wheel_radius_m;
  const double normal_n = params.mass_kg * params.gravity_mps2 / geometry.num_wheels;
  d.grip_limit_n = params.friction_static * normal_n;
  d.slide_force_n = params.friction_kinetic * normal_n;
  return d;
}

void step_robot(RobotBody& body, const DriveModel& drive,
                const std::array<float, control::kMaxWheels>& wheel_setpoints_radps, double dt_s) {
  const control::WheelGeometry& geometry = drive.geometry;
  const RobotParams& params = drive.params;
  const auto& dir = drive.dir;
  const int n = geometry.num_wheels;
  const double r = geometry.wheel_radius_m;
  const double inv_r = drive.inv_wheel_radius;
  const double big_r = geometry.robot_radius_m;
  const double grip_limit = drive.grip_limit_n;
  const double slide_force = drive.slide_force_n;
  const double kv = params.motor_gain_nm_per_radps;
  const double j = params.wheel_inertia_kgm2;
  const double max_torque = params.motor_max_torque_nm;
  // Loop invariants of the slipping wheel's implicit update, hoisted by hand (the compiler may not move a
  // division out of a conditional); the same expressions, so the same bits.
  const double dt_over_j = dt_s / j;
  const double implicit_den = 1.0 + dt_s * kv / j;

  const double c0 = body.cos_theta;
  const double s0 = body.sin_theta;
  const Vec2 v_local(c0 * body.vel_mps.x() + s0 * body.vel_mps.y(), -s0 * body.vel_mps.x() + c0 * body.vel_mps.y());
  Vec2 force_local = Vec2::Zero();
  double torque = 0.0;
  for (int i = 0; i < n; ++i) {
    const double floor_speed = dir[i].dot(v_local) + big_r * body.omega_radps;  // rim speed for no slip
    const double set = wheel_setpoints_radps[i];
    double& w = body.wheel_omega_radps[i];
    double f = 0.0;
    if (!body.slipping[i]) {
      w = floor_speed * inv_r;
      f = std::clamp(kv * (set - w), -max_torque, max_torque) * inv_r;
      if (std::abs(f) > grip_limit) body.slipping[i] = true;
    }
    if (body.slipping[i]) {
      const double slip = r * w - floor_speed;
      f = slide_force * sign(slip);
      // Wheel: J dw/dt = tau - r f, motor term implicit (the wheel inertia is tiny against the gain).
      double w_new = (w + dt_over_j * (kv * set - r * f)) / implicit_den;
      const double tau = kv * (set - w_new);
      if (std::abs(tau) > max_torque) w_new = w + dt_over_j * (sign(tau) * max_torque - r * f);
      w = w_new;
    }
    force_local += f * dir[i];
    torque += big_r * f;
  }
  const Vec2 a_local = force_local / params.mass_kg;
  const Vec2 accel(c0 * a_local.x() - s0 * a_local.y(), s0 * a_local.x() + c0 * a_local.y());
  body.accel_mps2 = accel;
  body.vel_mps += accel * dt_s;
  body.omega_radps += torque / params.inertia_kgm2 * dt_s;
  body.pos_m += body.vel_mps * dt_s;
  const double dtheta = body.omega_radps * dt_s;
  body.theta_rad += dtheta;
  if (body.theta_rad >= kPi || body.theta_rad < -kPi) body.theta_rad = wrap_angle(body.theta_rad);
  if (std::abs(dtheta) < 0.05) {
    // Rotate the cached cos/sin by dtheta (Taylor series, error below 1e-12 per step) and renormalise; this
    // replaces a sincos call per robot and step.
    const double d2 = dtheta * dtheta;
    const double cd = 1.0 - d2 / 2.0 + d2 * d2 / 24.0 - d2 * d2 * d2 / 720.0;
    const double sd = dtheta * (1.0 - d2 / 6.0 + d2 * d2 / 120.0);
    const double c = c0 * cd - s0 * sd;
    const double sn = s0 * cd + c0 * sd;
    const double inv = 1.5 - 0.5 * (c * c + sn * sn);  // one Newton step of 1/sqrt near 1
    body.cos_theta = c * inv;
    body.sin_theta = sn * inv;
  } else {
    body.cos_theta = std::cos(body.theta_rad);
    body.sin_theta = std::sin(body.theta_rad);
  }

  // Re-grip once rim and floor speed are within 0.01 m/s (an overshoot reverses the friction force instead).
  const double c1 = body.cos_theta;
  const double s1 = body.sin_theta;
  const Vec2 v_after(c1 * body.vel_mps.x() + s1 * body.vel_mps.y(), -s1 * body.vel_mps.x() + c1 * body.vel_mps.y());
  for (int i = 0; i < n; ++i) {
    const double floor_speed = dir[i].dot(v_after) + big_r * body.omega_radps;
    if (body.slipping[i] && std::abs(r * body.wheel_omega_radps[i] - floor_speed) < 0.01) body.slipping[i] = false;
    if (!body.slipping[i]) body.wheel_omega_radps[i] = floor_speed * inv_r;
    body.wheel_angle_rad[i] += body.wheel_omega_radps[i] * dt_s;
  }
}

SensorReading Sensors::read(const RobotBody& body, const RobotParams& params, int num_wheels, double dt_s, Rng& rng) {
  SensorReading s;
  const double quantum = 2.0 * kPi / params.encoder_counts_per_rev;
  for (int i = 0; i < num_wheels; ++i) {
    // floor() without the libm call (the baseline x86-64 target has no SSE4.1 round instruction).
    const double turns = body.wheel_angle_rad[i] / quantum;
    auto counts = static_cast<long long>(turns);
    if (static_cast<double>(counts) > turns) --counts;
    if (primed_) {
      s.wheel_speed_radps[i] = static_cast<float>(static_cast<double>(counts - last_counts_[i]) * quantum / dt_s);
    } else {
      s.wheel_speed_radps[i] = static_cast<float>(body.wheel_omega_radps[i]);
    }
    last_counts_[i] = counts;
  }
  s.gyro_z_radps = static_cast<float>(rng.normal(body.omega_radps, params.gyro_noise_radps));
  const Vec2 a = primed_ ? Vec2((body.vel_mps - last_vel_mps_) / dt_s) : body.accel_mps2;
  last_vel_mps_ = body.vel_mps;
  primed_ = true;
  const Vec2 a_local(body.cos_theta * a.x() + body.sin_theta * a.y(), -body.sin_theta * a.x() + body.cos_theta * a.y());
  s.accel_x_mps2 = static_cast<float>(rng.normal(a_local.x(), params.accel_noise_mps2));
  s.accel_y_mps2 = static_cast<float>(rng.normal(a_local.y(), params.accel_noise_mps2));
  return s;
}

Vec2 kick_velocity(const RobotBody& body, double commanded_mps, bool chip, double* vz_mps) {
  const double speed = std::clamp(commanded_mps, 0.0, kMaxKickSpeedMps);
  const double chip_angle = kPi / 4.0;
  const double horizontal = chip ? speed * std::cos(chip_angle) : speed;
  *vz_mps = chip ? speed * std::sin(chip_angle) : 0.0;
  return body.vel_mps + horizontal * Vec2(body.cos_theta, body.sin_theta);
}

Vec2 dribbler_point(const RobotBody& body, const RobotParams& params, double ball_radius_m) {
  const double d = params.center_to_dribbler_m + ball_radius_m;
  return body.pos_m + d * Vec2(body.cos_theta, body.sin_theta);
}

}  // namespace kickscope::sim
