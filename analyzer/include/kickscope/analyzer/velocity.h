// Velocity tracking: how well a robot follows its commanded local velocity (KIKS 2024 TDP section 3.1), per axis
// (forward, left, angular): RMSE, maximum error, latency by cross-correlation, and per step or trapezoid
// segment rise time, overshoot and settling time. Series too long to hold in memory are read as streams, in passes.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/field.h"

namespace kickscope::analysis {

/// A vision pose of one robot (field frame, metres, radians).
struct PoseSample {
  double t_s = 0.0;
  Vec2 pos_m = Vec2::Zero();
  double theta_rad = 0.0;
};

/// A velocity in the robot's local frame: (vx forward m/s, vy left m/s, omega CCW rad/s).
struct LocalVelocitySample {
  double t_s = 0.0;
  Vec3 vel = Vec3::Zero();
};

enum class Axis : uint8_t { kForward = 0, kLeft = 1, kAngular = 2 };
inline constexpr std::array<Axis, 3> kAxes = {Axis::kForward, Axis::kLeft, Axis::kAngular};
std::string_view to_string(Axis axis);

/// A series as a stream: calling a *Series opens a reader at its start, and a reader gives the next sample (false at
/// the end). A series gives the same samples, sorted by time, every time it is read. track_velocity reads each
/// series twice (its first sample, then all of it) and holds only a window of it, whatever its length.
using VelocityReader = std::function<bool(LocalVelocitySample&)>;
using VelocitySeries = std::function<VelocityReader()>;
using PoseReader = std::function<bool(PoseSample&)>;
using PoseSeries = std::function<PoseReader()>;

/// The samples of a span as a series (the span must outlive it).
VelocitySeries series_of(std::span<const LocalVelocitySample> samples);
PoseSeries series_of(std::span<const PoseSample> poses);

/// Measured local velocity from a vision track (sorted by time): the field velocity is the slope of a least-squares
/// line through the positions within +-window_s/2 (at least 3 samples, else no output for that time), rotated into
/// the robot frame by the orientation at that time; omega is the slope of the unwrapped orientation.
std::vector<LocalVelocitySample> local_velocity_from_poses(std::span<const PoseSample> poses, double window_s);
/// The same samples as a series, computed as they are read; a reader holds the poses within the window.
VelocitySeries local_velocity_series(PoseSeries poses, double window_s);

struct VelocityOptions {
  double grid_dt_s = 0.0025;  ///< common time grid both series are interpolated onto
  double max_gap_s = 0.1;     ///< no interpolation across larger gaps between samples
  double max_lag_s = 0.4;     ///< latency search range: [-max_lag_s, max_lag_s]
  /// An axis whose command varies less than this (standard deviation; m/s, rad/s for angular) has no latency.
  double min_variation = 0.05;
  double plateau_hold_s = 0.15;   ///< a command level must hold this long to delimit a segment
  double plateau_tol = 0.01;      ///< m/s (rad/s for angular: times 5) around a level
  double min_step = 0.2;          ///< m/s (rad/s for angular: times 5) between levels for a segment
  double settle_fraction = 0.05;  ///< settling band: this fraction of the step, at least settle_min
  double settle_min = 0.03;       ///< m/s (rad/s for angular: times 5)
  /// Grid points of each series (3 axes of 8 bytes each) held in memory; a longer grid goes to a temporary file
  /// and is read back in windows of this many points (at least one block of the latency search and its margins).
  /// The results do not depend on it.
  size_t window_points = size_t{1} << 16;
  bool segments = true;  ///< false: no segments (finding the reference's levels is a good part of the work)
};

/// Dead time and response on one axis (dead_time.h: estimate_dead_time). Times NaN where not identified, and then
/// `reason` says why: "too little excitation" (fewer than min_events onsets), "commands saturated" (most onsets ask for
/// more than the limiter allows), "at the search bound" (the events' dead times lie at a bound of the search range).
struct DeadTime {
  double dead_time_s = std::numeric_limits<double>::quiet_NaN();  ///< of the fit over the kept onsets
  double spread_s = std::numeric_limits<double>::quiet_NaN();     ///< its bootstrap interquartile range
  int64_t events = 0;                                             ///< onsets kept by the fit
  double response_s = std::numeric_limits<double>::quiet_NaN();   ///< first-order time constant (NaN at its bound)
  /// RMSE (m/s, rad/s) of the measured signal against the model (the reference delayed by the dead time, through
  /// the first-order response) over the events' windows.
  double rmse = std::numeric_limits<double>::quiet_NaN();
  std::string reason;  ///< empty when identified
  std::string basis;   ///< which comparison, e.g. "limiter-shaped command" (empty: none was made)
};

struct AxisMetrics {
  int64_t samples = 0;            ///< grid points where both series exist
  double rmse = 0.0;              ///< of measured - reference at zero lag
  double max_abs_error = 0.0;     ///< at zero lag
  double latency_s = 0.0;         ///< lag of measured behind reference maximising the cross-correlation; NaN if
                                  ///< the reference does not vary enough or the peak lies at +-max_lag_s
  double peak_correlation = 0.0;  ///< normalised cross-correlation at that lag
  double rmse_aligned = 0.0;      ///< RMSE with the reference delayed by latency_s (= rmse when NaN)
  DeadTime dead_time;             ///< filled by the caller of estimate_dead_time (not by track_velocity)
  bool latency_at_bound = false;  ///< latency_s is NaN because the peak lies at a bound of the search
};

/// One command transition between two held levels (a step, or the ramp of a trapezoid). Times from
/// t_start_s, the moment the command leaves the previous level; NaN where not reached within the segment.
struct StepSegment {
  Axis axis = Axis::kForward;
  double t_start_s = 0.0;
  double t_end_s = 0.0;  ///< end of the new level
  double from = 0.0;
  double to = 0.0;
  double cmd_rise_time_s = 0.0;  ///< the command's own 10 %-90 % time (0 for a step)
  double rise_time_s = 0.0;      ///< measured 10 %-90 % time
  double overshoot = 0.0;        ///< beyond `to`, as a fraction of |to - from| (>= 0)
  double settling_time_s = 0.0;  ///< from t_start_s until the measured value stays within the band
};

struct TrackingReport {
  std::array<AxisMetrics, 3> axes{};
  std::vector<StepSegment> segments;  ///< in time order, all axes
};

/// The peak of the normalised cross-correlation of ref[k] with meas[k + lag] (both on one time grid, NaN where a
/// series has no value; Pearson's r over the points where both exist, NaN with fewer than 3 of them or where a
/// series does not vary there: its variance within 1e-9 of its mean square).
struct LagPeak {
  long lag = 0;     ///< in grid steps, |lag| <= max_lag; the first (most negative) of equal maxima
  double at = 0.0;  ///< the correlation at lag
  /// At lag - 1 and lag + 1; NaN outside [-max_lag, max_lag] or where undefined.
  double before = std::numeric_limits<double>::quiet_NaN();
  double after = std::numeric_limits<double>::quiet_NaN();
};
/// The lag in [-max_lag, max_lag] with the largest correlation, exactly as a direct search over every lag finds
/// it (but where a lag's variance lies within rounding of the "does not vary" threshold), in O(n log max_lag): the
/// sums of every lag in the frequency domain, then the direct value of the few lags they cannot tell apart;
/// nullopt if no lag has a correlation. `ref` and `meas` have the same length.
std::optional<LagPeak> correlation_peak(std::span<const double> ref, std::span<const double> meas, long max_lag);

/// Compares `measured` with `reference` (both sorted by time). Segments come from the reference's levels. The
/// same report as from their series (below), but the passes compute the grid again from the samples instead of
/// storing it: nothing beyond the samples is held (window_points does not matter), no temporary file.
TrackingReport track_velocity(std::span<const LocalVelocitySample> reference,
                              std::span<const LocalVelocitySample> measured, const VelocityOptions& options = {});
/// The same report from series. Pass 0 puts both on the grid (into memory, or a temporary file beyond
/// window_points), and finds the errors at zero lag and the reference's levels; passes over the grid then find the
/// latency search's sums and the segments, the candidate lags' direct correlations, and the aligned error. About
/// 2 x 3 x window_points grid values and the latency search's spectra are held (under 10 MB with the defaults),
/// whatever the length; a temporary file that cannot be written or read throws std::runtime_error.
TrackingReport track_velocity(const VelocitySeries& reference, const VelocitySeries& measured,
                              const VelocityOptions& options = {});

}  // namespace kickscope::analysis
