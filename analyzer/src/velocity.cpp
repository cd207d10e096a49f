// Velocity-tracking metrics (see velocity.h): vision to local velocity, common grid, errors, latency, segments.
#include "kickscope/analyzer/velocity.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>

#include <unsupported/Eigen/FFT>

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

/// Whether a series varies over the points of a correlation: its variance times the count (sum_sq - sum^2 / count)
/// is more than 1e-9 of its sum of squares. Below that the one-pass variance is mostly rounding (it gave
/// correlations of 1.2 on a near-constant overlap), and the series does not vary in any sense that matters.
bool varies(double count_times_variance, double sum_sq) {
  return count_times_variance > 1e-9 * sum_sq;
}

/// Normalised cross-correlation of ref[k] with meas[k + lag] over the points where both exist.
double correlation(std::span<const double> ref, std::span<const double> meas, long lag) {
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
  if (!varies(vr, srr) || !varies(vm, smm)) return kNaN;
  return cov / std::sqrt(vr * vm);
}

/// The normalised cross-correlation of `correlation` for every lag in [-max_lag, max_lag] (index lag + max_lag),
/// from its six sums per lag: the count, and the sums of r, r^2, m, m^2 and r m, over the points where both
/// exist. Each sum is a cross-correlation of two series that are zero where a value is missing. They are computed
/// in blocks of nfft - 2 max_lag reference points against the measured points within max_lag of the block
/// (overlap-save), with the spectra's products summed over the blocks and one inverse transform per sum:
/// O(n log nfft) instead of the direct O(n max_lag). Where one side of a block is complete, its presence is the
/// same box in every such block, so the other side's values and squares are summed over those blocks first (in the
/// time domain for the squares) and transformed once: a complete block costs two transforms, not six. Accurate to
/// rounding (about 1e-12 of the correlation).
std::vector<double> correlations_in_frequency_domain(std::span<const double> ref, std::span<const double> meas,
                                                     long max_lag) {
  using Complex = std::complex<double>;
  using Spectrum = std::vector<Complex>;
  const size_t n = ref.size();
  const auto lags = static_cast<size_t>(2 * max_lag + 1);
  const auto m_lag = static_cast<size_t>(max_lag);
  size_t nfft = std::bit_ceil(std::max<size_t>(4 * lags, 64));
  if (n + lags - 1 < nfft) nfft = std::bit_ceil(std::max<size_t>(n + lags - 1, 16));  // one block holds it all
  const size_t block = nfft - (lags - 1);
  const size_t window = block + lags - 1;  // measured points a block's reference points meet
  const size_t bins = nfft / 2 + 1;

  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
  const auto transform = [&](const std::vector<double>& x) {
    Spectrum f;
    fft.fwd(f, x);
    return f;
  };
  const auto box = [&](size_t len) {
    std::vector<double> x(nfft, 0.0);
    std::fill_n(x.begin(), len, 1.0);
    return transform(x);
  };
  const Spectrum ref_box = box(block), meas_box = box(window);
  const auto mac = [&](Spectrum& acc, const Spectrum& x, const Spectrum& y) {
    for (size_t k = 0; k < bins; ++k) acc[k] += std::conj(x[k]) * y[k];
  };

  Spectrum rm(bins), r(bins), rr(bins), m(bins), mm(bins), count(bins);
  // Sums over the blocks whose other side is complete: spectra of r and m, squares in the time domain.
  Spectrum r_full_meas(bins), m_full_ref(bins);
  std::vector<double> rr_full_meas(nfft, 0.0), mm_full_ref(nfft, 0.0);
  double blocks_both_full = 0.0;

  std::vector<double> r0(nfft), r2(nfft), wr(nfft), m0(nfft), m2(nfft), wm(nfft);
  for (size_t start = 0; start < n; start += block) {
    bool ref_full = true, meas_full = true;
    for (size_t j = 0; j < nfft; ++j) {
      const double x = j < block && start + j < n ? ref[start + j] : kNaN;
      const bool have = !std::isnan(x);
      ref_full = ref_full && (have || j >= block);
      r0[j] = have ? x : 0.0;
      r2[j] = have ? x * x : 0.0;
      wr[j] = have ? 1.0 : 0.0;
      // meas[start - max_lag + j]: the block's points and max_lag on either side.
      const bool in = j < window && start + j >= m_lag && start + j - m_lag < n;
      const double y = in ? meas[start + j - m_lag] : kNaN;
      const bool have_m = !std::isnan(y);
      meas_full = meas_full && (have_m || j >= window);
      m0[j] = have_m ? y : 0.0;
      m2[j] = have_m ? y * y : 0.0;
      wm[j] = have_m ? 1.0 : 0.0;
    }
    const Spectrum fr = transform(r0), fm = transform(m0);
    mac(rm, fr, fm);
    const Spectrum fwr = ref_full ? Spectrum() : transform(wr);
    const Spectrum fwm = meas_full ? Spectrum() : transform(wm);
    if (meas_full) {
      for (size_t k = 0; k < bins; ++k) r_full_meas[k] += fr[k];
      for (size_t j = 0; j < nfft; ++j) rr_full_meas[j] += r2[j];
    } else {
      mac(r, fr, fwm);
      mac(rr, transform(r2), fwm);
    }
    if (ref_full) {
      for (size_t k = 0; k < bins; ++k) m_full_ref[k] += fm[k];
      for (size_t j = 0; j < nfft; ++j) mm_full_ref[j] += m2[j];
    } else {
      mac(m, fwr, fm);
      mac(mm, fwr, transform(m2));
    }
    if (ref_full && meas_full) {
      blocks_both_full += 1.0;
    } else {
      mac(count, ref_full ? ref_box : fwr, meas_full ? meas_box : fwm);
    }
  }
  mac(r, r_full_meas, meas_box);
  mac(rr, transform(rr_full_meas), meas_box);
  mac(m, ref_box, m_full_ref);
  mac(mm, ref_box, transform(mm_full_ref));
  for (size_t k = 0; k < bins; ++k) count[k] += blocks_both_full * std::conj(ref_box[k]) * meas_box[k];

  const auto inverse = [&](const Spectrum& f) {
    std::vector<double> x;
    fft.inv(x, f, static_cast<Eigen::Index>(nfft));
    return x;
  };
  const std::vector<double> s_rm = inverse(rm), s_r = inverse(r), s_rr = inverse(rr), s_m = inverse(m),
                            s_mm = inverse(mm), s_count = inverse(count);
  std::vector<double> out(lags, kNaN);
  for (size_t d = 0; d < lags; ++d) {
    const double c = std::round(s_count[d]);
    if (c < 3.0) continue;
    const double cov = s_rm[d] - s_r[d] * s_m[d] / c;
    const double vr = s_rr[d] - s_r[d] * s_r[d] / c;
    const double vm = s_mm[d] - s_m[d] * s_m[d] / c;
    if (!varies(vr, s_rr[d]) || !varies(vm, s_mm[d])) continue;
    out[d] = cov / std::sqrt(vr * vm);
  }
  return out;
}

}  // namespace

std::optional<LagPeak> correlation_peak(std::span<const double> ref, std::span<const double> meas, long max_lag) {
  assert(ref.size() == meas.size() && max_lag >= 0);
  // The frequency-domain correlations pick the candidates: every lag within kCandidateMargin of their maximum
  // (about a million times their error) gets its direct value, so the peak is the direct search's. Where they
  // have no value at all, neither has the direct search (but for a variance within rounding of the threshold of
  // `varies`); searching directly then would cost O(n max_lag) for nothing.
  constexpr double kCandidateMargin = 1e-6;
  const auto lags = static_cast<size_t>(2 * max_lag + 1);
  std::vector<double> exact(lags, kNaN);
  std::vector<bool> known(lags, false);
  const auto direct = [&](long lag) {
    const auto i = static_cast<size_t>(lag + max_lag);
    if (!known[i]) {
      exact[i] = correlation(ref, meas, lag);
      known[i] = true;
    }
    return exact[i];
  };
  const std::vector<double> approx = correlations_in_frequency_domain(ref, meas, max_lag);
  double approx_best = kNaN;
  for (double c : approx) {
    if (!std::isnan(c) && !(c <= approx_best)) approx_best = c;
  }
  std::optional<LagPeak> peak;
  if (std::isnan(approx_best)) return peak;
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    if (!(approx[static_cast<size_t>(lag + max_lag)] >= approx_best - kCandidateMargin)) continue;
    const double e = direct(lag);
    if (!std::isnan(e) && (!peak || e > peak->at)) peak = LagPeak{lag, e, kNaN, kNaN};
  }
  if (!peak) return std::nullopt;
  if (peak->lag > -max_lag) peak->before = direct(peak->lag - 1);
  if (peak->lag < max_lag) peak->after = direct(peak->lag + 1);
  return peak;
}

namespace {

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

/// Maximal runs of at least min_len points whose range is within 2 tol, found greedily from the left: from each
/// start the run extends as far as it can; a long enough run is kept and the scan goes on after it, else it goes
/// on at the next point. The run's end never moves back as its start moves on, so the minimum and maximum of the
/// run are kept in monotonic queues: O(n), where extending from every start again was O(n min_len) (and
/// std::deque for the queues cost as much as that).
std::vector<Plateau> plateaus(const std::vector<double>& r, double tol, size_t min_len) {
  std::vector<Plateau> out;
  // Monotonic queues of indices into the run [i, j): increasing minima and decreasing maxima. Each is a vector
  // whose front is at its head index (indices only ever leave at the front or the back).
  struct Queue {
    std::vector<size_t> at;
    size_t head = 0;
    size_t front() const { return at[head]; }
  };
  Queue lo, hi;
  const auto push = [&](size_t k) {
    while (lo.at.size() > lo.head && r[lo.at.back()] >= r[k]) lo.at.pop_back();
    lo.at.push_back(k);
    while (hi.at.size() > hi.head && r[hi.at.back()] <= r[k]) hi.at.pop_back();
    hi.at.push_back(k);
  };
  size_t i = 0, j = 0;
  while (i < r.size()) {
    if (std::isnan(r[i])) {
      ++i;
      continue;
    }
    if (j <= i) {
      for (Queue* q : {&lo, &hi}) {
        q->at.clear();
        q->head = 0;
      }
      push(i);
      j = i + 1;
    }
    while (j < r.size() && !std::isnan(r[j]) &&
           std::max(r[hi.front()], r[j]) - std::min(r[lo.front()], r[j]) <= 2.0 * tol) {
      push(j++);
    }
    if (j - i >= min_len) {
      out.push_back({i, j, 0.5 * (r[lo.front()] + r[hi.front()])});
      i = j;
    } else {
      if (lo.front() == i) ++lo.head;
      if (hi.front() == i) ++hi.head;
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
    double sum2 = 0, sr = 0, srr = 0, max_abs = 0;
    int64_t samples = 0;
    for (size_t k = 0; k < n; ++k) {
      if (std::isnan(ref[k]) || std::isnan(meas[k])) continue;
      const double e = meas[k] - ref[k];
      sum2 += e * e;
      max_abs = std::max(max_abs, std::abs(e));
      sr += ref[k];
      srr += ref[k] * ref[k];
      ++samples;
    }
    m.max_abs_error = max_abs;
    m.samples = samples;
    if (m.samples == 0) continue;
    const double c = static_cast<double>(m.samples);
    m.rmse = std::sqrt(sum2 / c);
    const double ref_sigma = std::sqrt(std::max(0.0, srr / c - (sr / c) * (sr / c)));
    m.latency_s = kNaN;
    m.peak_correlation = kNaN;
    m.rmse_aligned = m.rmse;
    if (ref_sigma >= options.min_variation * scale) {
      if (const auto peak = correlation_peak(ref, meas, max_lag)) {
        // Parabolic refinement through the peak and its neighbours.
        double frac = 0.0;
        const double y0 = peak->before, y1 = peak->at, y2 = peak->after;
        const double den = y0 - 2.0 * y1 + y2;
        if (!std::isnan(y0) && !std::isnan(y2) && den < 0.0) frac = std::clamp(0.5 * (y0 - y2) / den, -0.5, 0.5);
        const double lag_samples = static_cast<double>(peak->lag) + frac;
        m.latency_s = lag_samples * dt;
        m.peak_correlation = peak->at;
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
