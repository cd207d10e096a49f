// Particle filter unit tests (vision/particle_filter.h): motion model mean, resampling, measurement model.
#include "kickscope/vision/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "kickscope/core/units.h"

namespace kickscope::vision {
namespace {

/// A noise-free full-circle scan from `pose` (n rays).
PseudoScan true_scan(const WallMap& map, const Pose2& pose, int n, double max_range_m) {
  PseudoScan scan;
  scan.max_range_m = max_range_m;
  for (int k = 0; k < n; ++k) {
    const double b = -kPi + 2.0 * kPi * k / n;
    scan.rays.push_back({b, cast_ray(map, pose.pos_m, pose.theta_rad + b, max_range_m)});
  }
  return scan;
}

TEST(particle_filter_test, compose_moves_in_the_robot_frame) {
  const Pose2 p = compose({Vec2(1.0, 2.0), 0.5 * kPi}, {0.3, 0.1, 0.2});
  EXPECT_NEAR(p.pos_m.x(), 1.0 - 0.1, 1e-12);
  EXPECT_NEAR(p.pos_m.y(), 2.0 + 0.3, 1e-12);
  EXPECT_NEAR(p.theta_rad, 0.5 * kPi + 0.2, 1e-12);
}

TEST(particle_filter_test, motion_model_mean_is_the_odometry_and_spread_grows_with_motion) {
  const WallMap map = make_wall_map(ssl_2024::division_b());
  ParticleFilterConfig config;
  config.num_particles = 20000;
  ParticleFilter pf(map, config);
  const Pose2 start{Vec2(0.5, -0.5), 0.3};
  pf.init_around(start, 0.0, 0.0);
  const OdometryDelta delta{0.2, -0.1, 0.15};
  pf.predict(delta);
  const Pose2 expected = compose(start, delta);
  const Pose2 mean = pf.estimate();
  EXPECT_NEAR(mean.pos_m.x(), expected.pos_m.x(), 2e-3);
  EXPECT_NEAR(mean.pos_m.y(), expected.pos_m.y(), 2e-3);
  EXPECT_NEAR(mean.theta_rad, expected.theta_rad, 2e-3);
  // Per-axis translation sigma: 0.1 * |d| + 0.02 * |dtheta|; heading: 0.1 * |dtheta| + 0.2 * |d|.
  const double d = std::hypot(0.2, 0.1);
  const double sigma_t = 0.1 * d + 0.02 * 0.15, sigma_r = 0.1 * 0.15 + 0.2 * d;
  const Eigen::Matrix3d cov = pf.covariance();
  EXPECT_NEAR(std::sqrt(cov(2, 2)), sigma_r, 0.05 * sigma_r);
  // Position spread: the translation noise (isotropic) plus the heading noise acting on the lever arm.
  EXPECT_GT(std::sqrt(cov(0, 0) + cov(1, 1)), std::sqrt(2.0) * sigma_t * 0.95);
  // No motion, no spread.
  ParticleFilter still(map, config);
  still.init_around(start, 0.0, 0.0);
  still.predict({});
  EXPECT_NEAR(still.covariance().trace(), 0.0, 1e-20);
}

TEST(particle_filter_test, low_variance_resample_keeps_the_weights_mass) {
  const std::vector<double> w{0.1, 0.0, 0.4, 0.2, 0.3};
  for (double u0 : {0.0, 0.05, 0.1999}) {
    const std::vector<size_t> idx = low_variance_resample(w, u0);
    ASSERT_EQ(idx.size(), w.size());
    std::vector<int> count(w.size(), 0);
    for (size_t i : idx) ++count[i];
    // Systematic resampling: each particle is copied floor(n w) or ceil(n w) times.
    for (size_t i = 0; i < w.size(); ++i) {
      const double nw = 5.0 * w[i];
      EXPECT_GE(count[i], std::floor(nw - 1e-9)) << i;
      EXPECT_LE(count[i], std::ceil(nw + 1e-9)) << i;
    }
    EXPECT_EQ(count[1], 0);
    EXPECT_TRUE(std::is_sorted(idx.begin(), idx.end()));
  }
  // Large n, uneven weights: for every prefix of the particles, the share of copies differs from the prefix's
  // weight mass by less than 1/n (the systematic sampler's guarantee).
  std::vector<double> big(1000);
  double total = 0.0;
  for (size_t i = 0; i < big.size(); ++i) {
    const auto x = static_cast<double>(i);
    total += big[i] = 1.0 + std::sin(0.37 * x * x);
  }
  for (double& x : big) x /= total;
  const std::vector<size_t> idx = low_variance_resample(big, 0.00037);
  double mass = 0.0;
  size_t copies = 0;
  for (size_t k = 0; k < big.size(); ++k) {
    mass += big[k];
    while (copies < idx.size() && idx[copies] <= k) ++copies;
    ASSERT_LT(std::abs(static_cast<double>(copies) / 1000.0 - mass), 1.0 / 1000.0 + 1e-12) << k;
  }
}

TEST(particle_filter_test, measurement_model_prefers_the_true_pose) {
  for (const FieldGeometry& f : {ssl_2024::division_b(), rcj_2024::soccer_field()}) {
    const WallMap map = make_wall_map(f);
    ParticleFilter pf(map, ParticleFilterConfig{});
    const Pose2 truth{Vec2(0.3 * f.half_length(), -0.2 * f.half_width()), 0.7};
    const PseudoScan scan = true_scan(map, truth, 72, 8.0);
    const double at_truth = pf.scan_log_likelihood(truth, scan);
    const Vec2 t = truth.pos_m;
    for (const Pose2& off : {Pose2{t + Vec2(0.1, 0.0), truth.theta_rad}, Pose2{t + Vec2(0.0, -0.05), truth.theta_rad},
                             Pose2{t, truth.theta_rad + 0.1}, Pose2{Vec2(-t.x(), t.y()), truth.theta_rad}}) {
      EXPECT_GT(at_truth, pf.scan_log_likelihood(off, scan) + 1.0)
          << to_string(f.kind) << " " << off.pos_m.transpose() << " " << off.theta_rad;
    }
  }
}

TEST(particle_filter_test, update_concentrates_weight_and_resamples) {
  const WallMap map = make_wall_map(rcj_2024::soccer_field());
  ParticleFilterConfig config;
  config.num_particles = 500;
  ParticleFilter pf(map, config);
  const Pose2 truth{Vec2(0.2, 0.1), 0.3};
  pf.init_around(truth, 0.2, 0.3);
  const double spread_before = pf.covariance().trace();
  EXPECT_NEAR(pf.effective_sample_size(), 500.0, 1e-6);
  const PseudoScan scan = true_scan(map, truth, 72, 3.0);
  EXPECT_TRUE(pf.update(scan));
  EXPECT_NEAR(pf.effective_sample_size(), 500.0, 1e-6);  // equal weights after resampling
  EXPECT_LT(pf.covariance().trace(), 0.5 * spread_before);
  double sum = 0.0;
  for (const Particle& p : pf.particles()) sum += p.weight;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  // A scan without returns changes nothing.
  const auto before = pf.particles();
  PseudoScan empty = scan;
  for (ScanRay& r : empty.rays) r.range_m = 0.0;
  EXPECT_FALSE(pf.update(empty));
  EXPECT_EQ(pf.particles().size(), before.size());
  EXPECT_EQ(pf.particles()[7].pose.pos_m, before[7].pose.pos_m);
}

TEST(particle_filter_test, same_seed_same_particles) {
  const WallMap map = make_wall_map(rcj_2024::soccer_field());
  ParticleFilter a(map, ParticleFilterConfig{}), b(map, ParticleFilterConfig{});
  a.init_global();
  b.init_global();
  a.predict({0.1, 0.0, 0.1});
  b.predict({0.1, 0.0, 0.1});
  for (size_t i = 0; i < a.particles().size(); ++i) {
    EXPECT_EQ(a.particles()[i].pose.pos_m, b.particles()[i].pose.pos_m);
    EXPECT_EQ(a.particles()[i].pose.theta_rad, b.particles()[i].pose.theta_rad);
  }
}

TEST(particle_filter_test, global_init_covers_the_field) {
  const FieldGeometry f = ssl_2024::division_b();
  const WallMap map = make_wall_map(f);
  ParticleFilter pf(map, ParticleFilterConfig{});
  pf.init_global();
  for (const Particle& p : pf.particles()) {
    EXPECT_TRUE(f.wall_area().contains(p.pose.pos_m));
  }
  const Eigen::Matrix3d cov = pf.covariance();
  // Uniform over 10.4 m: variance 10.4^2 / 12 = 9.0.
  EXPECT_NEAR(cov(0, 0), 10.4 * 10.4 / 12.0, 1.5);
}

}  // namespace
}  // namespace kickscope::vision
