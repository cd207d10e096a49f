// Monte Carlo localisation against a wall map (see particle_filter.h for the model and its sources).
#include "kickscope/vision/particle_filter.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace kickscope::vision {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap(double a) {
  return std::remainder(a, kTwoPi);
}

}  // namespace

Pose2 compose(const Pose2& pose, const OdometryDelta& delta) {
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  return {pose.pos_m + Vec2(c * delta.dx_m - s * delta.dy_m, s * delta.dx_m + c * delta.dy_m),
          wrap(pose.theta_rad + delta.dtheta_rad)};
}

std::vector<size_t> low_variance_resample(const std::vector<double>& weights, double u0) {
  assert(!weights.empty());
  const size_t n = weights.size();
  const double step = 1.0 / static_cast<double>(n);
  std::vector<size_t> out;
  out.reserve(n);
  size_t i = 0;
  double c = weights[0];
  for (size_t m = 0; m < n; ++m) {
    const double u = u0 + static_cast<double>(m) * step;
    while (u > c && i + 1 < n) c += weights[++i];
    out.push_back(i);
  }
  return out;
}

ParticleFilter::ParticleFilter(const WallMap& map, const ParticleFilterConfig& config)
    : map_(map), config_(config), grid_(map, config.grid_resolution_m), rng_state_(config.seed) {
  assert(config.num_particles > 0);
}

// splitmix64 (Steele, Lea, Flood 2014): the filter's own deterministic stream, 53-bit uniform doubles.
double ParticleFilter::uniform() {
  uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

// Box-Muller, both outputs used.
double ParticleFilter::normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_normal_ = r * std::sin(kTwoPi * u2);
  has_spare_normal_ = true;
  return r * std::cos(kTwoPi * u2);
}

Pose2 ParticleFilter::random_pose() {
  const Rect& b = map_.bounds;
  const double x = b.min_m.x() + uniform() * (b.max_m.x() - b.min_m.x());
  const double y = b.min_m.y() + uniform() * (b.max_m.y() - b.min_m.y());
  return {Vec2(x, y), wrap(kTwoPi * uniform())};
}

void ParticleFilter::init_global() {
  const auto n = static_cast<size_t>(config_.num_particles);
  particles_.assign(n, Particle{});
  for (Particle& p : particles_) {
    p.pose = random_pose();
    p.weight = 1.0 / static_cast<double>(n);
  }
  w_slow_ = w_fast_ = 0.0;
}

void ParticleFilter::init_around(const Pose2& mean, double sigma_xy_m, double sigma_theta_rad) {
  const auto n = static_cast<size_t>(config_.num_particles);
  particles_.assign(n, Particle{});
  for (Particle& p : particles_) {
    const double dx = sigma_xy_m * normal();
    p.pose.pos_m = mean.pos_m + Vec2(dx, sigma_xy_m * normal());
    p.pose.theta_rad = wrap(mean.theta_rad + sigma_theta_rad * normal());
    p.weight = 1.0 / static_cast<double>(n);
  }
  w_slow_ = w_fast_ = 0.0;
}

void ParticleFilter::predict(const OdometryDelta& delta) {
  const double d = std::hypot(delta.dx_m, delta.dy_m);
  const double rot = std::abs(delta.dtheta_rad);
  const double sigma_t = config_.trans_per_trans * d + config_.trans_per_rot * rot;
  const double sigma_r = config_.rot_per_rot * rot + config_.rot_per_trans * d;
  for (Particle& p : particles_) {
    const OdometryDelta noisy{delta.dx_m + sigma_t * normal(), delta.dy_m + sigma_t * normal(),
                              delta.dtheta_rad + sigma_r * normal()};
    p.pose = compose(p.pose, noisy);
  }
}

double ParticleFilter::scan_log_likelihood(const Pose2& pose, const PseudoScan& scan) const {
  const double max_range = scan.max_range_m > 0.0 ? scan.max_range_m : 10.0;
  const double rand_term = config_.z_rand / max_range;
  size_t returns = 0;
  for (const ScanRay& r : scan.rays) returns += r.range_m > 0.0 ? 1 : 0;
  if (returns == 0) return 0.0;
  const size_t stride = std::max<size_t>(1, returns / static_cast<size_t>(std::max(1, config_.max_rays)));
  const double c = std::cos(pose.theta_rad), s = std::sin(pose.theta_rad);
  double sum = 0.0;
  size_t k = 0;
  for (const ScanRay& r : scan.rays) {
    if (!(r.range_m > 0.0)) continue;
    if (k++ % stride != 0) continue;
    const double bx = r.range_m * std::cos(r.bearing_rad), by = r.range_m * std::sin(r.bearing_rad);
    const Vec2 end = pose.pos_m + Vec2(c * bx - s * by, s * bx + c * by);
    const double dist = grid_.at(end);
    const double sigma = config_.sigma_hit_m + config_.sigma_hit_fraction * r.range_m;
    const double norm_hit = config_.z_hit / (std::sqrt(kTwoPi) * sigma);
    sum += std::log(norm_hit * std::exp(-dist * dist / (2.0 * sigma * sigma)) + rand_term);
  }
  return sum;
}

bool ParticleFilter::update(const PseudoScan& scan) {
  size_t used = 0;
  {
    size_t returns = 0;
    for (const ScanRay& r : scan.rays) returns += r.range_m > 0.0 ? 1 : 0;
    if (returns == 0 || particles_.empty()) return false;
    const size_t stride = std::max<size_t>(1, returns / static_cast<size_t>(std::max(1, config_.max_rays)));
    used = (returns + stride - 1) / stride;
  }
  std::vector<double> log_l(particles_.size());
  double max_log = -std::numeric_limits<double>::infinity();
  double w_avg = 0.0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    const double l = scan_log_likelihood(particles_[i].pose, scan);
    w_avg += particles_[i].weight * std::exp(l / static_cast<double>(used));
    log_l[i] = config_.ray_weight * l + std::log(std::max(particles_[i].weight, 1e-300));
    max_log = std::max(max_log, log_l[i]);
  }
  double total = 0.0;
  for (size_t i = 0; i < particles_.size(); ++i) {
    particles_[i].weight = std::exp(log_l[i] - max_log);
    particles_[i].injected = false;
    total += particles_[i].weight;
  }
  for (Particle& p : particles_) p.weight /= total;
  w_slow_ += config_.alpha_slow * (w_avg - w_slow_);
  w_fast_ += config_.alpha_fast * (w_avg - w_fast_);
  if (effective_sample_size() >= config_.resample_ess_fraction * static_cast<double>(particles_.size())) {
    return false;
  }
  resample();
  return true;
}

void ParticleFilter::resample() {
  const size_t n = particles_.size();
  std::vector<double> w(n);
  for (size_t i = 0; i < n; ++i) w[i] = particles_[i].weight;
  const std::vector<size_t> idx = low_variance_resample(w, uniform() / static_cast<double>(n));
  double p_random = 0.0;
  if (w_slow_ > 0.0) p_random = std::clamp(1.0 - w_fast_ / w_slow_, 0.0, config_.max_random_fraction);
  const Pose2 centre = estimate();
  std::vector<Particle> next(n);
  last_random_ = 0;
  for (size_t m = 0; m < n; ++m) {
    if (config_.recovery_fraction > 0.0 && uniform() < config_.recovery_fraction) {
      const double dx = config_.recovery_sigma_xy_m * normal();
      const double dy = config_.recovery_sigma_xy_m * normal();
      next[m].pose = {centre.pos_m + Vec2(dx, dy),
                      wrap(centre.theta_rad + config_.recovery_sigma_theta_rad * normal())};
      next[m].injected = true;
    } else if (p_random > 0.0 && uniform() < p_random) {
      next[m].pose = random_pose();
      next[m].injected = true;
      ++last_random_;
    } else {
      next[m].pose = particles_[idx[m]].pose;
    }
    next[m].weight = 1.0 / static_cast<double>(n);
  }
  particles_ = std::move(next);
}

Pose2 ParticleFilter::estimate() const {
  double x = 0.0, y = 0.0, c = 0.0, s = 0.0, total = 0.0;
  for (const Particle& p : particles_) {
    if (p.injected) continue;
    x += p.weight * p.pose.pos_m.x();
    y += p.weight * p.pose.pos_m.y();
    c += p.weight * std::cos(p.pose.theta_rad);
    s += p.weight * std::sin(p.pose.theta_rad);
    total += p.weight;
  }
  if (!(total > 0.0)) return {};
  return {Vec2(x / total, y / total), std::atan2(s, c)};
}

Eigen::Matrix3d ParticleFilter::covariance() const {
  const Pose2 m = estimate();
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  double total = 0.0;
  for (const Particle& p : particles_) {
    if (p.injected) continue;
    const Vec2 dp = p.pose.pos_m - m.pos_m;
    const Eigen::Vector3d d(dp.x(), dp.y(), wrap(p.pose.theta_rad - m.theta_rad));
    cov += p.weight * d * d.transpose();
    total += p.weight;
  }
  return total > 0.0 ? Eigen::Matrix3d(cov / total) : cov;
}

double ParticleFilter::effective_sample_size() const {
  double sum_sq = 0.0;
  for (const Particle& p : particles_) sum_sq += p.weight * p.weight;
  return sum_sq > 0.0 ? 1.0 / sum_sq : 0.0;
}

}  // namespace kickscope::vision
