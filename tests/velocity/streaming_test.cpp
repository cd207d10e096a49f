// Velocity tracking over series read in passes: the report does not depend on how much of the grid is held in
// memory (window_points: all of it, or a temporary file read a window at a time), and its grid is the common
// grid of both series exactly (count, errors) also at epoch times, where t0 + k dt rounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "kickscope/analyzer/velocity.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {
namespace {

/// A command with held levels and ramps on every axis, and a measured response: delayed by `delay_s`, first-order
/// lag, noise, and gaps of its own. Times from t_start_s at `hz`.
struct Series {
  std::vector<LocalVelocitySample> command, measured;
};
Series make_series(double t_start_s, double duration_s, double hz, double delay_s, uint32_t seed,
                   double measured_offset_s = 0.0013) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> level(-1.5, 1.5), u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  Series s;
  const auto n = static_cast<size_t>(duration_s * hz);
  Vec3 target = Vec3::Zero(), cmd = Vec3::Zero(), resp = Vec3::Zero();
  std::vector<Vec3> history;
  const auto delay = static_cast<size_t>(delay_s * hz);
  for (size_t i = 0; i < n; ++i) {
    const double t = t_start_s + static_cast<double>(i) / hz;
    for (int a = 0; a < 3; ++a) {
      if (u(rng) < 0.3 / hz) target(a) = level(rng) * (a == 2 ? 4.0 : 1.0);
      const double ramp = (a == 2 ? 20.0 : 4.0) / hz;  // trapezoids, and steps now and then
      cmd(a) += u(rng) < 0.2 ? target(a) - cmd(a) : std::clamp(target(a) - cmd(a), -ramp, ramp);
    }
    s.command.push_back({t, cmd});
    history.push_back(cmd);
    const Vec3 delayed = history.size() > delay ? history[history.size() - 1 - delay] : Vec3::Zero();
    resp += (delayed - resp) * (8.0 / hz);
    if (u(rng) < 0.001) i += static_cast<size_t>(0.3 * hz);  // a gap in both
    if (u(rng) < 0.05) continue;                             // a measured sample lost
    s.measured.push_back({t + measured_offset_s, resp + Vec3(noise(rng), noise(rng), 4.0 * noise(rng))});
  }
  return s;
}

bool same(double a, double b) {
  return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same_report(const TrackingReport& x, const TrackingReport& y) {
  for (size_t a = 0; a < 3; ++a) {
    const AxisMetrics &p = x.axes[a], &q = y.axes[a];
    EXPECT_EQ(p.samples, q.samples) << a;
    for (auto [u, v] :
         {std::pair{p.rmse, q.rmse}, std::pair{p.max_abs_error, q.max_abs_error}, std::pair{p.latency_s, q.latency_s},
          std::pair{p.peak_correlation, q.peak_correlation}, std::pair{p.rmse_aligned, q.rmse_aligned}}) {
      EXPECT_TRUE(same(u, v)) << a << ": " << u << " vs " << v;
    }
  }
  ASSERT_EQ(x.segments.size(), y.segments.size());
  for (size_t i = 0; i < x.segments.size(); ++i) {
    const StepSegment &p = x.segments[i], &q = y.segments[i];
    EXPECT_EQ(p.axis, q.axis) << i;
    for (auto [u, v] : {std::pair{p.t_start_s, q.t_start_s}, std::pair{p.t_end_s, q.t_end_s}, std::pair{p.from, q.from},
                        std::pair{p.to, q.to}, std::pair{p.cmd_rise_time_s, q.cmd_rise_time_s},
                        std::pair{p.rise_time_s, q.rise_time_s}, std::pair{p.overshoot, q.overshoot},
                        std::pair{p.settling_time_s, q.settling_time_s}}) {
      EXPECT_TRUE(same(u, v)) << "segment " << i << ": " << u << " vs " << v;
    }
  }
}

TEST(velocity_streaming_test, the_report_does_not_depend_on_the_points_held_in_memory) {
  // 10 minutes: 240 000 grid points, far more than a window (the latency search's blocks cross window edges).
  const Series s = make_series(1000.0, 600.0, 100.0, 0.06, 7);
  const TrackingReport all_in_memory = [&] {
    VelocityOptions o;
    o.window_points = 1u << 20;
    return track_velocity(s.command, s.measured, o);
  }();
  ASSERT_GT(all_in_memory.axes[0].samples, 200000);
  ASSERT_GT(all_in_memory.segments.size(), 100u);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(all_in_memory.axes[a].latency_s, 0.06 + 0.125, 0.05) << a;
  for (size_t points : {size_t{1}, size_t{5000}, size_t{1} << 16}) {
    VelocityOptions o;
    o.window_points = points;
    SCOPED_TRACE(points);
    expect_same_report(track_velocity(s.command, s.measured, o), all_in_memory);
    // Series that are not spans give the same: each pass opens its own reader.
    expect_same_report(track_velocity(series_of(s.command), series_of(s.measured), o), all_in_memory);
  }
}

TEST(velocity_streaming_test, without_segments_the_axes_are_the_same) {
  const Series s = make_series(20.0, 120.0, 100.0, 0.04, 3);
  const TrackingReport with = track_velocity(s.command, s.measured);
  VelocityOptions o;
  o.segments = false;
  const TrackingReport without = track_velocity(s.command, s.measured, o);
  ASSERT_GT(with.segments.size(), 10u);
  EXPECT_TRUE(without.segments.empty());
  TrackingReport axes_only = with;
  axes_only.segments.clear();
  expect_same_report(without, axes_only);
}

TEST(velocity_streaming_test,
     held_series_guess_from_their_samples_which_axes_are_searched_without_changing_the_report) {
  // Held series (spans) guess before the grid which axes get a latency search, from the reference's samples; the
  // grid covers only where both series are. Forward: the reference varies only before the measured series starts
  // (the guess says yes, the grid does not vary). Left: it varies only where both are, by 0.06 m/s (its samples'
  // deviation is under the 0.05 threshold, the grid's is over it). Angular: a range too small for any segment.
  Series s;
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.005);
  const auto reference = [](double t) {
    const double square = std::fmod(t, 4.0) < 2.0 ? 1.0 : -1.0;
    return Vec3(t < 100.0 ? square : 0.3, t < 100.0 ? 0.0 : 0.06 * square, 0.2 * std::sin(t));
  };
  for (int i = 0; i < 20000; ++i) {
    const double t = 0.01 * i;
    s.command.push_back({t, reference(t)});
    if (t >= 100.0) s.measured.push_back({t + 0.0013, reference(t - 0.05) + Vec3(noise(rng), noise(rng), noise(rng))});
  }
  double sum = 0.0, sum_sq = 0.0;
  for (const auto& c : s.command) sum += c.vel.y(), sum_sq += c.vel.y() * c.vel.y();
  const double n = static_cast<double>(s.command.size());
  ASSERT_LT(std::sqrt(sum_sq / n - (sum / n) * (sum / n)), 0.05);  // the left guess says no
  const TrackingReport held = track_velocity(s.command, s.measured);
  EXPECT_TRUE(std::isnan(held.axes[0].latency_s));  // no search where the guess said yes
  EXPECT_NEAR(held.axes[1].latency_s, 0.05, 0.01);  // a search where it said no
  EXPECT_TRUE(held.segments.empty());
  expect_same_report(held, track_velocity(series_of(s.command), series_of(s.measured)));
}

/// The definition, directly: both series interpolated at t0 + k dt for k < floor((t1 - t0) / dt) + 1 (NaN
/// outside a series and across gaps longer than max_gap_s; a point on a series' last sample takes its value).
std::vector<double> on_grid(const std::vector<LocalVelocitySample>& s, int axis, double t0, double dt, size_t n,
                            double max_gap_s) {
  std::vector<double> out(n, kNaN);
  for (size_t k = 0; k < n; ++k) {
    const double t = t0 + dt * static_cast<double>(k);
    auto b = std::lower_bound(s.begin(), s.end(), t, [](const auto& x, double v) { return x.t_s < v; });
    if (b == s.end()) continue;
    if (b == s.begin()) {  // on the first sample, or before the series
      if (b->t_s == t && (b + 1 == s.end() || (b + 1)->t_s - b->t_s <= max_gap_s)) out[k] = b->vel(axis);
      continue;
    }
    const auto a = b - 1;
    if (b->t_s - a->t_s > max_gap_s) continue;
    out[k] = a->vel(axis) + (t - a->t_s) / (b->t_s - a->t_s) * (b->vel(axis) - a->vel(axis));
  }
  return out;
}

TEST(velocity_streaming_test, the_grid_is_the_common_grid_of_both_series_at_epoch_times) {
  // At 1.78e9 s a double resolves 0.24 us: t0 + k dt and floor((t1 - t0) / dt) round differently now and then,
  // which once made the grid a point longer than the series it covers.
  int edges = 0;  // cases where the grid's last point lies before the end of both series
  // At 1e15 s (a clock gone wrong) it resolves 0.125 s, 50 grid steps: the grid's end moves by dozens of points,
  // more than pass 0 holds back from pass 1 (which then reads the store again).
  for (uint32_t seed = 1; seed <= 44; ++seed) {
    const double start = seed > 40 ? 1e15 + 2.0 * seed : 1782900000.0 + 0.0025 * seed;
    const Series s = make_series(start, 20.0 + 0.37 * seed, 100.0, 0.05, seed, 0.0);
    const double t0 = std::max(s.command.front().t_s, s.measured.front().t_s);
    const double t1 = std::min(s.command.back().t_s, s.measured.back().t_s);
    const double dt = VelocityOptions{}.grid_dt_s;
    const auto n = static_cast<size_t>(std::floor((t1 - t0) / dt)) + 1;
    edges += t0 + dt * static_cast<double>(n) <= t1 ? 1 : 0;
    for (size_t points : {size_t{1}, size_t{1} << 16}) {
      VelocityOptions o;
      o.window_points = points;
      const TrackingReport r = track_velocity(s.command, s.measured, o);
      for (int a = 0; a < 3; ++a) {
        const auto ref = on_grid(s.command, a, t0, dt, n, o.max_gap_s);
        const auto meas = on_grid(s.measured, a, t0, dt, n, o.max_gap_s);
        int64_t samples = 0;
        double sum2 = 0, max_abs = 0;
        for (size_t k = 0; k < n; ++k) {
          if (std::isnan(ref[k]) || std::isnan(meas[k])) continue;
          ++samples;
          sum2 += (meas[k] - ref[k]) * (meas[k] - ref[k]);
          max_abs = std::max(max_abs, std::abs(meas[k] - ref[k]));
        }
        EXPECT_EQ(r.axes[a].samples, samples) << seed << " " << a;
        EXPECT_NEAR(r.axes[a].rmse, std::sqrt(sum2 / static_cast<double>(samples)), 1e-9) << seed << " " << a;
        EXPECT_NEAR(r.axes[a].max_abs_error, max_abs, 1e-9) << seed << " " << a;
      }
    }
  }
  EXPECT_GT(edges, 0) << "no case at the rounding edge: the test tests less than it says";
}

TEST(velocity_streaming_test, local_velocity_as_a_series_is_the_same_as_from_a_span_and_unwraps_the_orientation) {
  std::vector<PoseSample> poses;
  for (int i = 0; i < 3000; ++i) {
    const double t = 50.0 + i / 60.0 + (i % 7 == 0 ? 0.002 : 0.0);
    poses.push_back(
        {t, Vec2(std::sin(0.3 * t), std::cos(0.2 * t)), std::fmod(1.7 * t, 2 * std::numbers::pi) - std::numbers::pi});
  }
  const auto batch = local_velocity_from_poses(poses, 0.1);
  ASSERT_GT(batch.size(), 2900u);
  VelocityReader read = local_velocity_series(series_of(poses), 0.1)();
  size_t i = 0;
  for (LocalVelocitySample s; read(s); ++i) {
    ASSERT_LT(i, batch.size());
    EXPECT_EQ(s.t_s, batch[i].t_s);
    EXPECT_TRUE(s.vel == batch[i].vel) << i;
    // A robot turning at 1.7 rad/s across the +-pi seam: omega stays 1.7 (the orientation is unwrapped).
    EXPECT_NEAR(s.vel.z(), 1.7, 1e-6) << i;
  }
  EXPECT_EQ(i, batch.size());
}

}  // namespace
}  // namespace kickscope::analysis
