// Simulated KIKS 2024 trapezoid runs (2 m/s^2, 2 m/s, in x and in y) on the simulator's slip model: encoder-only
// versus fused estimates against the true velocity, and the measured command latency.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "trapezoid_run.h"

namespace kickscope::velocity_test {
namespace {

int axis_of(const TrapezoidRunConfig& c) {
  return c.along_y ? 1 : 0;
}

TEST(trapezoid_sim_test, without_slip_both_estimates_follow) {
  for (bool y : {false, true}) {
    TrapezoidRunConfig c;
    c.along_y = y;
    const TrapezoidRun run = run_trapezoid(c);
    EXPECT_EQ(run.slip_ticks, 0);
    const int a = axis_of(c);
    const auto enc = analysis::track_velocity(run.truth, run.encoder).axes[a];
    const auto fused = analysis::track_velocity(run.truth, run.fused).axes[a];
    std::printf("no slip %s: encoder rmse %.4f max %.4f, fused rmse %.4f max %.4f m/s\n", y ? "y" : "x", enc.rmse,
                enc.max_abs_error, fused.rmse, fused.max_abs_error);
    EXPECT_LT(enc.max_abs_error, 0.02);
    EXPECT_LT(fused.max_abs_error, 0.02);
  }
}

TEST(trapezoid_sim_test, with_slip_the_encoder_estimate_runs_ahead_and_the_fused_one_follows) {
  // A slippery carpet (mu_s 0.3, mu_k 0.24): at 2 m/s^2 the wheels lose grip while accelerating.
  for (bool y : {false, true}) {
    TrapezoidRunConfig c;
    c.along_y = y;
    c.friction_static = 0.3;
    c.friction_kinetic = 0.24;
    const TrapezoidRun run = run_trapezoid(c);
    EXPECT_GT(run.slip_ticks, 100);
    const int a = axis_of(c);
    const auto enc = analysis::track_velocity(run.truth, run.encoder).axes[a];
    const auto fused = analysis::track_velocity(run.truth, run.fused).axes[a];
    // While accelerating the spinning wheels read faster than the body moves (so the robot itself falls behind
    // what its encoder controller believes).
    double enc_ahead = 0.0;
    for (size_t i = 0; i < run.truth.size(); ++i) {
      if (run.truth[i].t_s > 0.6 && run.truth[i].t_s < 1.4) {
        enc_ahead = std::max(enc_ahead, run.encoder[i].vel(a) - run.truth[i].vel(a));
      }
    }
    std::printf("slip %s (%d slipping ticks): encoder rmse %.3f max %.3f (ahead %.3f), fused rmse %.3f max %.3f m/s\n",
                y ? "y" : "x", run.slip_ticks, enc.rmse, enc.max_abs_error, enc_ahead, fused.rmse, fused.max_abs_error);
    EXPECT_GT(enc_ahead, 0.1);
    EXPECT_LT(fused.rmse, 0.7 * enc.rmse);
    EXPECT_LT(fused.max_abs_error, 0.6 * enc.max_abs_error);
  }
}

TEST(trapezoid_sim_test, measured_latency_equals_the_configured_command_latency) {
  for (double latency : {0.0, 0.02, 0.05, 0.1}) {
    TrapezoidRunConfig c;
    c.command_latency_s = latency;
    c.ai_rate_hz = 200.0;  // commands at the control rate: no extra hold delay
    const TrapezoidRun run = run_trapezoid(c);
    const auto measured = analysis::local_velocity_from_poses(run.vision, 0.05);
    const analysis::TrackingReport r = analysis::track_velocity(run.command, measured);
    const double control_period = c.physics_dt_s * c.physics_steps_per_control;
    std::printf("latency %.0f ms: measured %.1f ms, rmse %.3f, rmse at lag %.3f m/s\n", latency * 1e3,
                r.axes[0].latency_s * 1e3, r.axes[0].rmse, r.axes[0].rmse_aligned);
    EXPECT_NEAR(r.axes[0].latency_s, latency, control_period);
    EXPECT_LT(r.axes[0].rmse_aligned, 0.05);
    EXPECT_TRUE(std::isnan(r.axes[1].latency_s));  // no command in y
  }
}

TEST(trapezoid_sim_test, closed_loop_figures_for_the_note) {
  for (double mu : {0.6, 0.3}) {
    for (bool y : {false, true}) {
      double rmse[2] = {0, 0};
      for (auto kind : {firmware::EstimatorKind::kEncoder, firmware::EstimatorKind::kKalman}) {
        TrapezoidRunConfig c;
        c.along_y = y;
        c.friction_static = mu;
        c.friction_kinetic = 0.8 * mu;
        c.controller_estimator = kind;
        c.ai_rate_hz = 200.0;
        const TrapezoidRun run = run_trapezoid(c);
        const auto measured = analysis::local_velocity_from_poses(run.vision, 0.05);
        const analysis::TrackingReport r = analysis::track_velocity(run.command, measured);
        const auto& m = r.axes[axis_of(c)];
        rmse[kind == firmware::EstimatorKind::kKalman ? 1 : 0] = m.rmse_aligned;
        double rise = std::nan(""), settle = std::nan("");
        if (!r.segments.empty()) {
          rise = r.segments.front().rise_time_s;
          settle = r.segments.front().settling_time_s;
        }
        std::printf(
            "mu %.1f %s controller on %-7s: vision vs command rmse %.3f max %.3f latency %.1f ms, first "
            "ramp rise %.0f ms settling %.0f ms, segments %zu\n",
            mu, y ? "y" : "x", kind == firmware::EstimatorKind::kKalman ? "fused" : "encoder", m.rmse, m.max_abs_error,
            m.latency_s * 1e3, rise * 1e3, settle * 1e3, r.segments.size());
        EXPECT_EQ(r.segments.size(), 2u);  // up ramp and down ramp
      }
      EXPECT_GT(rmse[0], 0.0);
      EXPECT_GT(rmse[1], 0.0);
    }
  }
}

}  // namespace
}  // namespace kickscope::velocity_test
