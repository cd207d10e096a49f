// The simulated robot body: omni-wheel drive with a motor torque limit and wheel/floor traction limit (slip),
// and the robot's encoders and IMU.
#pragma once

#include <array>
#include <cmath>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/field.h"
#include "kickscope/sim/random.h"

namespace kickscope::sim {

/// Physical robot parameters. Defaults: an SSL robot of the TIGERs v2020 size (TIGERs-Mannheim/Firmware: 2.78 kg)
/// in an 0.09 m radius hull; wheel+motor inertia and encoder resolution from Nkyoku/phoenix-firmware (3.6e-5 kg m^2,
/// 4096 pulses per revolution). Sources: docs/sources.md, Public code.
struct RobotParams {
  double radius_m = 0.09;
  double mass_kg = 2.8;
  double inertia_kgm2 = 0.012;           ///< about the vertical axis
  double wheel_inertia_kgm2 = 3.6e-5;    ///< wheel plus motor rotor, at the wheel
  double motor_gain_nm_per_radps = 0.1;  ///< motor driver speed loop: torque per rad/s of speed error
  double motor_max_torque_nm = 0.4;      ///< at the wheel
  double friction_static = 0.6;          ///< wheel/carpet, grip is lost above mu_s * N
  double friction_kinetic = 0.5;         ///< while a wheel slips
  double gravity_mps2 = 9.81;
  double center_to_dribbler_m = 0.08;  ///< flat front face of the hull
  double dribbler_width_m = 0.07;
  int encoder_counts_per_rev = 4096;
  double gyro_noise_radps = 0.01;  ///< sigma
  double accel_noise_mps2 = 0.05;  ///< sigma
};

/// True state of one robot. Velocities in the field frame; wheel speeds rad/s (CCW about the wheel axis).
struct RobotBody {
  Vec2 pos_m = Vec2::Zero();
  double theta_rad = 0.0;
  Vec2 vel_mps = Vec2::Zero();
  double omega_radps = 0.0;
  Vec2 accel_mps2 = Vec2::Zero();  ///< over the last step, field frame
  std::array<double, control::kMaxWheels> wheel_omega_radps{};
  std::array<double, control::kMaxWheels> wheel_angle_rad{};  ///< integrated, for the encoders
  std::array<bool, control::kMaxWheels> slipping{};
  /// cos/sin of theta_rad as of the end of the last step (step_robot keeps them current; set with set_pose).
  double cos_theta = 1.0;
  double sin_theta = 0.0;
  void set_pose(const Vec2& pos, double theta) {
    pos_m = pos;
    theta_rad = theta;
    cos_theta = std::cos(theta);
    sin_theta = std::sin(theta);
  }
};

/// One robot's drive: its wheel geometry and physical parameters, with what step_robot needs precomputed.
struct DriveModel {
  control::WheelGeometry geometry;
  RobotParams params;
  std::array<Vec2, control::kMaxWheels> dir{};  ///< (-sin a_i, cos a_i), local frame
  double inv_wheel_radius = 0.0;                ///< 1/m
  double grip_limit_n = 0.0;                    ///< mu_s * N per wheel, N = m g / wheels
  double slide_force_n = 0.0;                   ///< mu_k * N per wheel
};
DriveModel make_drive(const control::WheelGeometry& geometry, const RobotParams& params);

/// Advances the body by dt_s with the motors tracking `wheel_setpoints_radps`. Each wheel grips (rim speed =
/// floor speed) until the force the motor asks for exceeds mu_s * N (N = m g / wheels), then slips with
/// kinetic friction until the rim and floor speeds meet again.
void step_robot(RobotBody& body, const DriveModel& drive,
                const std::array<float, control::kMaxWheels>& wheel_setpoints_radps, double dt_s);

/// The robot's sensors as the firmware reads them at its control rate.
struct SensorReading {
  std::array<float, control::kMaxWheels> wheel_speed_radps{};
  float gyro_z_radps = 0.0f;
  float accel_x_mps2 = 0.0f;  ///< local frame
  float accel_y_mps2 = 0.0f;
};

/// Encoder state: counts latched at the previous reading.
class Sensors {
 public:
  /// Reads encoders (speed from the whole-count difference over dt_s: quantisation noise) and the IMU (the
  /// acceleration averaged over the dt_s since the previous reading, as a MEMS IMU's digital low-pass does).
  SensorReading read(const RobotBody& body, const RobotParams& params, int num_wheels, double dt_s, Rng& rng);

 private:
  std::array<long long, control::kMaxWheels> last_counts_{};
  Vec2 last_vel_mps_ = Vec2::Zero();
  bool primed_ = false;
};

/// SSL rules: the ball may leave a kicker at no more than 6.5 m/s.
inline constexpr double kMaxKickSpeedMps = 6.5;

/// Ball velocity right after a kick from `body`: the robot's own velocity plus the commanded kick speed
/// (clamped to kMaxKickSpeedMps) along its heading; a chip leaves at 45 degrees (`*vz_mps` > 0).
Vec2 kick_velocity(const RobotBody& body, double commanded_mps, bool chip, double* vz_mps);

/// Point of the dribbler in the field frame (centre of a ball held at the front).
Vec2 dribbler_point(const RobotBody& body, const RobotParams& params, double ball_radius_m);

}  // namespace kickscope::sim
