// The simulated robot's hand-over to its firmware controller, shared by every single-robot scenario: sensor
// readings into the firmware's sensor struct, and a controller configuration at the scenario's control rate.
#pragma once

#include "kickscope/firmware/robot_controller.h"
#include "kickscope/sim/robot_model.h"

namespace kickscope::sim {

/// A full 4S battery as the simulated robots report it (above ControllerConfig::low_battery_v).
inline constexpr float kSimBatteryV = 16.0f;

/// A simulator vector (double, metres) as the firmware's single-precision vector.
inline control::Vec2f to_f(const Vec2& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y())};
}

/// The firmware's sensors at `t_s` from a simulated reading; `link_ok`: the radio link is up.
inline firmware::RobotSensors firmware_sensors(const SensorReading& r, double t_s, bool link_ok) {
  firmware::RobotSensors fs;
  fs.t_s = static_cast<float>(t_s);
  fs.wheel_speed_radps = r.wheel_speed_radps;
  fs.gyro_z_radps = r.gyro_z_radps;
  fs.accel_x_mps2 = r.accel_x_mps2;  // averaged over the control period by sim::Sensors
  fs.accel_y_mps2 = r.accel_y_mps2;
  fs.battery_v = kSimBatteryV;
  fs.link_ok = link_ok;
  return fs;
}

/// `cc` with its PID sample times set to the control period (physics step times steps per control tick).
inline firmware::ControllerConfig at_control_period(firmware::ControllerConfig cc, double control_dt_s) {
  cc.pid_xy.sample_time_s = static_cast<float>(control_dt_s);
  cc.pid_omega.sample_time_s = static_cast<float>(control_dt_s);
  return cc;
}

}  // namespace kickscope::sim
