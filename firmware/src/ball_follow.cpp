// Consensus and optimal ball-following inputs of the KIKS 2024 TDP section 3.3 (equations in ball_follow.h).
#include "kickscope/firmware/ball_follow.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware {
namespace {

using control::Vec2f;

float k_of(const BallFollowConfig& c) {
  return std::sqrt(1.0f + c.a21 * c.a21);
}

/// h(s) = a21 f(s) - k^2 x1(s), per axis.
Vec2f h_of(const BallFollowConfig& c, const Vec2f& ball_pos_m, const Vec2f& ball_vel_mps) {
  const float k2 = 1.0f + c.a21 * c.a21;
  return c.a21 * ball_vel_mps - k2 * ball_pos_m;
}

}  // namespace

Vec2f predicted_ball_pos(const BallPrediction& ball, float s_s) {
  const float w = ball.turn_radps;
  if (std::abs(w * s_s) < 1e-4f) {
    // Straight (second-order term of the turn kept for continuity).
    const Vec2f turn_acc(-w * ball.vel_mps.y(), w * ball.vel_mps.x());
    return ball.pos_m + ball.vel_mps * s_s + 0.5f * turn_acc * s_s * s_s;
  }
  const float sn = std::sin(w * s_s), cs = std::cos(w * s_s);
  // int_0^s R(w u) v du = (1/w) [[sin, -(1 - cos)], [1 - cos, sin]] v.
  const Vec2f d((sn * ball.vel_mps.x() - (1.0f - cs) * ball.vel_mps.y()) / w,
                ((1.0f - cs) * ball.vel_mps.x() + sn * ball.vel_mps.y()) / w);
  return ball.pos_m + d;
}

Vec2f predicted_ball_vel(const BallPrediction& ball, float s_s) {
  return control::rotate(ball.vel_mps, ball.turn_radps * s_s);
}

void start_ball_follow(BallFollowState& state, const BallFollowConfig& config, float t_s, const Vec2f& robot_pos_m,
                       const BallPrediction& ball) {
  state = BallFollowState{};
  state.config = config;
  state.t0_s = t_s;
  state.ball0_m = ball.pos_m;
  state.robot0_m = robot_pos_m;
  const float k = k_of(config);
  const float big_t = config.horizon_s;
  // F1(T), F2(T) by Simpson's rule over the predicted ball.
  Vec2f f1_t = Vec2f::Zero(), f2_t = Vec2f::Zero();
  const float ds = big_t / static_cast<float>(kPredictionSteps);
  for (int i = 0; i <= kPredictionSteps; ++i) {
    const float s = ds * static_cast<float>(i);
    const float wgt = (i == 0 || i == kPredictionSteps) ? 1.0f : (i % 2 == 1 ? 4.0f : 2.0f);
    const Vec2f h = h_of(config, predicted_ball_pos(ball, s), predicted_ball_vel(ball, s));
    f1_t += wgt * std::exp(-k * s) * h;
    f2_t += wgt * std::exp(k * s) * h;
  }
  f1_t *= ds / 3.0f / (2.0f * k);
  f2_t *= ds / 3.0f / (2.0f * k);
  const float ep = std::exp(k * big_t), em = std::exp(-k * big_t);
  const Vec2f ball_t = predicted_ball_pos(ball, big_t);  // x2(T) = x1(T)
  state.c1 = (ball_t - ep * f1_t + em * f2_t - em * robot_pos_m) / (ep - em);
  state.c2 = robot_pos_m - state.c1;
  state.last_h = h_of(config, ball.pos_m, ball.vel_mps);
  state.active = true;
}

Vec2f consensus_input(const BallFollowState& state, float t_s, const Vec2f& ball_vel_mps) {
  const float tau = t_s - state.t0_s;
  if (!state.active || tau >= state.config.horizon_s) return ball_vel_mps;
  const float decay = std::exp(-state.config.a21 * std::max(tau, 0.0f));
  return ball_vel_mps + (decay / state.config.horizon_s) * (state.ball0_m - state.robot0_m);
}

Vec2f optimal_input(BallFollowState& state, float t_s, const Vec2f& ball_pos_m, const Vec2f& ball_vel_mps) {
  const float tau = t_s - state.t0_s;
  if (!state.active || tau >= state.config.horizon_s) return ball_vel_mps;
  const float k = k_of(state.config);
  const float now = std::max(tau, 0.0f);
  const Vec2f h = h_of(state.config, ball_pos_m, ball_vel_mps);
  if (now > state.last_t_s) {
    const float dt = now - state.last_t_s;
    const float inv_2k = 0.5f / k;
    state.f1 += 0.5f * dt * inv_2k * (std::exp(-k * state.last_t_s) * state.last_h + std::exp(-k * now) * h);
    state.f2 += 0.5f * dt * inv_2k * (std::exp(k * state.last_t_s) * state.last_h + std::exp(k * now) * h);
    state.last_t_s = now;
  }
  state.last_h = h;
  const float ep = std::exp(k * now), em = std::exp(-k * now);
  const Vec2f x2 = ep * (state.f1 + state.c1) + em * (state.c2 - state.f2);
  const Vec2f x2_dot = k * ep * (state.f1 + state.c1) - k * em * (state.c2 - state.f2);
  return x2_dot - state.config.a21 * (ball_pos_m - x2);
}

Vec2f optimal_trajectory(const BallFollowState& state) {
  const float k = k_of(state.config);
  const float ep = std::exp(k * state.last_t_s), em = std::exp(-k * state.last_t_s);
  return ep * (state.f1 + state.c1) + em * (state.c2 - state.f2);
}

Vec2f follow_velocity(const BallFollowConfig& config, const Vec2f& robot_pos_m, const Vec2f& ball_pos_m,
                      const Vec2f& input) {
  return config.a21 * (ball_pos_m - robot_pos_m) + input;
}

Vec2f ball_follow_command(BallFollowState& state, FollowInput which, float t_s, const Vec2f& robot_pos_m,
                          const Vec2f& ball_pos_m, const Vec2f& ball_vel_mps) {
  const Vec2f g = which == FollowInput::kConsensus ? consensus_input(state, t_s, ball_vel_mps)
                                                   : optimal_input(state, t_s, ball_pos_m, ball_vel_mps);
  return follow_velocity(state.config, robot_pos_m, ball_pos_m, g);
}

Vec2f follow_cost_rate(const Vec2f& robot_pos_m, const Vec2f& ball_pos_m, const Vec2f& input) {
  const Vec2f e = ball_pos_m - robot_pos_m;
  return 0.5f * (e.cwiseProduct(e) + input.cwiseProduct(input));
}

}  // namespace kickscope::firmware
