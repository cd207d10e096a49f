// Ball-following inputs of the KIKS 2024 TDP section 3.3 (firmware/ball_follow.h) on hand-made inputs and on the
// paper's ideal model x2' = (x1 - x2) + g for its two cases and three horizons.
#include "kickscope/firmware/ball_follow.h"

#include <cmath>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace kickscope::firmware {
namespace {

using control::Vec2f;

/// The paper's two ball motions from x1(0) = (0, 0): case 1 f = (1, 0), case 2 f = (cos t, sin t).
BallPrediction paper_ball(int paper_case) {
  BallPrediction b;
  b.vel_mps = Vec2f(1.0f, 0.0f);
  b.turn_radps = paper_case == 1 ? 0.0f : 1.0f;
  return b;
}

struct IdealRun {
  Vec2f cost = Vec2f::Zero();  ///< J per axis
  float terminal_error_m = 0.0f;
  float max_plan_deviation_m = 0.0f;  ///< |x2 - x2*| (optimal only)
};

/// Integrates the paper's model with the robot starting at x2(0) = (0, 1), input `which` (or, for blend != 1, the
/// input g_c + blend * (g_o - g_c), which also meets the terminal condition), J by the trapezoid rule.
IdealRun run_ideal(int paper_case, float horizon_s, FollowInput which, float blend = 1.0f) {
  const BallPrediction ball = paper_ball(paper_case);
  BallFollowConfig config;
  config.horizon_s = horizon_s;
  BallFollowState state;
  Vec2f robot(0.0f, 1.0f);
  start_ball_follow(state, config, 0.0f, robot, ball);
  const auto steps = static_cast<int>(std::lround(horizon_s / 2e-4f));
  const float dt = horizon_s / static_cast<float>(steps);
  IdealRun out;
  Vec2f last_rate = Vec2f::Zero();
  for (int i = 0; i <= steps; ++i) {
    const float t = dt * static_cast<float>(i);
    const Vec2f x1 = predicted_ball_pos(ball, t), f = predicted_ball_vel(ball, t);
    Vec2f g;
    if (blend != 1.0f) {
      const Vec2f gc = consensus_input(state, t, f);
      g = gc + blend * (optimal_input(state, t, x1, f) - gc);
    } else if (which == FollowInput::kConsensus) {
      g = consensus_input(state, t, f);
    } else {
      g = optimal_input(state, t, x1, f);
      out.max_plan_deviation_m = std::max(out.max_plan_deviation_m, (optimal_trajectory(state) - robot).norm());
    }
    const Vec2f rate = follow_cost_rate(robot, x1, g);
    if (i > 0) out.cost += 0.5f * dt * (rate + last_rate);
    last_rate = rate;
    if (i == steps) {
      out.terminal_error_m = (x1 - robot).norm();
      break;
    }
    robot += dt * follow_velocity(config, robot, x1, g);
  }
  return out;
}

TEST(ball_follow_test, consensus_input_is_the_papers_eq10) {
  BallFollowConfig config;
  config.horizon_s = 0.5f;
  BallFollowState state;
  BallPrediction ball;
  ball.pos_m = Vec2f(1.0f, 2.0f);
  ball.vel_mps = Vec2f(0.5f, -0.25f);
  start_ball_follow(state, config, 10.0f, Vec2f(0.0f, 1.0f), ball);
  // g_c(0) = f + (x1(0) - x2(0)) / T = (0.5, -0.25) + (1, 1) / 0.5.
  const Vec2f g0 = consensus_input(state, 10.0f, Vec2f(0.5f, -0.25f));
  EXPECT_NEAR(g0.x(), 2.5f, 1e-5f);
  EXPECT_NEAR(g0.y(), 1.75f, 1e-5f);
  // g_c(0.25) = f + e^{-0.25} (1, 1) / 0.5, with the f measured then.
  const Vec2f g1 = consensus_input(state, 10.25f, Vec2f(0.0f, 0.0f));
  EXPECT_NEAR(g1.x(), 2.0f * std::exp(-0.25f), 1e-5f);
  EXPECT_NEAR(g1.y(), 2.0f * std::exp(-0.25f), 1e-5f);
  // After the horizon the input is the ball's velocity.
  const Vec2f g2 = consensus_input(state, 10.6f, Vec2f(0.3f, 0.1f));
  EXPECT_FLOAT_EQ(g2.x(), 0.3f);
  EXPECT_FLOAT_EQ(g2.y(), 0.1f);
}

TEST(ball_follow_test, velocity_command_is_consensus_term_plus_input) {
  BallFollowConfig config;
  config.a21 = 2.0f;
  const Vec2f v = follow_velocity(config, Vec2f(1.0f, 1.0f), Vec2f(2.0f, 0.5f), Vec2f(0.1f, 0.2f));
  EXPECT_FLOAT_EQ(v.x(), 2.0f * 1.0f + 0.1f);
  EXPECT_FLOAT_EQ(v.y(), 2.0f * -0.5f + 0.2f);
  const Vec2f c = follow_cost_rate(Vec2f(1.0f, 1.0f), Vec2f(2.0f, 0.5f), Vec2f(0.1f, 0.2f));
  EXPECT_FLOAT_EQ(c.x(), 0.5f * (1.0f + 0.01f));
  EXPECT_FLOAT_EQ(c.y(), 0.5f * (0.25f + 0.04f));
}

TEST(ball_follow_test, prediction_straight_and_circle) {
  BallPrediction b = paper_ball(1);
  EXPECT_NEAR(predicted_ball_pos(b, 2.0f).x(), 2.0f, 1e-6f);
  EXPECT_NEAR(predicted_ball_pos(b, 2.0f).y(), 0.0f, 1e-6f);
  b = paper_ball(2);  // x1(t) = (sin t, 1 - cos t), f = (cos t, sin t)
  for (float t : {0.3f, 1.0f, 2.5f}) {
    EXPECT_NEAR(predicted_ball_pos(b, t).x(), std::sin(t), 1e-5f);
    EXPECT_NEAR(predicted_ball_pos(b, t).y(), 1.0f - std::cos(t), 1e-5f);
    EXPECT_NEAR(predicted_ball_vel(b, t).x(), std::cos(t), 1e-5f);
    EXPECT_NEAR(predicted_ball_vel(b, t).y(), std::sin(t), 1e-5f);
  }
}

TEST(ball_follow_test, optimal_plan_meets_both_boundary_conditions) {
  for (int paper_case : {1, 2}) {
    for (float horizon : {0.5f, 1.0f, 3.0f}) {
      const BallPrediction ball = paper_ball(paper_case);
      BallFollowConfig config;
      config.horizon_s = horizon;
      BallFollowState state;
      start_ball_follow(state, config, 0.0f, Vec2f(0.0f, 1.0f), ball);
      // x2*(0) = x2(0).
      EXPECT_NEAR(optimal_trajectory(state).x(), 0.0f, 1e-5f);
      EXPECT_NEAR(optimal_trajectory(state).y(), 1.0f, 1e-5f);
      // x2*(T) = x1(T) once F1, F2 are accumulated over [0, T].
      const int n = 2000;
      for (int i = 1; i <= n; ++i) {
        const float t = horizon * static_cast<float>(i) / static_cast<float>(n) * 0.99999f;
        (void)optimal_input(state, t, predicted_ball_pos(ball, t), predicted_ball_vel(ball, t));
      }
      const Vec2f end = predicted_ball_pos(ball, horizon);
      EXPECT_NEAR((optimal_trajectory(state) - end).norm(), 0.0f, 2e-3f) << "case " << paper_case << " T " << horizon;
    }
  }
}

TEST(ball_follow_test, consensus_cost_matches_closed_form_in_case_1) {
  // Case 1: e_x = 0, g_x = 1, so J_x = T/2; e_y(t) = -e^{-t} (1 - t/T), g_y = -e^{-t}/T.
  for (float horizon : {0.5f, 1.0f, 3.0f}) {
    const IdealRun r = run_ideal(1, horizon, FollowInput::kConsensus);
    double jy = 0.0;
    const int n = 100000;
    const double big_t = horizon;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * big_t / n;
      const double e = std::exp(-t) * (1.0 - t / big_t), g = std::exp(-t) / big_t;
      jy += 0.5 * (e * e + g * g) * big_t / n;
    }
    EXPECT_NEAR(r.cost.x(), 0.5f * horizon, 1e-3f * horizon);
    EXPECT_NEAR(r.cost.y(), jy, 1e-3 * jy) << "T " << horizon;
    EXPECT_LT(r.terminal_error_m, 1e-3f);
  }
}

TEST(ball_follow_test, optimal_cost_is_not_above_consensus_cost_on_the_papers_cases) {
  for (int paper_case : {1, 2}) {
    for (float horizon : {0.5f, 1.0f, 3.0f}) {
      const IdealRun c = run_ideal(paper_case, horizon, FollowInput::kConsensus);
      const IdealRun o = run_ideal(paper_case, horizon, FollowInput::kOptimal);
      SCOPED_TRACE(::testing::Message() << "case " << paper_case << " T " << horizon);
      EXPECT_LE(o.cost.x(), c.cost.x() + 1e-5f);
      EXPECT_LE(o.cost.y(), c.cost.y() + 1e-5f);
      EXPECT_LT(o.cost.sum(), c.cost.sum());
      EXPECT_LT(o.terminal_error_m, 5e-3f);
      EXPECT_LT(c.terminal_error_m, 5e-3f);
      // Driving with g_o puts the robot on the planned optimal trajectory x2*.
      EXPECT_LT(o.max_plan_deviation_m, 5e-3f);
    }
  }
}

TEST(ball_follow_test, optimal_input_is_a_minimum_along_admissible_blends) {
  // g_c + s (g_o - g_c) meets the terminal condition for every s; J is convex in s with its minimum at s = 1.
  for (int paper_case : {1, 2}) {
    for (float horizon : {0.5f, 1.0f, 3.0f}) {
      const float j_opt = run_ideal(paper_case, horizon, FollowInput::kOptimal).cost.sum();
      for (float s : {0.5f, 0.9f, 1.1f, 1.5f}) {
        const IdealRun b = run_ideal(paper_case, horizon, FollowInput::kOptimal, s);
        EXPECT_GT(b.cost.sum(), j_opt) << "case " << paper_case << " T " << horizon << " s " << s;
        EXPECT_LT(b.terminal_error_m, 5e-3f);
      }
    }
  }
}

/// The paper's Eq. (11) and its C1, C2 exactly as printed (a21 = 1, k = sqrt 2, x2(T) := x1(T)), on one axis of
/// case `paper_case`, driven through the ideal model: returns |x1(T) - x2(T)| and J for that axis.
std::pair<double, double> printed_eq11(int paper_case, int axis, double horizon) {
  const double k = std::sqrt(2.0);
  const auto x1 = [&](double t) {
    return paper_case == 1 ? (axis == 0 ? t : 0.0) : (axis == 0 ? std::sin(t) : 1.0 - std::cos(t));
  };
  const auto f = [&](double t) {
    return paper_case == 1 ? (axis == 0 ? 1.0 : 0.0) : (axis == 0 ? std::cos(t) : std::sin(t));
  };
  const auto h = [&](double t) { return f(t) - 2.0 * x1(t); };
  const int n = 20000;
  const double dt = horizon / n;
  std::vector<double> f1(n + 1, 0.0), f2(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    const double a = i * dt, b = a + dt;
    f1[i + 1] = f1[i] + 0.5 * dt * (std::exp(-k * a) * h(a) + std::exp(-k * b) * h(b)) / (2.0 * k);
    f2[i + 1] = f2[i] + 0.5 * dt * (std::exp(k * a) * h(a) + std::exp(k * b) * h(b)) / (2.0 * k);
  }
  const double x20 = axis == 0 ? 0.0 : 1.0;
  const double ep = std::exp(k * horizon), em = std::exp(-k * horizon), d = ep - em;
  const double rest = x1(horizon) - ep * f1[n] + em * f2[n];
  const double c1 = (em * x20 + rest) / d, c2 = (ep * x20 + rest) / d;  // as printed (F1(0) = F2(0) = 0)
  double x2 = x20, cost = 0.0, last = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt, e1 = std::exp(k * t), e2 = std::exp(-k * t);
    const double g = (k + 1.0) * (e1 * (f1[i] + c1) - e2 * (f2[i] - c2)) + e1 * (e2 * h(t) / (2.0 * k)) +
                     e2 * (e1 * h(t) / (2.0 * k)) - x1(t);
    const double e = x1(t) - x2;
    const double rate = 0.5 * (e * e + g * g);
    if (i > 0) cost += 0.5 * dt * (rate + last);
    last = rate;
    if (i < n) x2 += dt * (e + g);
  }
  return {std::abs(x1(horizon) - x2), cost};
}

TEST(ball_follow_test, eq11_as_printed_does_not_reach_the_ball) {
  // Why ball_follow.h solves Eqs. (9a)-(9c) instead of transcribing Eq. (11): taken literally, the printed formula
  // misses the ball at T by 0.4 to 2.0 m and costs 1.8 to 7.3 times what g_c costs on the paper's six cases.
  for (int paper_case : {1, 2}) {
    for (float horizon : {0.5f, 1.0f, 3.0f}) {
      const auto px = printed_eq11(paper_case, 0, horizon), py = printed_eq11(paper_case, 1, horizon);
      const IdealRun c = run_ideal(paper_case, horizon, FollowInput::kConsensus);
      SCOPED_TRACE(::testing::Message() << "case " << paper_case << " T " << horizon);
      EXPECT_GT(std::hypot(px.first, py.first), 0.25);
      EXPECT_GT(px.second + py.second, 1.5 * c.cost.sum());
    }
  }
}

TEST(ball_follow_test, behaviour_tick_gives_the_model_velocity) {
  const BallPrediction ball = paper_ball(1);
  BallFollowConfig config;
  BallFollowState state;
  start_ball_follow(state, config, 0.0f, Vec2f(0.0f, 1.0f), ball);
  const Vec2f v =
      ball_follow_command(state, FollowInput::kConsensus, 0.0f, Vec2f(0.0f, 1.0f), ball.pos_m, ball.vel_mps);
  // (x1 - x2) + f + (x1(0) - x2(0)) / T = (0, -1) + (1, 0) + (0, -1).
  EXPECT_NEAR(v.x(), 1.0f, 1e-6f);
  EXPECT_NEAR(v.y(), -2.0f, 1e-6f);
  // Inactive state (never started): the input is the ball's velocity.
  BallFollowState idle;
  const Vec2f vi =
      ball_follow_command(idle, FollowInput::kOptimal, 0.0f, Vec2f(0.0f, 0.0f), Vec2f(1.0f, 0.0f), Vec2f(0.2f, 0.0f));
  EXPECT_NEAR(vi.x(), 1.2f, 1e-6f);
}

}  // namespace
}  // namespace kickscope::firmware
