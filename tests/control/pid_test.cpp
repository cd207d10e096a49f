// Tests of the discrete PID: anti-windup after long saturation, no derivative kick, limits, bumpless, Z-N.
#include "kickscope/core/control/pid.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace kickscope::control {
namespace {

PidConfig windup_config(AntiWindup aw) {
  PidConfig c;
  c.gains = {1.0f, 2.0f, 0.0f};
  c.sample_time_s = 0.01f;
  c.output_min = 0.0f;
  c.output_max = 1.5f;
  c.anti_windup = aw;
  return c;
}

/// First-order plant tau y' = u - y held at y = 0 (blocked) for `blocked_s`, then free; returns the peak of y.
float peak_after_blocking(AntiWindup aw, float blocked_s) {
  Pid pid(windup_config(aw));
  const float dt = 0.01f, tau = 0.5f;
  float y = 0.0f, peak = 0.0f;
  for (int k = 0; k < 3000; ++k) {
    const float t = static_cast<float>(k) * dt;
    const float u = pid.update(1.0f, y);
    if (t >= blocked_s) y += dt / tau * (u - y);
    peak = std::max(peak, y);
  }
  return peak;
}

TEST(pid_test, no_overshoot_blow_up_after_long_saturation) {
  const float free_running = peak_after_blocking(AntiWindup::kNone, 5.0f);
  EXPECT_GT(free_running, 1.4f);  // wound up: the output stays at its limit long after the release
  for (AntiWindup aw : {AntiWindup::kClamping, AntiWindup::kConditional, AntiWindup::kBackCalculation}) {
    const float peak = peak_after_blocking(aw, 5.0f);
    EXPECT_LT(peak, 1.1f) << static_cast<int>(aw);
    EXPECT_GT(peak, 0.95f) << static_cast<int>(aw);  // and still reaches the setpoint
  }
}

TEST(pid_test, no_derivative_kick_on_setpoint_step) {
  PidConfig c;
  c.gains = {2.0f, 1.0f, 0.5f};
  c.sample_time_s = 0.001f;
  c.derivative_filter_tau_s = 0.005f;
  Pid pid(c);
  for (int k = 0; k < 100; ++k) pid.update(0.0f, 0.0f);
  const float u = pid.update(1.0f, 0.0f);
  // P + one integration step only; derivative on the error would add kd / dt = 500.
  EXPECT_NEAR(u, 2.0f + 1.0f * 0.001f, 1e-5f);
  // A measurement change does produce a (filtered) derivative action against it.
  const float u2 = pid.update(1.0f, 0.01f);
  EXPECT_LT(u2, 2.0f * 0.99f);
}

TEST(pid_test, output_limits_hold) {
  PidConfig c;
  c.gains = {10.0f, 5.0f, 0.0f};
  c.output_min = -0.5f;
  c.output_max = 0.75f;
  Pid pid(c);
  EXPECT_FLOAT_EQ(pid.update(100.0f, 0.0f), 0.75f);
  EXPECT_TRUE(pid.saturated());
  EXPECT_FLOAT_EQ(pid.update(-100.0f, 0.0f), -0.5f);
}

TEST(pid_test, setpoint_weight_scales_proportional_action) {
  PidConfig c;
  c.gains = {2.0f, 0.0f, 0.0f};
  c.setpoint_weight = 0.25f;
  Pid pid(c);
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.0f), 0.5f);
  EXPECT_FLOAT_EQ(pid.update(1.0f, 0.5f), 2.0f * (0.25f - 0.5f));
}

TEST(pid_test, bumpless_reset_continues_the_output) {
  PidConfig c;
  c.gains = {1.5f, 4.0f, 0.0f};
  c.sample_time_s = 0.01f;
  Pid pid(c);
  pid.reset_bumpless(2.0f, 1.0f, 0.8f);
  EXPECT_NEAR(pid.update(2.0f, 1.0f), 0.8f + 4.0f * 1.0f * 0.01f, 1e-5f);
  pid.reset();
  EXPECT_FLOAT_EQ(pid.integral(), 0.0f);
}

TEST(pid_test, ziegler_nichols_table) {
  const PidGains pid = ziegler_nichols(2.0f, 0.5f);
  EXPECT_FLOAT_EQ(pid.kp, 1.2f);            // 0.6 Ku
  EXPECT_FLOAT_EQ(pid.ki, 1.2f / 0.25f);    // Ti = Tu / 2
  EXPECT_FLOAT_EQ(pid.kd, 1.2f * 0.0625f);  // Td = Tu / 8
  const PidGains pi = ziegler_nichols(2.0f, 0.6f, ZieglerNicholsRule::kPI);
  EXPECT_FLOAT_EQ(pi.kp, 0.9f);
  EXPECT_FLOAT_EQ(pi.ki, 0.9f / 0.5f);
  EXPECT_FLOAT_EQ(pi.kd, 0.0f);
  EXPECT_FLOAT_EQ(ziegler_nichols(2.0f, 0.6f, ZieglerNicholsRule::kP).kp, 1.0f);
}

}  // namespace
}  // namespace kickscope::control
