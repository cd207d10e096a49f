// Velocity-tracking metrics (see velocity.h): vision to local velocity, common grid, errors, latency, segments.
#include "kickscope/analyzer/velocity.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "kickscope/core/units.h"

namespace kickscope::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Per-axis scale of the linear thresholds (angular thresholds are 5 times the linear ones, in rad/s).
double axis_scale(Axis axis) {
  return axis == Axis::kAngular ? 5.0 : 1.0;
}

/// Linear interpolation of one axis onto t0 + k dt; NaN outside the series or across gaps > max_gap_s.
std::vector<double> on_grid(std::span<const LocalVelocitySample> s, int axis, double t0, double dt, size_t n,
                            double max_gap_s) {
  std::vector<double> out(n, kNaN);
  size_t j = 0;
  for (size_t k = 0; k < n; ++k) {
    const double t = t0 + dt * static_cast<double>(k);
    while (j + 1 < s.size() && s[j + 1].t_s < t) ++j;
    if (j + 1 >= s.size()) {
      if (!s.empty() && std::abs(s.back().t_s - t) < 1e-9) out[k] = s.back().vel(axis);
      continue;
    }
    const LocalVelocitySample& a = s[j];
    const LocalVelocitySample& b = s[j + 1];
    if (t < a.t_s || b.t_s - a.t_s > max_gap_s) continue;
    const double span = b.t_s - a.t_s;
    const double u = span > 0.0 ? (t - a.t_s) / span : 0.0;
    out[k] = a.vel(axis) + u * (b.vel(axis) - a.vel(axis));
  }
  return out;
}

/// Normalised cross-correlation of ref[k] with meas[k + lag] over the points where both exist.
double correlation(const std::vector<double>& ref, const std::vector<double>& meas, long lag) {
  double sr = 0, sm = 0, srr = 0, smm = 0, srm = 0;
  long count = 0;
  const long n = static_cast<long>(ref.size());
  for (long k = std::max(0L, -lag); k < n && k + lag < n; ++k) {
    const double r = ref[static_cast<size_t>(k)];
    const double m = meas[static_cast<size_t>(k + lag)];
    if (std::isnan(r) || std::isnan(m)) continue;
    sr += r;
    sm += m;
    srr += r * r;
    smm += m * m;
    srm += r * m;
    ++count;
  }
  if (count < 3) return kNaN;
  const double c = static_cast<double>(count);
  const double cov = srm - sr * sm / c;
  const double vr = srr - sr * sr / c;
  const double vm = smm - sm * sm / c;
  if (vr <= 0.0 || vm <= 0.0) return kNaN;
  return cov / std::sqrt(vr * vm);
}

double rmse_at(const std::vector<double>& ref, const std::vector<double>& meas, double lag_samples) {
  // Reference delayed by a fractional lag: ref(t - lag) against meas(t).
  const long whole = static_cast<long>(std::floor(lag_samples));
  const double frac = lag_samples - static_cast<double>(whole);
  double sum = 0;
  long count = 0;
  const long n = static_cast<long>(ref.size());
  for (long k = 0; k < n; ++k) {
    const long i0 = k - whole - 1, i1 = k - whole;
    if (i0 < 0 || i1 >= n) continue;
    const double r0 = ref[static_cast<size_t>(i0)], r1 = ref[static_cast<size_t>(i1)];
    const double m = meas[static_cast<size_t>(k)];
    if (std::isnan(r0) || std::isnan(r1) || std::isnan(m)) continue;
    const double r = r1 + frac * (r0 - r1);
    sum += (m - r) * (m - r);
    ++count;
  }
  return count > 0 ? std::sqrt(sum / static_cast<double>(count)) : kNaN;
}

struct Plateau {
  size_t begin = 0, end = 0;  ///< grid indices [begin, end)
  double level = 0.0;
};

std::vector<Plateau> plateaus(const std::vector<double>& r, double tol, size_t min_len) {
  std::vector<Plateau> out;
  size_t i = 0;
  while (i < r.size()) {
    if (std::isnan(r[i])) {
      ++i;
      continue;
    }
    double lo = r[i], hi = r[i];
    size_t j = i + 1;
    while (j < r.size() && !std::isnan(r[j]) && std::max(hi, r[j]) - std::min(lo, r[j]) <= 2.0 * tol) {
      lo = std::min(lo, r[j]);
      hi = std::max(hi, r[j]);
      ++j;
    }
    if (j - i >= min_len) {
      out.push_back({i, j, 0.5 * (lo + hi)});
      i = j;
    } else {
      ++i;
    }
  }
  return out;
}

/// First index in [from, to) where the signal crosses `level` in the direction `dir` (NaN-aware).
double first_crossing(const std::vector<double>& s, size_t from, size_t to, double level, double dir) {
  for (size_t k = from; k < to; ++k) {
    if (!std::isnan(s[k]) && (s[k] - level) * dir >= 0.0) return static_cast<double>(k);
  }
  return kNaN;
}

}  // namespace

std::string_view to_string(Axis axis) {
  switch (axis) {
    case Axis::kForward:
      return "forward";
    case Axis::kLeft:
      return "left";
    case Axis::kAngular:
      return "angular";
  }
  return "?";
}

std::vector<LocalVelocitySample> local_velocity_from_poses(std::span<const PoseSample> poses, double window_s) {
  std::vector<LocalVelocitySample> out;
  if (poses.empty()) return out;
  std::vector<double> theta(poses.size());
  theta[0] = poses[0].theta_rad;
  for (size_t i = 1; i < poses.size(); ++i) theta[i] = unwrap_angle(theta[i - 1], poses[i].theta_rad);
  const double half = 0.5 * window_s;
  size_t lo = 0, hi = 0;
  out.reserve(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    const double t = poses[i].t_s;
    while (poses[lo].t_s < t - half) ++lo;
    while (hi + 1 < poses.size() && poses[hi + 1].t_s <= t + half) ++hi;
    const size_t n = hi - lo + 1;
    if (n < 3) continue;
    double st = 0, stt = 0;
    Vec3 sy = Vec3::Zero(), sty = Vec3::Zero();
    for (size_t k = lo; k <= hi; ++k) {
      const double dt = poses[k].t_s - t;
      const Vec3 y(poses[k].pos_m.x(), poses[k].pos_m.y(), theta[k]);
      st += dt;
      stt += dt * dt;
      sy += y;
      sty += dt * y;
    }
    const double c = static_cast<double>(n);
    const double den = stt - st * st / c;
    if (den <= 0.0) continue;
    const Vec3 slope = (sty - st * sy / c) / den;
    const double ct = std::cos(poses[i].theta_rad), sn = std::sin(poses[i].theta_rad);
    LocalVelocitySample s;
    s.t_s = t;
    s.vel = Vec3(ct * slope.x() + sn * slope.y(), -sn * slope.x() + ct * slope.y(), slope.z());
    out.push_back(s);
  }
  return out;
}

TrackingReport track_velocity(std::span<const LocalVelocitySample> reference,
                              std::span<const LocalVelocitySample> measured, const VelocityOptions& options) {
  TrackingReport report;
  if (reference.empty() || measured.empty()) return report;
  const double t0 = std::max(reference.front().t_s, measured.front().t_s);
  const double t1 = std::min(reference.back().t_s, measured.back().t_s);
  if (t1 <= t0) return report;
  const double dt = options.grid_dt_s;
  const auto n = static_cast<size_t>(std::floor((t1 - t0) / dt)) + 1;
  const auto max_lag = static_cast<long>(std::lround(options.max_lag_s / dt));
  for (Axis axis : kAxes) {
    const int a = static_cast<int>(axis);
    const double scale = axis_scale(axis);
    const std::vector<double> ref = on_grid(reference, a, t0, dt, n, options.max_gap_s);
    const std::vector<double> meas = on_grid(measured, a, t0, dt, n, options.max_gap_s);
    AxisMetrics& m = report.axes[static_cast<size_t>(a)];
    double sum2 = 0, sr = 0, srr = 0;
    for (size_t k = 0; k < n; ++k) {
      if (std::isnan(ref[k]) || std::isnan(meas[k])) continue;
      const double e = meas[k] - ref[k];
      sum2 += e * e;
      m.max_abs_error = std::max(m.max_abs_error, std::abs(e));
      sr += ref[k];
      srr += ref[k] * ref[k];
      ++m.samples;
    }
    if (m.samples == 0) continue;
    const double c = static_cast<double>(m.samples);
    m.rmse = std::sqrt(sum2 / c);
    const double ref_sigma = std::sqrt(std::max(0.0, srr / c - (sr / c) * (sr / c)));
    m.latency_s = kNaN;
    m.peak_correlation = kNaN;
    m.rmse_aligned = m.rmse;
    if (ref_sigma >= options.min_variation * scale) {
      long best = 0;
      double best_c = -2.0;
      std::vector<double> corr(static_cast<size_t>(2 * max_lag + 1), kNaN);
      for (long lag = -max_lag; lag <= max_lag; ++lag) {
        const double cc = correlation(ref, meas, lag);
        corr[static_cast<size_t>(lag + max_lag)] = cc;
        if (!std::isnan(cc) && cc > best_c) {
          best_c = cc;
          best = lag;
        }
      }
      if (best_c > -2.0) {
        // Parabolic refinement through the peak and its neighbours.
        double frac = 0.0;
        if (best > -max_lag && best < max_lag) {
          const double y0 = corr[static_cast<size_t>(best - 1 + max_lag)];
          const double y1 = best_c;
          const double y2 = corr[static_cast<size_t>(best + 1 + max_lag)];
          const double den = y0 - 2.0 * y1 + y2;
          if (!std::isnan(y0) && !std::isnan(y2) && den < 0.0) frac = std::clamp(0.5 * (y0 - y2) / den, -0.5, 0.5);
        }
        const double lag_samples = static_cast<double>(best) + frac;
        m.latency_s = lag_samples * dt;
        m.peak_correlation = best_c;
        m.rmse_aligned = rmse_at(ref, meas, lag_samples);
      }
    }

    // Segments between held command levels.
    const auto min_len = static_cast<size_t>(std::ceil(options.plateau_hold_s / dt));
    const std::vector<Plateau> levels = plateaus(ref, options.plateau_tol * scale, std::max<size_t>(min_len, 2));
    for (size_t p = 0; p + 1 < levels.size(); ++p) {
      const Plateau& from = levels[p];
      const Plateau& to = levels[p + 1];
      const double step = to.level - from.level;
      if (std::abs(step) < options.min_step * scale) continue;
      const double dir = step > 0 ? 1.0 : -1.0;
      const size_t k0 = from.end - 1;
      const size_t k1 = to.end;
      StepSegment seg;
      seg.axis = axis;
      seg.t_start_s = t0 + dt * static_cast<double>(k0);
      seg.t_end_s = t0 + dt * static_cast<double>(k1 - 1);
      seg.from = from.level;
      seg.to = to.level;
      const double lo_level = from.level + 0.1 * step, hi_level = from.level + 0.9 * step;
      const double c10 = first_crossing(ref, k0, k1, lo_level, dir);
      const double c90 = first_crossing(ref, k0, k1, hi_level, dir);
      seg.cmd_rise_time_s = (c90 - c10) * dt;
      const double m10 = first_crossing(meas, k0, k1, lo_level, dir);
      const double m90 = std::isnan(m10) ? kNaN : first_crossing(meas, static_cast<size_t>(m10), k1, hi_level, dir);
      seg.rise_time_s = (m90 - m10) * dt;
      double peak = 0.0;
      for (size_t k = k0; k < k1; ++k) {
        if (!std::isnan(meas[k])) peak = std::max(peak, (meas[k] - to.level) * dir);
      }
      seg.overshoot = peak / std::abs(step);
      const double band = std::max(options.settle_fraction * std::abs(step), options.settle_min * scale);
      size_t last_out = k0;
      bool ends_inside = false;
      for (size_t k = k0; k < k1; ++k) {
        if (std::isnan(meas[k])) continue;
        const bool inside = std::abs(meas[k] - to.level) <= band;
        if (!inside) last_out = k;
        ends_inside = inside;
      }
      seg.settling_time_s = ends_inside ? dt * static_cast<double>(last_out + 1 - k0) : kNaN;
      report.segments.push_back(seg);
    }
  }
  std::sort(report.segments.begin(), report.segments.end(),
            [](const StepSegment& x, const StepSegment& y) { return x.t_start_s < y.t_start_s; });
  return report;
}

}  // namespace kickscope::analysis
