// The delay of a robot's vision behind its own IMU: vision's positions against the IMU's acceleration integrated
// twice in the field frame, over short windows with each window's drift removed, pooled over the match.
#pragma once

#include "kickscope/analyzer/velocity.h"

namespace kickscope::analysis {

struct VisionDelayOptions {
  /// The match is cut into windows of this length, one after the other (from the first IMU sample). In each,
  /// the IMU's acceleration (local frame, rotated by the gyro's heading anchored to vision's mean heading) is
  /// integrated twice from rest at the origin, and the unknowns of that integral (start position, start
  /// velocity, a constant acceleration bias: a quadratic in time per field axis) are removed by least squares
  /// from vision's positions minus it.
  /// Longer windows see more of the motion that the quadratic does not follow, against more drift of the
  /// integral (simulated matches, median of 12 robots: 0.5 s windows gave a delay 1.7 ms nearer 0 than 3 s
  /// windows, 1 s 0.7 ms, 2 s 0.1 ms).
  double window_s = 2.0;
  double max_gap_s = 0.05;  ///< an IMU gap longer than this drops the window
  int min_poses = 12;       ///< vision poses a window needs
  /// A window is an event when the IMU's velocity varies within it by at least this much (RMS over the poses and
  /// both axes, after its own quadratic-in-time part is removed: what the delay is seen against), m/s.
  double min_excitation_mps = 0.05;
  /// The delay D (vision shows the state at t - D) minimises the pooled squared error of the events kept; the
  /// (1 - trim_fraction) events with the smallest mean squared error at D are kept (the others hold what the
  /// model lacks: a contact that moved the robot, a misread pose), and D is fitted again on them, twice.
  double trim_fraction = 0.3;
  /// The error is linear in D to first order around a guess D0: first 0, then the estimate (a pass over the
  /// series again) while it moves by relinearise_s or more, at most 4 passes. Outside [-max_delay_s,
  /// max_delay_s]: no value, "at the search bound".
  double relinearise_s = 0.01;
  double max_delay_s = 0.1;
  int bootstrap = 50;  ///< resamples of the kept events for the spread (interquartile range of D)
  int min_events = 6;  ///< fewer kept events: no value, "too little excitation"
};

/// The vision delay of one robot from its vision poses (field frame) and its IMU samples (`imu`: local
/// acceleration x, y in m/s^2 and the gyro's rate in rad/s as a LocalVelocitySample's vel; each sample the mean
/// acceleration since the previous one), both sorted by time. Positive: vision behind the IMU. Reads each series
/// once and holds one window of each plus 4 doubles per window with motion. `events` counts the windows kept,
/// `spread_s` is the bootstrap interquartile range; no response and no rmse (positions are compared, not
/// velocities).
DeadTime estimate_vision_delay(const PoseSeries& vision, const VelocitySeries& imu,
                               const VisionDelayOptions& options = {});

}  // namespace kickscope::analysis
