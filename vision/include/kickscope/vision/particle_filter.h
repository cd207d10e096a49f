// Monte Carlo localisation against a wall map (augmented MCL): omni-drive odometry motion model, likelihood-field
// measurement model on PseudoScan rays, low-variance resampling, random-particle injection for recovery.
//
// Sources: Thrun, Burgard, Fox, "Probabilistic Robotics" (2005): Table 8.2 (MCL), 8.3 (augmented MCL with
// w_slow/w_fast), 4.4 (low-variance sampler), 6.4 (likelihood field); the KIKS 2024 TDP section 3.2 runs the
// same scheme (nav2 AMCL with its omni motion model) on a camera pseudo scan.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kickscope/vision/camera.h"  // Pose2: field-frame pose (metres, heading CCW from +x)
#include "kickscope/vision/pseudo_scan.h"
#include "kickscope/vision/wall_map.h"

namespace kickscope::vision {

/// An odometry increment in the robot frame at the start of the step (x forward, y left, CCW).
struct OdometryDelta {
  double dx_m = 0.0;
  double dy_m = 0.0;
  double dtheta_rad = 0.0;
};

/// `pose` moved by `delta` (delta's translation is in the frame of `pose`).
Pose2 compose(const Pose2& pose, const OdometryDelta& delta);

struct Particle {
  Pose2 pose;
  double weight = 0.0;    ///< normalised: weights sum to 1
  bool injected = false;  ///< drawn at random at the last resampling and not weighed since (augmented MCL)
};

struct ParticleFilterConfig {
  int num_particles = 400;
  uint64_t seed = 1;
  /// Omni motion noise, standard deviations proportional to the motion: per translation axis
  /// sigma = trans_per_trans * |d| + trans_per_rot * |dtheta|; heading sigma = rot_per_rot * |dtheta| +
  /// rot_per_trans * |d| (|d| = length of the increment's translation).
  double trans_per_trans = 0.1;
  double trans_per_rot = 0.02;  ///< m per rad
  double rot_per_rot = 0.1;
  double rot_per_trans = 0.2;  ///< rad per m
  /// Likelihood field (Probabilistic Robotics 6.4): p = z_hit * N(d; 0, sigma) + z_rand / max_range per ray with
  /// a return, sigma = sigma_hit_m + sigma_hit_fraction * range (a camera's range error grows with distance); rays
  /// without a return (range <= 0) are not used.
  double sigma_hit_m = 0.03;
  double sigma_hit_fraction = 0.0;
  double z_hit = 0.9;
  double z_rand = 0.1;
  int max_rays = 36;  ///< rays used per update, evenly picked from the scan
  /// The log-likelihood of a scan is the per-ray sum times this (< 1 tempers the overconfidence of treating
  /// correlated rays as independent).
  double ray_weight = 0.5;
  double grid_resolution_m = 0.02;
  /// Resample when the effective sample size falls below this fraction of num_particles.
  double resample_ess_fraction = 0.5;
  /// Augmented MCL (Table 8.3): averages of the per-ray geometric-mean likelihood; 0 <= slow << fast. Set both
  /// to 0 to disable random particles.
  double alpha_slow = 0.01;
  double alpha_fast = 0.3;
  double max_random_fraction = 0.1;  ///< cap on the share of random particles drawn at one resampling
  /// Local recovery: at every resampling this share of the particles is drawn around the current estimate
  /// (normal, recovery_sigma_xy_m and recovery_sigma_theta_rad) instead of copied. It lets a cloud that collapsed
  /// onto a wrong local optimum near the truth find it; augmented MCL alone does not fire when the fit has been
  /// equally poor since the start. 0 disables it.
  double recovery_fraction = 0.02;
  double recovery_sigma_xy_m = 0.5;
  double recovery_sigma_theta_rad = 0.5;
};

/// The low-variance (systematic) resampler: `weights` (sum 1, n >= 1) and the single uniform u0 in [0, 1/n).
/// Returns n indices into `weights`, non-decreasing.
std::vector<size_t> low_variance_resample(const std::vector<double>& weights, double u0);

class ParticleFilter {
 public:
  /// `map` must outlive the filter.
  ParticleFilter(const WallMap& map, const ParticleFilterConfig& config);

  /// Particles uniform over the map's bounds with uniform heading.
  void init_global();
  /// Particles normally distributed around `mean` (independent x, y with sigma_xy_m, heading with sigma_theta_rad).
  void init_around(const Pose2& mean, double sigma_xy_m, double sigma_theta_rad);

  /// Moves every particle by `delta` plus sampled motion noise.
  void predict(const OdometryDelta& delta);
  /// Weighs the particles by `scan`, updates the augmented-MCL averages and resamples when the effective sample
  /// size is low. A scan without returns changes nothing. Returns whether it resampled.
  bool update(const PseudoScan& scan);

  /// Weighted mean pose (circular mean of the heading) of the particles that have been weighed: random particles
  /// injected at the last resampling count only once a scan has weighed them.
  Pose2 estimate() const;
  /// Weighted covariance of (x, y, theta) about estimate() over the same particles, heading differences wrapped to
  /// [-pi, pi).
  Eigen::Matrix3d covariance() const;
  /// 1 / sum(w_i^2).
  double effective_sample_size() const;
  const std::vector<Particle>& particles() const { return particles_; }
  /// Scan log-likelihood of one pose under the measurement model (before ray_weight), over the rays used.
  double scan_log_likelihood(const Pose2& pose, const PseudoScan& scan) const;
  /// Particles drawn at random at the last resampling (augmented MCL).
  int last_random_particles() const { return last_random_; }

 private:
  double uniform();
  double normal();
  Pose2 random_pose();
  void resample();

  const WallMap& map_;
  ParticleFilterConfig config_;
  DistanceGrid grid_;
  std::vector<Particle> particles_;
  uint64_t rng_state_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
  double w_slow_ = 0.0;
  double w_fast_ = 0.0;
  int last_random_ = 0;
};

}  // namespace kickscope::vision
