// A scripted trapezoid run on the simulator's robot model (KIKS 2024 TDP section 3.1 experiment): the AI sends a
// trapezoid velocity command at 60 Hz that reaches the robot after a configurable latency; the firmware
// controller runs at 200 Hz on the slip model; vision sees the pose at 60 Hz with noise. Both estimators run
// side by side on the same sensor readings.
#pragma once

#include <cmath>
#include <deque>
#include <vector>

#include "kickscope/analyzer/velocity.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/firmware/velocity_estimator.h"
#include "kickscope/sim/random.h"
#include "kickscope/sim/robot_model.h"

namespace kickscope::velocity_test {

struct TrapezoidRunConfig {
  bool along_y = false;     ///< command in the robot's y (left) instead of x (forward)
  double accel_mps2 = 2.0;  ///< paper: 2 m/s^2
  double speed_mps = 2.0;   ///< paper: 2 m/s
  double cruise_s = 1.0;
  double rest_before_s = 0.5, rest_after_s = 1.0;
  double command_latency_s = 0.04;  ///< AI send time to robot receive time
  double ai_rate_hz = 60.0;
  double physics_dt_s = 1.0 / 400.0;
  int physics_steps_per_control = 2;  ///< 200 Hz control
  firmware::EstimatorKind controller_estimator = firmware::EstimatorKind::kEncoder;
  double friction_static = 0.6, friction_kinetic = 0.5;
  double vision_rate_hz = 60.0;
  double vision_noise_m = 0.001, vision_noise_rad = 0.005;
  /// The IMU's acceleration is the mean over the control period (a MEMS IMU's digital low-pass filter does
  /// this); false takes sim::Sensors' reading, the acceleration of the last physics step only, which at a
  /// control tick of two physics steps reads a few per cent low while the motors accelerate.
  bool imu_averaged = true;
  uint64_t seed = 1;
};

struct TrapezoidRun {
  std::vector<analysis::LocalVelocitySample> command;  ///< as the AI sent it (AI clock)
  std::vector<analysis::LocalVelocitySample> truth;    ///< true local velocity at the control rate
  std::vector<analysis::LocalVelocitySample> encoder;  ///< EncoderEstimator on the robot's sensors
  std::vector<analysis::LocalVelocitySample> fused;    ///< KalmanVelocityEstimator on the same sensors
  std::vector<analysis::PoseSample> vision;
  int slip_ticks = 0;  ///< control ticks with at least one wheel slipping in the model
};

inline double trapezoid_speed(const TrapezoidRunConfig& c, double t) {
  const double ramp = c.speed_mps / c.accel_mps2;
  double u = t - c.rest_before_s;
  if (u <= 0) return 0.0;
  if (u < ramp) return c.accel_mps2 * u;
  u -= ramp;
  if (u < c.cruise_s) return c.speed_mps;
  u -= c.cruise_s;
  if (u < ramp) return c.speed_mps - c.accel_mps2 * u;
  return 0.0;
}

inline TrapezoidRun run_trapezoid(const TrapezoidRunConfig& c) {
  TrapezoidRun out;
  sim::RobotParams params;
  params.friction_static = c.friction_static;
  params.friction_kinetic = c.friction_kinetic;
  firmware::ControllerConfig cc = firmware::ControllerConfig::trapezoid_test();
  cc.estimator = c.controller_estimator;
  const double control_dt = c.physics_dt_s * c.physics_steps_per_control;
  cc.pid_xy.sample_time_s = static_cast<float>(control_dt);
  cc.pid_omega.sample_time_s = static_cast<float>(control_dt);
  firmware::RobotController controller(cc);
  firmware::EncoderEstimator encoder(cc.geometry, cc.estimator_tau_s, false);
  firmware::KalmanEstimatorConfig kc;
  kc.geometry = cc.geometry;
  firmware::KalmanVelocityEstimator fused(kc);
  const sim::DriveModel drive = sim::make_drive(cc.geometry, params);
  sim::RobotBody body;
  body.set_pose(Vec2::Zero(), 0.0);
  sim::Sensors sensors;
  sim::Rng rng(c.seed);
  sim::Rng vision_rng = rng.split();

  const double ramp = c.speed_mps / c.accel_mps2;
  const double duration = c.rest_before_s + 2 * ramp + c.cruise_s + c.rest_after_s;
  struct InFlight {
    double arrive_s;
    firmware::MotionCommand cmd;
  };
  std::deque<InFlight> link;
  firmware::MotionCommand latest;
  std::array<float, 4> setpoints{};
  Vec2 last_vel_mps = Vec2::Zero();
  double next_ai = 0.0, next_vision = 0.0;
  const auto steps = static_cast<long>(std::lround(duration / c.physics_dt_s));
  for (long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * c.physics_dt_s;
    if (t >= next_ai - 1e-12) {
      next_ai += 1.0 / c.ai_rate_hz;
      const double v = trapezoid_speed(c, t);
      firmware::MotionCommand cmd;
      (c.along_y ? cmd.vy_mps : cmd.vx_mps) = static_cast<float>(v);
      link.push_back({t + c.command_latency_s, cmd});
      analysis::LocalVelocitySample s;
      s.t_s = t;
      s.vel = Vec3(cmd.vx_mps, cmd.vy_mps, 0.0);
      out.command.push_back(s);
    }
    if (t >= next_vision - 1e-12) {
      next_vision += 1.0 / c.vision_rate_hz;
      analysis::PoseSample p;
      p.t_s = t;
      p.pos_m = body.pos_m + Vec2(vision_rng.normal(0.0, c.vision_noise_m), vision_rng.normal(0.0, c.vision_noise_m));
      p.theta_rad = body.theta_rad + vision_rng.normal(0.0, c.vision_noise_rad);
      out.vision.push_back(p);
    }
    if (step % c.physics_steps_per_control == 0) {
      bool fresh = false;
      while (!link.empty() && link.front().arrive_s <= t + 1e-12) {
        latest = link.front().cmd;
        link.pop_front();
        fresh = true;
      }
      const sim::SensorReading r = sensors.read(body, params, 4, control_dt, rng);
      firmware::RobotSensors fs;
      fs.t_s = static_cast<float>(t);
      fs.wheel_speed_radps = r.wheel_speed_radps;
      fs.gyro_z_radps = r.gyro_z_radps;
      fs.accel_x_mps2 = r.accel_x_mps2;
      fs.accel_y_mps2 = r.accel_y_mps2;
      if (c.imu_averaged) {
        const Vec2 a = (body.vel_mps - last_vel_mps) / control_dt;
        fs.accel_x_mps2 = static_cast<float>(body.cos_theta * a.x() + body.sin_theta * a.y() +
                                             rng.normal(0.0, params.accel_noise_mps2));
        fs.accel_y_mps2 = static_cast<float>(-body.sin_theta * a.x() + body.cos_theta * a.y() +
                                             rng.normal(0.0, params.accel_noise_mps2));
      }
      last_vel_mps = body.vel_mps;
      fs.battery_v = 16.0f;
      fs.link_ok = fresh || t < 0.05;
      const auto dt = static_cast<float>(control_dt);
      encoder.update(fs, {}, dt);
      fused.update(fs, {}, dt);
      setpoints = controller.tick(latest, fs, dt).wheel_speed_radps;
      const double ct = body.cos_theta, st = body.sin_theta;
      const Vec3 truth(ct * body.vel_mps.x() + st * body.vel_mps.y(), -st * body.vel_mps.x() + ct * body.vel_mps.y(),
                       body.omega_radps);
      out.truth.push_back({t, truth});
      const control::BodyVelocity e = encoder.estimate();
      const control::BodyVelocity f = fused.estimate();
      out.encoder.push_back({t, Vec3(e.vx_mps, e.vy_mps, e.omega_radps)});
      out.fused.push_back({t, Vec3(f.vx_mps, f.vy_mps, f.omega_radps)});
      bool slipping = false;
      for (bool s : body.slipping) slipping = slipping || s;
      out.slip_ticks += slipping ? 1 : 0;
    }
    sim::step_robot(body, drive, setpoints, c.physics_dt_s);
  }
  return out;
}

}  // namespace kickscope::velocity_test
