// The vision delay estimator on a synthetic robot: a field-frame motion of random acceleration steps while it turns,
// seen by vision (60 Hz, 3 mm and 2 degrees of noise) a known delay late, and by an IMU (100 Hz, the mean
// acceleration since the previous sample in the local frame, with noise and a bias).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "kickscope/analyzer/vision_delay.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {
namespace {

struct Recording {
  std::vector<PoseSample> vision;
  std::vector<LocalVelocitySample> imu;
};

/// `duration_s` of motion on a 1 ms grid; `moving` false: the robot stands still (only the sensors' noise).
Recording record(double delay_s, double duration_s, bool moving, unsigned seed) {
  constexpr double kDt = 0.001;
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const auto steps = static_cast<size_t>(std::lround(duration_s / kDt));
  std::vector<Vec2> pos(steps + 1), vel(steps + 1);
  std::vector<double> heading(steps + 1), omega(steps + 1);
  pos[0] = Vec2(1.0, -0.5);
  Vec2 acc = Vec2::Zero();
  double alpha = 0.0, next_change = 0.0;
  for (size_t k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) * kDt;
    if (moving && t >= next_change) {
      // A new acceleration of up to 2.5 m/s^2 (against the velocity when fast), held for 0.05-0.3 s.
      const double angle = 2.0 * kPi * uniform(rng);
      acc = 2.5 * uniform(rng) * Vec2(std::cos(angle), std::sin(angle));
      if (vel[k - 1].norm() > 1.5) acc = -2.0 * vel[k - 1].normalized();
      alpha = omega[k - 1] > 2.0 ? -8.0 : (omega[k - 1] < -2.0 ? 8.0 : 16.0 * (uniform(rng) - 0.5));
      next_change = t + 0.05 + 0.25 * uniform(rng);
    }
    vel[k] = vel[k - 1] + kDt * acc;
    pos[k] = pos[k - 1] + kDt * vel[k - 1] + 0.5 * kDt * kDt * acc;  // (exact: the IMU's model of the motion)
    omega[k] = moving ? omega[k - 1] + kDt * alpha : 0.0;
    heading[k] = heading[k - 1] + 0.5 * kDt * (omega[k - 1] + omega[k]);
  }
  Recording r;
  const Vec2 bias(0.08, -0.05);
  for (size_t k = 10; k <= steps; k += 10) {
    const Vec2 a = (vel[k] - vel[k - 10]) / (10 * kDt);
    const double c = std::cos(heading[k]), s = std::sin(heading[k]);
    const Vec2 local(c * a.x() + s * a.y(), -s * a.x() + c * a.y());
    r.imu.push_back({static_cast<double>(k) * kDt,
                     Vec3(local.x() + bias.x() + 0.05 * unit(rng), local.y() + bias.y() + 0.05 * unit(rng),
                          omega[k] + 0.02 + 0.01 * unit(rng))});
  }
  const auto lag = static_cast<long>(std::lround(delay_s / kDt));
  for (double t = 0.5; t < duration_s - 0.5; t += 1.0 / 60.0) {
    const long k = std::lround(t / kDt);
    const auto seen = static_cast<size_t>(k - lag);
    r.vision.push_back({static_cast<double>(k) * kDt, pos[seen] + 0.003 * Vec2(unit(rng), unit(rng)),
                        heading[seen] + 0.035 * unit(rng)});
  }
  return r;
}

TEST(vision_delay_test, recovers_the_delay_of_a_moving_robot_within_1_5_ms) {
  for (const double delay_s : {-0.005, 0.0, 0.02, 0.06}) {
    const Recording r = record(delay_s, 300.0, true, 7);
    const DeadTime d = estimate_vision_delay(series_of(r.vision), series_of(r.imu));
    ASSERT_TRUE(d.reason.empty()) << d.reason;
    EXPECT_NEAR(d.dead_time_s, delay_s, 0.0015) << delay_s;
    EXPECT_GT(d.events, 90) << delay_s;
    EXPECT_LT(d.spread_s, 0.0015) << delay_s;
    EXPECT_TRUE(std::isnan(d.response_s));
  }
}

TEST(vision_delay_test, a_delay_beyond_the_search_range_has_no_value) {
  const Recording r = record(0.2, 120.0, true, 7);
  const DeadTime d = estimate_vision_delay(series_of(r.vision), series_of(r.imu));
  EXPECT_TRUE(std::isnan(d.dead_time_s));
  EXPECT_EQ(d.reason, "at the search bound");
}

TEST(vision_delay_test, a_robot_standing_still_has_no_delay) {
  const Recording r = record(0.0, 60.0, false, 3);
  const DeadTime d = estimate_vision_delay(series_of(r.vision), series_of(r.imu));
  EXPECT_TRUE(std::isnan(d.dead_time_s));
  EXPECT_EQ(d.reason, "too little excitation");
  EXPECT_EQ(d.events, 0);
}

TEST(vision_delay_test, no_imu_or_no_vision_has_no_delay) {
  const Recording r = record(0.0, 30.0, true, 5);
  for (const bool imu : {false, true}) {
    const std::vector<PoseSample> none_seen;
    const std::vector<LocalVelocitySample> none_measured;
    const DeadTime d = imu ? estimate_vision_delay(series_of(none_seen), series_of(r.imu))
                           : estimate_vision_delay(series_of(r.vision), series_of(none_measured));
    EXPECT_TRUE(std::isnan(d.dead_time_s));
    EXPECT_EQ(d.reason, "too little excitation");
  }
}

}  // namespace
}  // namespace kickscope::analysis
