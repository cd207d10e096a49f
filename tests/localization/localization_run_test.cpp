// The particle filter in the simulator (evaluation/localization_run.h): converges from a belief 0.5 m and 30 degrees
// off on the RoboCupJunior and SSL Division B fields, with encoder/gyro odometry, noisy pseudo scans with dropouts and
// three parked robots occluding rays.
#include "kickscope/evaluation/localization_run.h"

#include <cmath>

#include <gtest/gtest.h>

namespace kickscope::evaluation {
namespace {

LocalizationRunSpec spec_for(FieldKind kind, uint64_t seed) {
  LocalizationRunSpec spec;
  if (kind == FieldKind::kSslDivisionB) {
    spec.field = ssl_2024::division_b();
    spec.max_range_m = 6.0;
    spec.path_period_s = 20.0;
  }
  spec.seed = seed;
  spec.filter.seed = seed;
  spec.duration_s = 15.0;
  return spec;
}

class localization_run_test : public ::testing::TestWithParam<std::tuple<FieldKind, uint64_t>> {};

TEST_P(localization_run_test, converges_from_half_a_metre_and_30_degrees_off) {
  const auto [kind, seed] = GetParam();
  const LocalizationRunSpec spec = spec_for(kind, seed);
  ASSERT_NEAR(spec.start_offset_m, 0.5, 1e-12);
  ASSERT_NEAR(rad_to_deg(spec.start_heading_offset_rad), 30.0, 1e-9);
  const LocalizationRunResult r = run_localization(spec);
  ASSERT_EQ(r.samples.size(), 300u);  // 20 Hz for 15 s
  // The belief starts where the spec says.
  const LocalizationSample& first = r.samples.front();
  EXPECT_NEAR((first.odometry.pos_m - first.truth.pos_m).norm(), 0.5, 0.05);
  ASSERT_FALSE(std::isnan(r.convergence_time_s));
  EXPECT_LT(r.convergence_time_s, 8.0);
  EXPECT_LT(r.mad_x_m, 0.015);
  EXPECT_LT(r.mad_y_m, 0.015);
  EXPECT_LT(r.final_pos_error_m, 0.05);
  // Dead reckoning alone stays off by about the start error.
  EXPECT_GT(r.odometry_final_pos_error_m, 0.3);
}

INSTANTIATE_TEST_SUITE_P(fields, localization_run_test,
                         ::testing::Combine(::testing::Values(FieldKind::kRoboCupJunior, FieldKind::kSslDivisionB),
                                            ::testing::Values(uint64_t{1}, uint64_t{2}, uint64_t{3})));

TEST(localization_run_without_filter_updates_test, simulated_scan_has_noise_dropouts_and_occlusion) {
  LocalizationRunSpec spec;
  spec.dropout = 0.0;
  spec.range_sigma_m = 0.0;
  spec.range_sigma_fraction = 0.0;
  const vision::WallMap map = vision::make_wall_map(spec.field);
  sim::Rng rng(3);
  const vision::Pose2 pose{Vec2(0.0, 0.0), 0.0};
  // A robot 0.5 m ahead blocks the forward ray.
  const vision::PseudoScan blocked = simulate_scan(map, pose, {Vec2(0.5, 0.0)}, 0.09, spec, 0.0, rng);
  ASSERT_EQ(blocked.rays.size(), 72u);
  EXPECT_NEAR(blocked.rays[36].bearing_rad, 0.0, 1e-12);
  EXPECT_NEAR(blocked.rays[36].range_m, 0.41, 1e-9);
  EXPECT_NEAR(blocked.rays[0].range_m, 1.095 + 0.074, 1e-9);  // backwards into the goal
  spec.dropout = 1.0;
  const vision::PseudoScan none = simulate_scan(map, pose, {}, 0.09, spec, 0.0, rng);
  for (const vision::ScanRay& ray : none.rays) EXPECT_EQ(ray.range_m, 0.0);
}

}  // namespace
}  // namespace kickscope::evaluation
