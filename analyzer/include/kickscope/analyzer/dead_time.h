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
  double grid_dt_s = 0.005;  ///< common time grid
  double max_gap_s = 0.1;    ///< no interpolation across larger gaps between samples
  /// The reference is a command (held between its samples, then shaped by `limiter` when `shape`); otherwise a
  /// measured signal (interpolated linearly, used as it is).
  bool reference_is_command = true;
  bool shape = true;
  LimiterModel limiter;
  double min_dead_time_s = -0.05;  ///< search range of every event's dead time: [min, max]
  double max_dead_time_s = 0.35;
  /// A command's fitted dead time below -max_lead_s has the response before its cause: the model does not fit
  /// the robot (another limiter, a clock offset between the streams), and no value is stored ("response leads
  /// the command"). Two grid steps: the fit's resolution with noise. (A measured reference may lead.)
  double max_lead_s = 0.01;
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
  double error_window_s = 0.2;  ///< every event's window ends this long after the latest dead time searched
  double kink_window_s = 0.06;  ///< margin of the windows around an onset beyond the search and the smoothing
  /// The events of an axis are fitted together: for every candidate dead time d and time constant tau, the
  /// measured signal of each event against the reference delayed by d through a first-order lag tau (smoothed as
  /// the measured signal is), its offset removed, the squared error divided by the step squared; summed over the
  /// best (1 - trim_fraction) of the events (the others were blocked, pushed or slipping). The minimum is searched
  /// every coarse_step_s, then every grid point around it, and refined by a parabola.
  double trim_fraction = 0.3;
  bool fit_response = true;  ///< false: tau = 0 (the measured signal is the reference's quantity, later)
  /// tau candidates: 0, then response_step_s doubling up to max_response_s (the coarse search takes every
  /// other one and the largest). A tau at the largest is reported as NaN.
  double max_response_s = 0.32;
  double response_step_s = 0.005;
  double coarse_step_s = 0.01;
  /// The spread: the interquartile range of the dead time over `bootstrap` resamples of the kept events, each
  /// searched within +-spread_reach_s of the fit.
  double spread_reach_s = 0.05;
  int bootstrap = 50;
  int min_events = 6;  ///< fewer identified events: no value
  /// The measured signal is a least-squares slope of positions over this window (local_velocity_series): the
  /// model is smoothed alike (a parabolic kernel of this width) before it is compared. 0: not smoothed.
  double measured_window_s = 0.1;
};

/// Dead time and response of `measured` (a velocity from local_velocity_series) following `reference` (both sorted
/// by time), per axis (forward, left, angular), on the sharp onsets of the reference from a held level with the
/// robot steady before them, all fitted together (DeadTimeOptions::trim_fraction). Reads each series once and holds
/// about 2 s of the grid plus about 3 KB per event.
std::array<DeadTime, 3> estimate_dead_time(const VelocitySeries& reference, const VelocitySeries& measured,
                                           const DeadTimeOptions& options = {});

}  // namespace kickscope::analysis
