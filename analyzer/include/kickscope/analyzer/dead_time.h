// Dead time and response of a velocity loop, per axis, from the onsets of its reference: the delay from a
// reference change to the first response and the first-order time constant of that response
// (first-order-plus-dead-time model), on the changes where they are identifiable.
#pragma once

#include <array>

#include "kickscope/analyzer/velocity.h"

namespace kickscope::analysis {

/// The velocity limiter a robot's firmware puts between its command and its controller (a ramp at bounded
/// acceleration, clamped speed): translation by the norm of (vx, vy), rotation on its own. The defaults are
/// those of the simulator's match firmware (firmware::ControllerConfig::match()).
struct LimiterModel {
  double max_acc_mps2 = 3.0;
  double max_vel_mps = 3.0;
  double max_alpha_radps2 = 40.0;
  double max_omega_radps = 10.0;
};

struct DeadTimeOptions {
  double grid_dt_s = 0.0025;  ///< common time grid
  double max_gap_s = 0.1;     ///< no interpolation across larger gaps between samples
  /// The reference is a command (held between its samples, then shaped by `limiter` when `shape`); otherwise a
  /// measured signal (interpolated linearly, used as it is).
  bool reference_is_command = true;
  bool shape = true;
  LimiterModel limiter;
  double min_dead_time_s = -0.05;  ///< search range of every event's dead time: [min, max]
  double max_dead_time_s = 0.35;
  /// An onset: the (shaped) reference leaves a level it held within quiet_tol for quiet_s, and moves by at least
  /// min_step within step_window_s. m/s (rad/s for angular: times 5).
  double quiet_s = 0.1;
  double quiet_tol = 0.02;
  double min_step = 0.2;
  double step_window_s = 0.3;
  /// ...and the command itself (before the limiter) jumps by min_step within sharp_s of the onset, so that the
  /// limiter's ramp is steep at the onset.
  double sharp_s = 0.025;
  /// ...and the measured signal stays within still_tol (m/s, rad/s for angular: times 5) over still_s before it.
  double still_s = 0.1;
  double still_tol = 0.15;
  /// An event's dead time: when the measured signal has moved by `threshold` (m/s, rad/s for angular: times 5; at
  /// most half the step) from its level before the onset, less when the reference, smoothed as the measured
  /// signal is, has. Its response: the same at half the step, less the dead time.
  double threshold = 0.1;
  double error_window_s = 0.2;  ///< the error after removing the dead time: until this long after the response
  /// An event whose error after removing the dead time exceeds this fraction of its step (RMS) was not followed
  /// (the robot was blocked, pushed or slipping) and does not count.
  double max_error_fraction = 0.35;
  double kink_window_s = 0.06;  ///< the kink of the response is fitted over this long either side of it
  /// The dead time is the median of the densest cluster of the events' dead times: the events within +-cluster_s
  /// of the centre of the densest stretch 2 cluster_s wide. Its events are the ones counted.
  double cluster_s = 0.015;
  int min_events = 6;  ///< fewer identified events: no value
  /// The measured signal is a least-squares slope of positions over this window (local_velocity_series): the
  /// model is smoothed alike (a parabolic kernel of this width) before it is compared. 0: not smoothed.
  double measured_window_s = 0.1;
};

/// Dead time and response of `measured` (a velocity from local_velocity_series) following `reference` (both sorted
/// by time), per axis (forward, left, angular). Each sharp onset of the reference from a held level, with the robot
/// steady before it, is fitted on its own: the kink of the response (a line, then a change of slope like the
/// limiter's ramp) after the reference's kink; an event whose kink lies at a bound of the search does not count.
/// Reads each series once and holds about 2 s of the grid plus about 3 KB per event.
std::array<DeadTime, 3> estimate_dead_time(const VelocitySeries& reference, const VelocitySeries& measured,
                                           const DeadTimeOptions& options = {});

}  // namespace kickscope::analysis
