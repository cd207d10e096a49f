// Dead time and first-order response per axis from the reference's onsets (see dead_time.h).
#include "kickscope/analyzer/dead_time.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <vector>

#include "kickscope/core/units.h"
#include "quantile.h"

namespace kickscope::analysis {

namespace {

double axis_scale(size_t axis) {
  return axis == 2 ? 5.0 : 1.0;
}

/// A series on the grid t0 + k dt as it is read: held at its last sample (a command) or interpolated linearly;
/// NaN before the series, after it, and across gaps longer than max_gap_s.
class Cursor {
 public:
  Cursor(const VelocitySeries& series, double t0, double dt, double max_gap_s, bool hold)
      : read_(series()), t0_(t0), dt_(dt), max_gap_s_(max_gap_s), hold_(hold) {
    have_a_ = read_(a_);
    have_b_ = have_a_ && read_(b_);
  }
  /// Where the series resumes when the grid point just read lies in a gap of it (before its first sample or
  /// between two samples further apart than max_gap_s): its next sample's time; otherwise -infinity.
  double resumes_at() const {
    const double t = t0_ + dt_ * static_cast<double>(k_ - 1);
    if (!have_a_ || !have_b_) return -std::numeric_limits<double>::infinity();
    if (t < a_.t_s) return a_.t_s;
    return b_.t_s - a_.t_s > max_gap_s_ ? b_.t_s : -std::numeric_limits<double>::infinity();
  }
  /// The grid starts again at t0 (the series is not read back: t0 must not lie before the last grid point).
  void restart(double t0) {
    t0_ = t0;
    k_ = 0;
  }
  /// False once the grid is beyond the series' last sample.
  bool next(Vec3& out) {
    const double t = t0_ + dt_ * static_cast<double>(k_++);
    while (have_b_ && b_.t_s <= t) {
      a_ = b_;
      have_b_ = read_(b_);
    }
    out = Vec3::Constant(kNaN);
    if (!have_a_) return false;
    if (!have_b_) {
      if (std::abs(a_.t_s - t) < 1e-9) out = a_.vel;
      return t <= a_.t_s + 1e-9;
    }
    if (t < a_.t_s || b_.t_s - a_.t_s > max_gap_s_) return true;
    if (hold_) {
      out = a_.vel;
    } else {
      const double u = (t - a_.t_s) / (b_.t_s - a_.t_s);
      out = a_.vel + u * (b_.vel - a_.vel);
    }
    return true;
  }

 private:
  VelocityReader read_;
  double t0_, dt_, max_gap_s_;
  bool hold_;
  size_t k_ = 0;
  LocalVelocitySample a_, b_;  // a_ the last sample at or before the grid time, b_ the next one
  bool have_a_ = false, have_b_ = false;
};

double first_time(const VelocitySeries& s) {
  LocalVelocitySample x;
  return s()(x) ? x.t_s : kNaN;
}

/// The limiter on the grid: the reference the robot's controller follows for a held command.
class Limiter {
 public:
  Limiter(const LimiterModel& m, double dt) : m_(m), dt_(dt) {}
  /// The shaped command and whether the command asks for more than the limiter allows.
  Vec3 shape(const Vec3& cmd, bool& saturated) {
    saturated = false;
    if (cmd.hasNaN()) {
      have_ = false;
      return Vec3::Constant(kNaN);
    }
    Vec2 target = cmd.head<2>();
    const double speed = target.norm();
    if (speed > m_.max_vel_mps) {
      target *= m_.max_vel_mps / speed;
      saturated = true;
    }
    double target_w = cmd.z();
    if (std::abs(target_w) > m_.max_omega_radps) {
      target_w = std::copysign(m_.max_omega_radps, target_w);
      saturated = true;
    }
    if (!have_) {
      v_ = target;
      w_ = target_w;
      have_ = true;
    } else {
      const Vec2 dv = target - v_;
      const double step = m_.max_acc_mps2 * dt_;
      v_ = dv.norm() <= step ? target : Vec2(v_ + dv * (step / dv.norm()));
      w_ += std::clamp(target_w - w_, -m_.max_alpha_radps2 * dt_, m_.max_alpha_radps2 * dt_);
    }
    return Vec3(v_.x(), v_.y(), w_);
  }

 private:
  LimiterModel m_;
  double dt_;
  bool have_ = false;
  Vec2 v_ = Vec2::Zero();
  double w_ = 0.0;
};

/// One onset: the reference and the measured signal around it.
struct Event {
  std::vector<float> ref;   // points [onset - ref_before, onset + ref_after]
  std::vector<float> meas;  // points [onset - base_before, onset + meas_after]
  double level = 0.0;       // the reference's level before the onset
  double step = 0.0;        // its largest move from there within the step window (signed)
};

struct Point {
  Vec3 ref, meas, raw;
  bool saturated = false;
};

/// The event windows in grid points, from the options. Around an onset at point o: the baselines are the means
/// over [o - base_before, o - base_end] (before any response, the smoothing included); crossings are searched
/// from o + d_min to o + d_max; the error after removing the dead time is taken over [o - base_end, o + d +
/// error_after].
struct Layout {
  long base_before, base_end;
  long d_min, d_max;
  long error_after;
  long half_kernel;
  long ref_before, ref_after, meas_after;
  long quiet, step_window, sharp, still;
};

Layout layout_of(const DeadTimeOptions& o) {
  const auto pts = [&](double s) { return std::lround(s / o.grid_dt_s); };
  Layout l{};
  l.half_kernel = pts(0.5 * o.measured_window_s);
  l.base_end = std::max(1L, l.half_kernel);
  l.base_before = std::max(l.base_end + std::max(4L, pts(0.05)), -l.d_min + pts(o.kink_window_s) + l.half_kernel + 2);
  l.d_min = pts(o.min_dead_time_s);
  l.d_max = pts(o.max_dead_time_s);
  l.error_after = pts(o.error_window_s);
  l.meas_after = l.d_max + std::max(l.error_after, pts(o.kink_window_s) + l.half_kernel + 2);
  l.ref_before = l.base_before + l.d_max + l.half_kernel + 1;
  l.ref_after = l.meas_after - std::min(0L, l.d_min) + l.half_kernel + 1;
  l.quiet = std::max(l.base_before, pts(o.quiet_s));
  l.step_window = std::max(1L, pts(o.step_window_s));
  l.sharp = std::max(1L, pts(o.sharp_s));
  l.still = std::min(l.base_before, std::max(1L, pts(o.still_s)));
  return l;
}

/// The weights of a least-squares slope over a window of `window_s`, as a kernel on velocities sampled every dt:
/// proportional to (h^2 - u^2) for |u| < h = window_s / 2 (sums to 1; {1} for no window).
std::vector<double> slope_kernel(double window_s, double dt) {
  const long h = std::lround(0.5 * window_s / dt);
  if (h < 1) return {1.0};
  std::vector<double> w;
  double sum = 0.0;
  for (long u = -h; u <= h; ++u) {
    w.push_back(static_cast<double>(h * h - u * u) + 1e-9);
    sum += w.back();
  }
  for (double& x : w) x /= sum;
  return w;
}

/// Onsets of one axis of the reference as the points arrive, and the events taken from them.
class AxisEvents {
 public:
  AxisEvents(size_t axis, const DeadTimeOptions& o, const Layout& l)
      : axis_(axis),
        tol_(o.quiet_tol * axis_scale(axis)),
        min_step_(o.min_step * axis_scale(axis)),
        still_tol_(o.still_tol * axis_scale(axis)),
        command_(o.reference_is_command),
        l_(l) {}

  /// Point k (its reference value r) has arrived; `at(i)` gives point i of the kept history.
  template <class At>
  void add(long k, double r, const At& at) {
    if (std::isnan(r)) {
      run_ = 0;
      level_ = kNaN;
    } else if (!std::isnan(level_) && std::abs(r - level_) <= tol_) {
      ++run_;
    } else {
      if (!std::isnan(level_) && run_ >= l_.quiet) pending_.push_back({k, level_});
      level_ = r;
      run_ = 1;
    }
    while (!pending_.empty() && pending_.front().onset + std::max(l_.ref_after, l_.step_window) <= k) {
      take(pending_.front(), at);
      pending_.pop_front();
    }
  }

  std::vector<Event> events;
  int64_t onsets = 0, saturated = 0;

 private:
  struct Pending {
    long onset;
    double level;
  };

  template <class At>
  void take(const Pending& p, const At& at) {
    const long o = p.onset;
    double step = 0.0;
    for (long i = o; i <= o + l_.step_window; ++i) {
      const double d = at(i).ref(axis_) - p.level;
      if (std::abs(d) > std::abs(step)) step = d;
    }
    if (!(std::abs(step) >= min_step_)) return;
    // A sharp onset: the command itself jumps by min_step (in the step's direction) within sharp points.
    bool sharp = !command_;
    for (long i = o; i <= o + l_.sharp && !sharp; ++i) {
      sharp = (at(i).raw(axis_) - p.level) * (step > 0.0 ? 1.0 : -1.0) >= min_step_;
    }
    if (!sharp) return;
    ++onsets;
    Event e;
    e.level = p.level;
    e.step = step;
    bool sat = false;
    for (long i = o - l_.ref_before; i <= o + l_.ref_after; ++i) {
      const Point& q = at(i);
      if (std::isnan(q.ref(axis_))) return;
      if (i >= o - l_.base_before && i <= o + l_.step_window) sat = sat || q.saturated;
      e.ref.push_back(static_cast<float>(q.ref(axis_)));
    }
    if (sat) {
      ++saturated;
      return;
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (long i = o - l_.base_before; i <= o + l_.meas_after; ++i) {
      const double m = at(i).meas(axis_);
      if (std::isnan(m)) return;
      e.meas.push_back(static_cast<float>(m));
      if (i >= o - l_.still && i <= o) lo = std::min(lo, m), hi = std::max(hi, m);
    }
    // The robot was at rest on its axis (or moving steadily) before the onset: a response already under way
    // would hide the new one.
    if (hi - lo > still_tol_) return;
    events.push_back(std::move(e));
  }

  size_t axis_;
  double tol_, min_step_, still_tol_;
  bool command_;
  const Layout& l_;
  double level_ = kNaN;
  long run_ = 0;
  std::deque<Pending> pending_;
};

DeadTime fit_axis(const AxisEvents& a, const DeadTimeOptions& o, const Layout& l) {
  DeadTime out;
  const auto unidentified = [&](const char* reason) {
    out.reason = reason;
    return out;
  };
  const size_t n_events = a.events.size();
  const auto keep = static_cast<size_t>(std::ceil((1.0 - o.trim_fraction) * static_cast<double>(n_events)));
  if (keep < static_cast<size_t>(std::max(1, o.min_events))) {
    if (a.onsets > 0 && 2 * a.saturated > a.onsets) return unidentified("commands saturated");
    return unidentified("too little excitation");
  }
  const std::vector<double> kernel = slope_kernel(o.measured_window_s, o.grid_dt_s);
  const long h = static_cast<long>(kernel.size() / 2);
  // The time constants: 0, then response_step_s doubling up to max_response_s.
  std::vector<double> taus{0.0};
  for (double tau = o.response_step_s; o.fit_response && tau > 0.0 && tau <= o.max_response_s + 1e-12; tau *= 2.0) {
    taus.push_back(tau);
  }
  const auto n_tau = static_cast<long>(taus.size());
  // The measured window of every event, fixed for every candidate so that their costs compare: from just before
  // the onset to the end of the event.
  const long j0 = -l.base_end, j1 = l.meas_after;
  const double n = static_cast<double>(j1 - j0 + 1);
  // models[e][t]: the reference deviation of event e through the lag of candidate t, smoothed as the measured
  // signal was; index i + ref_before for reference point i.
  std::vector<std::vector<std::vector<double>>> models(n_events);
  std::vector<double> weight(n_events);
  const auto ref_len = static_cast<size_t>(l.ref_before + l.ref_after + 1);
  std::vector<double> lagged(ref_len);
  for (size_t e = 0; e < n_events; ++e) {
    const Event& ev = a.events[e];
    weight[e] = 1.0 / (ev.step * ev.step);
    models[e].resize(static_cast<size_t>(n_tau));
    for (long t = 0; t < n_tau; ++t) {
      const double tau = taus[static_cast<size_t>(t)];
      const double alpha = t == 0 ? 1.0 : 1.0 - std::exp(-o.grid_dt_s / tau);
      const std::vector<float>& src = ev.ref;
      double y = src[0] - ev.level;
      for (size_t i = 0; i < ref_len; ++i) {
        y += alpha * ((src[i] - ev.level) - y);
        lagged[i] = y;
      }
      std::vector<double>& m = models[e][static_cast<size_t>(t)];
      m.assign(ref_len, 0.0);
      for (auto i = static_cast<size_t>(h); i + static_cast<size_t>(h) < ref_len; ++i) {
        double s = 0.0;
        for (long u = -h; u <= h; ++u) s += kernel[static_cast<size_t>(u + h)] * lagged[i + static_cast<size_t>(u)];
        m[i] = s;
      }
    }
  }
  // Squared error of event e's measured signal against its model t delayed by d points, its offset removed.
  const auto sse = [&](size_t e, long t, long d, long stride = 1) {
    const float* meas = a.events[e].meas.data() + l.base_before;
    const double* m = models[e][static_cast<size_t>(t)].data() + l.ref_before - d;
    double s = 0.0, s2 = 0.0, count = 0.0;
    for (long j = j0; j <= j1; j += stride) {
      const double r = static_cast<double>(meas[j]) - m[j];
      s += r;
      s2 += r * r;
      count += 1.0;
    }
    return (s2 - s * s / count) * static_cast<double>(stride);
  };
  std::vector<double> costs(n_events);
  // The trimmed cost of a candidate: the sum of the `keep` best events' weighted errors.
  const auto trimmed = [&](long t, long d, long stride) {
    for (size_t e = 0; e < n_events; ++e) costs[e] = weight[e] * sse(e, t, d, stride);
    std::nth_element(costs.begin(), costs.begin() + static_cast<std::ptrdiff_t>(keep - 1), costs.end());
    double sum = 0.0;
    for (size_t e = 0; e < keep; ++e) sum += costs[e];
    return sum;
  };
  // Coarse grid of delays (every coarse points, both bounds included), then every point around the best.
  const long coarse = std::max(1L, std::lround(o.coarse_step_s / o.grid_dt_s));
  double best = std::numeric_limits<double>::infinity();
  long best_t = 0, best_d = l.d_min;
  // (The coarse search takes every other time constant and every other point of the windows.)
  for (long t = 0;; t = std::min(n_tau - 1, t + 2)) {
    for (long d = l.d_min;; d = std::min(l.d_max, d + coarse)) {
      const double c = trimmed(t, d, 2);
      if (c < best) best = c, best_t = t, best_d = d;
      if (d == l.d_max) break;
    }
    if (t == n_tau - 1) break;
  }
  const long coarse_t = best_t, coarse_d = best_d;
  best = std::numeric_limits<double>::infinity();
  for (long t = std::max(0L, coarse_t - 1); t <= std::min(n_tau - 1, coarse_t + 1); ++t) {
    for (long d = std::max(l.d_min, coarse_d - coarse); d <= std::min(l.d_max, coarse_d + coarse); ++d) {
      const double c = trimmed(t, d, 1);
      if (c < best) best = c, best_t = t, best_d = d;
    }
  }
  if (best_d <= l.d_min || best_d >= l.d_max) return unidentified("at the search bound");
  // The events kept at the best fit, and the cost of each of them over the delays near it (for the parabola and
  // the bootstrap).
  std::vector<size_t> order(n_events);
  for (size_t e = 0; e < n_events; ++e) order[e] = e, costs[e] = weight[e] * sse(e, best_t, best_d);
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep - 1), order.end(),
                   [&](size_t x, size_t y) { return costs[x] < costs[y]; });
  order.resize(keep);
  const long reach = std::max(2L, std::lround(o.spread_reach_s / o.grid_dt_s));
  const long d_lo = std::max(l.d_min, best_d - reach), d_hi = std::min(l.d_max, best_d + reach);
  std::vector<std::vector<double>> curve(keep, std::vector<double>(static_cast<size_t>(d_hi - d_lo + 1)));
  double sq = 0.0;
  for (size_t k = 0; k < keep; ++k) {
    for (long d = d_lo; d <= d_hi; ++d) curve[k][static_cast<size_t>(d - d_lo)] = sse(order[k], best_t, d);
    sq += curve[k][static_cast<size_t>(best_d - d_lo)];
    for (double& c : curve[k]) c *= weight[order[k]];
  }
  // The minimum of a summed curve, refined by a parabola through its neighbours (points from d_lo).
  std::vector<double> sum(curve.front().size());
  const auto minimum = [&](const auto& pick) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (size_t k = 0; k < keep; ++k) {
      const std::vector<double>& c = curve[pick(k)];
      for (size_t i = 0; i < sum.size(); ++i) sum[i] += c[i];
    }
    const auto i = static_cast<size_t>(std::min_element(sum.begin(), sum.end()) - sum.begin());
    double frac = 0.0;
    if (i > 0 && i + 1 < sum.size()) {
      const double den = sum[i - 1] - 2.0 * sum[i] + sum[i + 1];
      if (den > 0.0) frac = std::clamp(0.5 * (sum[i - 1] - sum[i + 1]) / den, -0.5, 0.5);
    }
    return static_cast<double>(d_lo) + static_cast<double>(i) + frac;
  };
  const double dead = minimum([](size_t k) { return k; });
  if (o.reference_is_command && dead * o.grid_dt_s < -o.max_lead_s) return unidentified("response leads the command");
  // The spread: the interquartile range of the minimum over bootstrap resamples of the kept events.
  const double spread_s =
      bootstrap_iqr(o.bootstrap, keep, [&](const auto& pick) { return minimum(pick) * o.grid_dt_s; });
  out.events = static_cast<int64_t>(keep);
  out.dead_time_s = dead * o.grid_dt_s;
  out.spread_s = spread_s;
  // (A time constant at the largest candidate is no measurement: NaN.)
  if (n_tau == 1 || best_t + 1 < n_tau) out.response_s = taus[static_cast<size_t>(best_t)];
  out.rmse = std::sqrt(sq / (n * static_cast<double>(keep)));
  return out;
}
}  // namespace

std::array<DeadTime, 3> estimate_dead_time(const VelocitySeries& reference, const VelocitySeries& measured,
                                           const DeadTimeOptions& options) {
  std::array<DeadTime, 3> out;
  for (DeadTime& d : out) d.reason = "too little excitation";
  const double t0 = std::max(first_time(reference), first_time(measured));
  if (std::isnan(t0)) return out;
  const Layout l = layout_of(options);
  Cursor ref(reference, t0, options.grid_dt_s, options.max_gap_s, options.reference_is_command);
  Cursor meas(measured, t0, options.grid_dt_s, options.max_gap_s, false);
  Limiter limiter(options.limiter, options.grid_dt_s);
  const bool shape = options.reference_is_command && options.shape;
  std::array<AxisEvents, 3> axes{AxisEvents(0, options, l), AxisEvents(1, options, l), AxisEvents(2, options, l)};
  // The history the events read: the last `keep` points (enough for the widest event window), in a ring.
  const auto keep = static_cast<long>(l.ref_before + l.ref_after + l.quiet + l.step_window + 8);
  std::vector<Point> history(static_cast<size_t>(keep));
  long last = -1;  // the grid index of the newest point
  const auto at = [&](long i) -> const Point& {
    static const Point kNone{Vec3::Constant(kNaN), Vec3::Constant(kNaN), Vec3::Constant(kNaN), false};
    return i <= last - keep ? kNone : history[static_cast<size_t>(i % keep)];
  };
  double grid_t0 = t0;  // the grid's time at point grid_k0
  long grid_k0 = 0;
  double last_t = -std::numeric_limits<double>::infinity();
  for (long k = 0;; ++k) {
    Point& p = history[static_cast<size_t>(k % keep)];
    const bool more_ref = ref.next(p.ref), more_meas = meas.next(p.meas);
    if (!more_ref || !more_meas) break;
    // Across a gap longer than the history (a sample far from the others), the grid starts again where every
    // series has resumed: the history is emptied and the onsets' levels are reset.
    const double t = grid_t0 + options.grid_dt_s * static_cast<double>(k - grid_k0);
    if (!(t > last_t)) break;  // times so large that the grid no longer advances
    last_t = t;
    const double resume = std::max(ref.resumes_at(), meas.resumes_at());
    if (resume - t > static_cast<double>(keep) * options.grid_dt_s) {
      const Point none{Vec3::Constant(kNaN), Vec3::Constant(kNaN), Vec3::Constant(kNaN), false};
      std::fill(history.begin(), history.end(), none);
      last = k;
      for (size_t a = 0; a < 3; ++a) axes[a].add(k, kNaN, at);
      grid_t0 = resume;
      grid_k0 = k + 1;
      ref.restart(resume);
      meas.restart(resume);
      continue;
    }
    p.raw = p.ref;
    p.saturated = false;
    if (shape) p.ref = limiter.shape(p.ref, p.saturated);
    last = k;
    for (size_t a = 0; a < 3; ++a) axes[a].add(k, p.ref(static_cast<Eigen::Index>(a)), at);
  }
  for (size_t a = 0; a < 3; ++a) out[a] = fit_axis(axes[a], options, l);
  return out;
}

}  // namespace kickscope::analysis
