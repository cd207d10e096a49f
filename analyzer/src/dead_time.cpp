// Dead time and first-order response per axis from the reference's onsets (see dead_time.h).
#include "kickscope/analyzer/dead_time.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Cholesky>

#include "kickscope/core/units.h"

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

/// The first point (from `from`, before `to`) where sign * (x - base) reaches `level`, interpolated linearly.
std::optional<double> crossing(const double* x, long from, long to, double base, double sign, double level) {
  for (long i = from + 1; i < to; ++i) {
    const double a = sign * (x[i - 1] - base), b = sign * (x[i] - base);
    if (b >= level && a < level) return static_cast<double>(i - 1) + (level - a) / (b - a);
  }
  return std::nullopt;
}

/// One event's figures in grid points: the dead time (the measured signal's kink after the reference's), the
/// response (the extra delay of the half-step crossing beyond it; NaN if not reached), and the squared error of
/// the measured signal against the reference delayed by the dead time.
struct EventFit {
  double dead = kNaN;
  double response = kNaN;
  double sse = 0.0;
  long count = 0;
  bool at_bound = false;
  bool followed = false;
};

/// A kink search: for each candidate point t1 in [lo, hi], a line before it and a change of slope from it on
/// (smoothed by `kernel` as the signal was), fitted by least squares over half_window points either side plus the
/// kernel's half width. The change must have the step's sign and lie within [min_change, max_change] per point,
/// the slope before it within max_before. The best t1 (fractional, by a parabola through its neighbours),
/// or nullopt with at_bound when it lies at lo or hi.
struct Kink {
  double at = kNaN;
  bool at_bound = false;
};

std::optional<Kink> best_kink(const float* y, long y_lo, long y_hi, long lo, long hi, long half_window,
                              const std::vector<double>& kernel, double sign, double min_change, double max_change,
                              double max_before) {
  const long h = static_cast<long>(kernel.size() / 2);
  // The smoothed hinge depends on j - t1 only: bend[j - t1 + reach].
  const long reach = half_window + h;
  std::vector<double> bends(static_cast<size_t>(2 * reach + 1), 0.0);
  for (long d = -reach; d <= reach; ++d) {
    double bend = 0.0;
    for (long u = -h; u <= h; ++u)
      bend += kernel[static_cast<size_t>(u + h)] * std::max(0.0, static_cast<double>(d + u));
    bends[static_cast<size_t>(d + reach)] = bend;
  }
  std::vector<double> sse;
  for (long t1 = lo; t1 <= hi; ++t1) {
    const long j0 = std::max(y_lo, t1 - half_window - h), j1 = std::min(y_hi, t1 + half_window + h);
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double yy = 0.0;
    for (long j = j0; j <= j1; ++j) {
      const Eigen::Vector3d x(1.0, static_cast<double>(j - t1), bends[static_cast<size_t>(j - t1 + reach)]);
      a += x * x.transpose();
      b += x * static_cast<double>(y[j]);
      yy += static_cast<double>(y[j]) * y[j];
    }
    const Eigen::Vector3d c = a.ldlt().solve(b);
    const double err = yy - 2.0 * c.dot(b) + c.dot(a * c);
    const bool ok = sign * c(2) >= min_change && sign * c(2) <= max_change && std::abs(c(1)) <= max_before;
    sse.push_back(ok ? err : std::numeric_limits<double>::infinity());
  }
  const auto it = std::min_element(sse.begin(), sse.end());
  if (!std::isfinite(*it)) return std::nullopt;
  const auto i = static_cast<size_t>(it - sse.begin());
  Kink k;
  if (i == 0 || i + 1 >= sse.size()) {
    k.at_bound = true;
    return k;
  }
  double frac = 0.0;
  if (std::isfinite(sse[i - 1]) && std::isfinite(sse[i + 1])) {
    const double den = sse[i - 1] - 2.0 * sse[i] + sse[i + 1];
    if (den > 0.0) frac = std::clamp(0.5 * (sse[i - 1] - sse[i + 1]) / den, -0.5, 0.5);
  }
  k.at = static_cast<double>(lo + static_cast<long>(i)) + frac;
  return k;
}

/// One event: the reference's kink (a command's: where the limiter's ramp starts; a measured reference's: fitted
/// as the response is), then the response's kink within the dead-time search after it. A response like the
/// limiter's ramp counts: a change between 0.4 and 1.3 times its slope (`ramp_slope` per point), from a slope
/// below 0.3 times it; anything else (blocked, pushed, already moving) is no response to this onset.
EventFit fit_event(const Event& e, const std::vector<double>& kernel, const Layout& l, long half_window,
                   double ramp_slope, bool reference_is_command) {
  EventFit fit;
  const float* ref = e.ref.data() + l.ref_before;
  const float* meas = e.meas.data() + l.base_before;
  const double sign = e.step > 0.0 ? 1.0 : -1.0;
  double kink = 0.0;
  if (reference_is_command) {
    long k = 0;
    while (k > -l.base_end && std::abs(ref[k] - ref[k - 1]) > 1e-6) --k;
    kink = static_cast<double>(k);
  } else {
    const std::vector<double> none{1.0};
    const auto k = best_kink(ref, -l.ref_before, l.ref_after, -l.base_end, l.step_window / 2, half_window, none, sign,
                             0.4 * ramp_slope, 1.3 * ramp_slope, 0.3 * ramp_slope);
    if (!k || k->at_bound) return fit;
    kink = k->at;
  }
  const long k0 = std::lround(kink);
  const auto m = best_kink(meas, -l.base_before, l.meas_after, k0 + l.d_min, k0 + l.d_max, half_window, kernel, sign,
                           0.4 * ramp_slope, 1.3 * ramp_slope, 0.3 * ramp_slope);
  if (!m) return fit;
  fit.followed = true;
  if (m->at_bound) {
    fit.at_bound = true;
    return fit;
  }
  fit.dead = m->at - kink;
  // The response and the error after removing the dead time, from the levels before the onset.
  const std::vector<double> v(e.meas.begin(), e.meas.end());
  const double* mp = v.data() + l.base_before;
  std::vector<double> r(e.ref.begin(), e.ref.end());
  const double* rp = r.data() + l.ref_before;
  const long d = std::lround(fit.dead);
  double m0 = 0.0, r0 = 0.0;
  long count = 0;
  for (long j = k0 - l.base_end; j <= k0; ++j) {
    m0 += mp[j];
    r0 += rp[j];
    ++count;
  }
  m0 /= static_cast<double>(count);
  r0 /= static_cast<double>(count);
  const double half = 0.5 * std::abs(e.step);
  const auto ref_half = crossing(rp, k0, l.meas_after, r0, sign, half);
  if (ref_half) {
    if (const auto meas_half = crossing(mp, k0 + d, l.meas_after, m0, sign, half)) {
      fit.response = std::max(0.0, *meas_half - *ref_half - fit.dead);
    }
  }
  for (long j = k0; j <= std::min(l.meas_after, k0 + d + 2 * half_window); ++j) {
    const double err = (mp[j] - m0) - (rp[j - d] - r0);
    fit.sse += err * err;
    ++fit.count;
  }
  return fit;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(v.size() - 1, lo + 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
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

DeadTime fit_axis(size_t axis, const AxisEvents& a, const DeadTimeOptions& o, const Layout& l) {
  DeadTime out;
  const auto unidentified = [&](const char* reason) {
    out.reason = reason;
    return out;
  };
  if (a.onsets > 0 && 2 * a.saturated > a.onsets) return unidentified("commands saturated");
  const std::vector<double> kernel = slope_kernel(o.measured_window_s, o.grid_dt_s);
  const long half_window = std::max(4L, std::lround(o.kink_window_s / o.grid_dt_s));
  // The limiter's ramp per grid point (for a measured reference: as steep as the threshold allows).
  const double ramp_slope = (axis == 2 ? o.limiter.max_alpha_radps2 : o.limiter.max_acc_mps2) * o.grid_dt_s;
  std::vector<double> dead, response;
  double sse = 0.0;
  long points = 0;
  int64_t at_bound = 0;
  for (const Event& e : a.events) {
    const EventFit f = fit_event(e, kernel, l, half_window, ramp_slope, o.reference_is_command);
    if (f.at_bound) ++at_bound;
    if (f.at_bound || !f.followed) continue;
    dead.push_back(f.dead * o.grid_dt_s);
    if (!std::isnan(f.response)) response.push_back(f.response * o.grid_dt_s);
    sse += f.sse;
    points += f.count;
  }
  out.events = static_cast<int64_t>(dead.size());
  if (out.events < o.min_events) {
    out.events = 0;
    return unidentified(at_bound > static_cast<int64_t>(dead.size()) ? "at the search bound" : "too little excitation");
  }
  // The most common dead time: the centre of the densest 2 cluster_s wide stretch of the events' dead times, and
  // the events within +-cluster_s of it; the others were not followed cleanly (blocked, pushed, an earlier motion).
  std::sort(dead.begin(), dead.end());
  size_t best_lo = 0, best_hi = 0;
  for (size_t i = 0, j = 0; i < dead.size(); ++i) {
    while (dead[j] < dead[i] - 2.0 * o.cluster_s) ++j;
    if (i + 1 - j > best_hi - best_lo) best_lo = j, best_hi = i + 1;
  }
  const double centre = quantile(std::vector<double>(dead.begin() + static_cast<std::ptrdiff_t>(best_lo),
                                                     dead.begin() + static_cast<std::ptrdiff_t>(best_hi)),
                                 0.5);
  std::vector<double> cluster;
  for (double d : dead) {
    if (std::abs(d - centre) <= o.cluster_s) cluster.push_back(d);
  }
  const double median = quantile(cluster, 0.5);
  if (median <= o.min_dead_time_s + o.grid_dt_s || median >= o.max_dead_time_s - o.grid_dt_s) {
    out.events = 0;
    return unidentified("at the search bound");
  }
  out.events = static_cast<int64_t>(cluster.size());
  if (out.events < o.min_events) {
    out.events = 0;
    return unidentified("too little excitation");
  }
  out.dead_time_s = median;
  out.spread_s = quantile(cluster, 0.75) - quantile(cluster, 0.25);
  if (!response.empty()) out.response_s = quantile(response, 0.5);
  if (points > 0) out.rmse = std::sqrt(sse / static_cast<double>(points));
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
  // The history the events read: the points since `base` (enough for the widest event window).
  std::deque<Point> history;
  long base = 0;
  const auto keep = static_cast<size_t>(l.ref_before + l.ref_after + l.quiet + l.step_window + 8);
  const auto at = [&](long i) -> const Point& {
    static const Point kNone{Vec3::Constant(kNaN), Vec3::Constant(kNaN), Vec3::Constant(kNaN), false};
    return i < base ? kNone : history[static_cast<size_t>(i - base)];
  };
  for (long k = 0;; ++k) {
    Point p;
    const bool more_ref = ref.next(p.ref), more_meas = meas.next(p.meas);
    if (!more_ref || !more_meas) break;
    p.raw = p.ref;
    if (shape) p.ref = limiter.shape(p.ref, p.saturated);
    history.push_back(p);
    if (history.size() > keep) {
      history.pop_front();
      ++base;
    }
    for (size_t a = 0; a < 3; ++a) axes[a].add(k, p.ref(static_cast<Eigen::Index>(a)), at);
  }
  for (size_t a = 0; a < 3; ++a) out[a] = fit_axis(a, axes[a], options, l);
  return out;
}

}  // namespace kickscope::analysis
