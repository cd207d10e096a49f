// The vision delay from vision's positions against the IMU integrated in the field frame (see vision_delay.h).
#include "kickscope/analyzer/vision_delay.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "quantile.h"

namespace kickscope::analysis {

namespace {

/// What one window contributes: its squared error at delay D0 + d is c + 2 b d + a d^2 over n poses (both axes),
/// with D0 the delay it was linearised around.
struct Event {
  double a, b, c, n;
};

/// The scratch of one window, kept between windows so that a match allocates it once.
struct Window {
  std::vector<LocalVelocitySample> imu;  // the window's IMU samples; the first one only starts the integral
  std::vector<PoseSample> poses;         // vision's poses whose t - D0 lies after the first IMU sample, to the last
  std::vector<double> heading;           // the gyro's heading at every IMU sample, from 0
  std::vector<Vec2> acc, vel, pos;       // the field-frame integral at every IMU sample, from rest at 0
  std::array<std::vector<double>, 3> basis;
  std::array<std::vector<double>, 4> x;  // per pose: error x, y (vision minus the integral), IMU velocity x, y
};

/// The window's event linearised around the delay `around` (D0), or none (too few poses, too little excitation).
std::optional<Event> window_event(Window& w, const VisionDelayOptions& o, double around) {
  const size_t k_n = w.imu.size(), n = w.poses.size();
  if (k_n < 2 || n < static_cast<size_t>(std::max(4, o.min_poses))) return std::nullopt;
  w.heading.assign(k_n, 0.0);
  for (size_t k = 1; k < k_n; ++k) {
    const double dt = w.imu[k].t_s - w.imu[k - 1].t_s;
    w.heading[k] = w.heading[k - 1] + 0.5 * dt * (w.imu[k - 1].vel.z() + w.imu[k].vel.z());
  }
  // The gyro's heading anchored to vision's: their mean difference over the poses.
  double s = 0.0, c = 0.0;
  for (size_t j = 0, k = 1; j < n; ++j) {
    const double t = w.poses[j].t_s - around;
    while (w.imu[k].t_s < t) ++k;
    const double u = (t - w.imu[k - 1].t_s) / (w.imu[k].t_s - w.imu[k - 1].t_s);
    const double h = w.heading[k - 1] + u * (w.heading[k] - w.heading[k - 1]);
    s += std::sin(w.poses[j].theta_rad - h);
    c += std::cos(w.poses[j].theta_rad - h);
  }
  const double anchor = std::atan2(s, c);
  // Each IMU sample is the mean acceleration since the previous one: constant over that interval.
  w.acc.assign(k_n, Vec2::Zero());
  w.vel.assign(k_n, Vec2::Zero());
  w.pos.assign(k_n, Vec2::Zero());
  for (size_t k = 1; k < k_n; ++k) {
    const double dt = w.imu[k].t_s - w.imu[k - 1].t_s;
    const double h = w.heading[k] + anchor, ch = std::cos(h), sh = std::sin(h);
    const Vec3& m = w.imu[k].vel;
    w.acc[k] = Vec2(ch * m.x() - sh * m.y(), sh * m.x() + ch * m.y());
    w.vel[k] = w.vel[k - 1] + dt * w.acc[k];
    w.pos[k] = w.pos[k - 1] + dt * w.vel[k - 1] + 0.5 * dt * dt * w.acc[k];
  }
  const double t_mid = 0.5 * (w.imu.front().t_s + w.imu.back().t_s);
  const double scale = 2.0 / std::max(1e-9, w.imu.back().t_s - w.imu.front().t_s);
  for (auto& b : w.basis) b.resize(n);
  for (auto& v : w.x) v.resize(n);
  for (size_t j = 0, k = 1; j < n; ++j) {
    const double t = w.poses[j].t_s - around;
    while (w.imu[k].t_s < t) ++k;
    const double tau = t - w.imu[k - 1].t_s;
    const Vec2 q = w.pos[k - 1] + tau * w.vel[k - 1] + 0.5 * tau * tau * w.acc[k];
    const Vec2 v = w.vel[k - 1] + tau * w.acc[k];
    const Vec2 e = w.poses[j].pos_m - q;
    w.x[0][j] = e.x();
    w.x[1][j] = e.y();
    w.x[2][j] = v.x();
    w.x[3][j] = v.y();
    const double u = (t - t_mid) * scale;
    w.basis[0][j] = 1.0;
    w.basis[1][j] = u;
    w.basis[2][j] = u * u;
  }
  // The integral's unknowns (start position, start velocity, acceleration bias) span {1, t, t^2} per axis: an
  // orthonormal basis of it over the poses' times (Gram-Schmidt), projected out of every column.
  const auto dot = [n](const std::vector<double>& p, const std::vector<double>& q) {
    double sum = 0.0;
    for (size_t j = 0; j < n; ++j) sum += p[j] * q[j];
    return sum;
  };
  for (size_t i = 0; i < w.basis.size(); ++i) {
    for (size_t prev = 0; prev < i; ++prev) {
      const double d = dot(w.basis[i], w.basis[prev]);
      for (size_t j = 0; j < n; ++j) w.basis[i][j] -= d * w.basis[prev][j];
    }
    const double norm = std::sqrt(dot(w.basis[i], w.basis[i]));
    if (!(norm > 1e-9)) return std::nullopt;
    for (double& b : w.basis[i]) b /= norm;
  }
  for (auto& col : w.x) {
    for (const auto& b : w.basis) {
      const double d = dot(col, b);
      for (size_t j = 0; j < n; ++j) col[j] -= d * b[j];
    }
  }
  // Vision at t shows the state at t - D: its error against the integral at t - D0 is e + (D - D0) v to first
  // order.
  Event ev{};
  ev.a = dot(w.x[2], w.x[2]) + dot(w.x[3], w.x[3]);
  ev.b = dot(w.x[0], w.x[2]) + dot(w.x[1], w.x[3]);
  ev.c = dot(w.x[0], w.x[0]) + dot(w.x[1], w.x[1]);
  ev.n = static_cast<double>(n);
  if (!(ev.a >= ev.n * o.min_excitation_mps * o.min_excitation_mps)) return std::nullopt;
  return ev;
}

}  // namespace

DeadTime estimate_vision_delay(const PoseSeries& vision, const VelocitySeries& imu, const VisionDelayOptions& o) {
  DeadTime out;
  const auto unidentified = [&](const char* reason) {
    out.reason = reason;
    return out;
  };
  std::vector<Event> events;
  Window w;
  // The events linearised around `around`: one pass over both series.
  const auto collect = [&](double around) {
    events.clear();
    PoseReader poses = vision();
    VelocityReader samples = imu();
    PoseSample p;
    bool have_pose = poses(p);
    LocalVelocitySample next;
    bool have_next = samples(next);
    LocalVelocitySample start = next;
    if (have_next) have_next = samples(next);
    while (have_next) {
      // The window: from `start` to the last IMU sample within window_s of it; the next one starts there.
      w.imu.assign(1, start);
      const double end = start.t_s + o.window_s;
      bool gap = false;
      while (have_next && next.t_s <= end) {
        gap = gap || !(next.t_s - w.imu.back().t_s <= o.max_gap_s) || !(next.t_s > w.imu.back().t_s);
        w.imu.push_back(next);
        have_next = samples(next);
      }
      if (w.imu.size() == 1) {  // the next sample is beyond a gap: a window starts there
        start = next;
        have_next = samples(next);
        continue;
      }
      start = w.imu.back();
      while (have_pose && p.t_s - around <= w.imu.front().t_s) have_pose = poses(p);
      w.poses.clear();
      while (have_pose && p.t_s - around <= w.imu.back().t_s) {
        w.poses.push_back(p);
        have_pose = poses(p);
      }
      if (gap) continue;
      if (auto e = window_event(w, o, around)) events.push_back(*e);
    }
  };
  // The delay minimising the trimmed pooled error of the events (linearised around `around`), and the events kept.
  std::vector<size_t> order;
  size_t keep = 0;
  const auto pooled = [&](const auto& pick, size_t count) {
    double a = 0.0, b = 0.0;
    for (size_t k = 0; k < count; ++k) a += events[pick(k)].a, b += events[pick(k)].b;
    return -b / a;
  };
  const auto fit = [&] {
    const size_t n_events = events.size();
    keep = static_cast<size_t>(std::ceil((1.0 - o.trim_fraction) * static_cast<double>(n_events)));
    order.resize(n_events);
    for (size_t e = 0; e < n_events; ++e) order[e] = e;
    double d = pooled([](size_t k) { return k; }, n_events);
    std::vector<double> mse(n_events);
    for (int pass = 0; pass < 2; ++pass) {
      for (size_t e = 0; e < n_events; ++e) {
        mse[e] = (events[e].c + 2.0 * events[e].b * d + events[e].a * d * d) / events[e].n;
        order[e] = e;
      }
      std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(keep - 1), order.end(),
                       [&](size_t x, size_t y) { return mse[x] < mse[y]; });
      d = pooled([&](size_t k) { return order[k]; }, keep);
    }
    return d;
  };
  // Linearised around 0 first, then again around the estimate while it moved by more than relinearise_s.
  double around = 0.0, delay = 0.0, linearised = 0.0;
  for (int pass = 0; pass < 4; ++pass) {
    collect(around);
    linearised = around;
    const size_t needed = static_cast<size_t>(std::max(1, o.min_events));
    if (static_cast<size_t>(std::ceil((1.0 - o.trim_fraction) * static_cast<double>(events.size()))) < needed) {
      return unidentified("too little excitation");
    }
    delay = around + fit();
    if (!(std::abs(delay - around) >= o.relinearise_s)) break;
    around = std::clamp(delay, -o.max_delay_s, o.max_delay_s);
  }
  if (!(std::abs(delay) < o.max_delay_s)) return unidentified("at the search bound");
  // The spread: the interquartile range of the delay over bootstrap resamples of the kept events.
  const double spread_s = bootstrap_iqr(o.bootstrap, keep, [&](const auto& pick) {
    return linearised + pooled([&](size_t k) { return order[pick(k)]; }, keep);
  });
  out.events = static_cast<int64_t>(keep);
  out.dead_time_s = delay;
  out.spread_s = spread_s;
  return out;
}

}  // namespace kickscope::analysis
