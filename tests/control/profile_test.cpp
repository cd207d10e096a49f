// Tests of the trapezoidal profiles: closed-form timing, triangular case, limits, 2D synchronisation, ramps.
#include "kickscope/core/control/profile.h"

#include <cmath>

#include <gtest/gtest.h>

namespace kickscope::control {
namespace {

constexpr ProfileLimits kKiks{2.0f, 2.0f};  // KIKS 2024 TDP section 3.1

TEST(profile_test, timing_matches_closed_form) {
  EXPECT_FLOAT_EQ(TrapezoidProfile(0.0f, 2.0f, kKiks).duration_s(), 2.0f);  // d = v^2/a: accelerate, brake
  EXPECT_FLOAT_EQ(TrapezoidProfile(0.0f, 4.0f, kKiks).duration_s(), 3.0f);  // d/v + v/a
  EXPECT_FLOAT_EQ(TrapezoidProfile(1.0f, -5.0f, {3.0f, 3.0f}).duration_s(), 6.0f / 3.0f + 1.0f);
  const TrapezoidProfile p(0.0f, 4.0f, kKiks);
  EXPECT_FALSE(p.triangular());
  EXPECT_FLOAT_EQ(p.sample(1.0f).pos_m, 1.0f);
  EXPECT_FLOAT_EQ(p.sample(1.5f).vel_mps, 2.0f);
  EXPECT_FLOAT_EQ(p.sample(2.0f).pos_m, 3.0f);
  EXPECT_FLOAT_EQ(p.sample(3.0f).pos_m, 4.0f);
  EXPECT_FLOAT_EQ(p.sample(10.0f).vel_mps, 0.0f);
  EXPECT_FLOAT_EQ(p.sample(-1.0f).pos_m, 0.0f);
}

TEST(profile_test, triangular_case) {
  const TrapezoidProfile p(0.0f, 1.0f, kKiks);
  EXPECT_TRUE(p.triangular());
  EXPECT_NEAR(p.duration_s(), 2.0f * std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(p.peak_vel_mps(), std::sqrt(2.0f), 1e-6f);
  EXPECT_NEAR(p.sample(p.duration_s() / 2.0f).pos_m, 0.5f, 1e-6f);
}

TEST(profile_test, never_exceeds_limits_and_ends_at_target) {
  for (float d : {0.3f, 1.0f, 2.0f, 3.7f, -2.5f}) {
    const TrapezoidProfile p(0.5f, 0.5f + d, kKiks);
    const float dt = 1e-3f;
    float prev_v = 0.0f;
    for (float t = 0.0f; t <= p.duration_s() + 0.01f; t += dt) {
      const ProfileSample s = p.sample(t);
      EXPECT_LE(std::abs(s.vel_mps), kKiks.max_vel_mps + 1e-5f);
      EXPECT_LE(std::abs(s.acc_mps2), kKiks.max_acc_mps2 + 1e-5f);
      EXPECT_LE(std::abs(s.vel_mps - prev_v), kKiks.max_acc_mps2 * dt + 1e-4f);
      prev_v = s.vel_mps;
    }
    EXPECT_NEAR(p.sample(p.duration_s()).pos_m, 0.5f + d, 1e-5f);
  }
}

TEST(profile_test, stretched_profile_takes_the_requested_time) {
  const TrapezoidProfile p = TrapezoidProfile::with_duration(0.0f, 1.0f, kKiks, 3.0f);
  EXPECT_NEAR(p.duration_s(), 3.0f, 1e-5f);
  EXPECT_NEAR(p.sample(3.0f).pos_m, 1.0f, 1e-5f);
  EXPECT_NEAR(p.sample(1.5f).pos_m, 0.5f, 1e-5f);
  EXPECT_LT(p.peak_vel_mps(), 1.0f);
}

TEST(profile_test, two_axes_start_and_finish_together) {
  const TrapezoidProfile2D p({0.0f, 0.0f}, {4.0f, -1.0f}, kKiks);
  EXPECT_FLOAT_EQ(p.duration_s(), 3.0f);
  EXPECT_NEAR(p.x().duration_s(), p.y().duration_s(), 1e-5f);
  const ProfileSample2D end = p.sample(3.0f);
  EXPECT_NEAR(end.pos_m.x(), 4.0f, 1e-5f);
  EXPECT_NEAR(end.pos_m.y(), -1.0f, 1e-5f);
  const ProfileSample2D mid = p.sample(1.5f);
  EXPECT_GT(std::abs(mid.vel_mps.y()), 0.0f);  // the short axis still moves at half time
}

TEST(profile_test, velocity_ramp_closed_form_and_stateful) {
  const VelocityRampProfile r(0.0f, 3.0f, kKiks);  // target clamped to 2 m/s
  EXPECT_FLOAT_EQ(r.duration_s(), 1.0f);
  EXPECT_FLOAT_EQ(r.sample(0.5f).vel_mps, 1.0f);
  EXPECT_FLOAT_EQ(r.sample(1.0f).pos_m, 1.0f);
  EXPECT_FLOAT_EQ(r.sample(2.0f).pos_m, 3.0f);

  VelocityRamp ramp(kKiks);
  int steps = 0;
  while (ramp.value() < 2.0f && steps < 10000) {
    const float before = ramp.value();
    ramp.update(5.0f, 0.001f);
    EXPECT_LE(ramp.value() - before, 0.002f + 1e-6f);
    ++steps;
  }
  EXPECT_NEAR(steps, 1000, 1);
  EXPECT_FLOAT_EQ(ramp.value(), 2.0f);

  VelocityRamp2D ramp2(kKiks);
  for (int k = 0; k < 2000; ++k) ramp2.update({3.0f, 3.0f}, 0.001f);
  EXPECT_NEAR(ramp2.value().norm(), 2.0f, 1e-5f);  // norm limited, direction kept
  EXPECT_NEAR(ramp2.value().x(), ramp2.value().y(), 1e-5f);
}

}  // namespace
}  // namespace kickscope::control
