// Localisation accuracy in the simulator: a robot drives a closed path under the firmware controller with the slip
// model of sim/robot_model.h; its wheel encoders and gyro give odometry, ray casts of the wall map from the true pose
// give pseudo scans (range noise, dropouts, other robots occluding rays), and a particle filter started 0.5 m and
// 30 degrees off localises it. Reports the mean absolute deviation per axis (thesis Eq. 3.9 / Table 4) and the
// convergence time (docs/localization.md).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/units.h"
#include "kickscope/sim/random.h"
#include "kickscope/vision/particle_filter.h"
#include "kickscope/vision/wall_map.h"

namespace kickscope::evaluation {

struct LocalizationRunSpec {
  FieldGeometry field = rcj_2024::soccer_field();
  uint64_t seed = 1;
  double duration_s = 20.0;
  double physics_dt_s = 1.0 / 400.0;
  int physics_steps_per_control = 2;
  double scan_rate_hz = 20.0;
  /// Path: an ellipse around the centre with semi-axes path_fraction * (half length, half width), one lap per
  /// path_period_s, while the robot turns at omega_radps.
  double path_fraction = 0.6;
  double path_period_s = 12.0;
  double omega_radps = 0.4;
  // Pseudo scan
  int scan_rays = 72;          ///< evenly over the field of view
  double fov_rad = 2.0 * kPi;  ///< 2 pi: an omnidirectional camera
  double max_range_m = 4.0;
  double range_sigma_m = 0.01;  ///< plus range_sigma_fraction * range
  double range_sigma_fraction = 0.02;
  double dropout = 0.1;  ///< probability that a ray has no return
  int occluders = 3;     ///< other robots parked at seeded random spots (radius 0.09 m)
  /// Odometry: encoder speeds through the controller's kinematics with this wheel-radius error (systematic), the
  /// heading from the gyro.
  double wheel_radius_error = 0.02;
  // Filter start: the robot believes it is here relative to the truth.
  double start_offset_m = 0.5;
  double start_heading_offset_rad = deg_to_rad(30.0);
  double init_sigma_xy_m = 0.4;
  double init_sigma_theta_rad = 0.4;
  vision::ParticleFilterConfig filter;
  // Convergence: the error stays below both from then on.
  double converged_pos_m = 0.05;
  double converged_heading_rad = deg_to_rad(5.0);
};

struct LocalizationSample {
  double t_s = 0.0;
  vision::Pose2 truth;
  vision::Pose2 estimate;
  vision::Pose2 odometry;  ///< dead reckoning from the filter's start pose
};

struct LocalizationRunResult {
  std::vector<LocalizationSample> samples;  ///< one per scan
  /// Time from which on the position error stays below converged_pos_m and the heading error below
  /// converged_heading_rad; NaN when it never does.
  double convergence_time_s = std::numeric_limits<double>::quiet_NaN();
  /// Mean absolute deviation per axis (thesis Eq. 3.9 / Table 4) after convergence (NaN when not converged) and
  /// over the whole run; metres, heading radians.
  double mad_x_m = std::numeric_limits<double>::quiet_NaN();
  double mad_y_m = std::numeric_limits<double>::quiet_NaN();
  double mad_theta_rad = std::numeric_limits<double>::quiet_NaN();
  double mad_x_all_m = 0.0;
  double mad_y_all_m = 0.0;
  double final_pos_error_m = 0.0;
  double final_heading_error_rad = 0.0;
  double odometry_final_pos_error_m = 0.0;  ///< dead reckoning alone, for comparison
};

/// The experiment's settings for `kind` (the `mcl` command): the scan's range and the path's lap time grow with the
/// field. kFromLog has no field of its own and gets the RoboCupJunior settings.
LocalizationRunSpec localization_spec(FieldKind kind);

/// A simulated pseudo scan from `pose` (true): ray casts of `map` with noise and dropouts, rays stopping at the
/// first of `occluders_m` (robots of radius occluder_radius_m) they meet.
vision::PseudoScan simulate_scan(const vision::WallMap& map, const vision::Pose2& pose,
                                 const std::vector<Vec2>& occluders_m, double occluder_radius_m,
                                 const LocalizationRunSpec& spec, double t_s, sim::Rng& rng);

/// Runs the localisation experiment. Deterministic for a given spec and build.
LocalizationRunResult run_localization(const LocalizationRunSpec& spec);

}  // namespace kickscope::evaluation
