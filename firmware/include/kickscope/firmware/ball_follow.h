// Ball following by consensus control (KIKS 2024 TDP 3.3, docs/sources.md): the closed-form consensus input g_c,
// the optimal input g_o and the cost J, as a firmware behaviour evaluated every control tick.
//
// The paper's model, per field axis (its Eq. 1): ball x1' = f(t), robot x2' = a21 (x1 - x2) + g(t), where f is
// the ball's velocity, g the control input and a21 >= 0 the communication weight (the paper takes a21 = 1 in 2D).
// The robot must reach the ball at the horizon T: x1(T) = x2(T) (Eq. 3). The robot's velocity command is
// therefore v = a21 (x1 - x2) + g.
//
//   g_c(t) = f(t) + exp(-a21 t) / T * (x1(0) - x2(0))                                     (Eq. 5 / Eq. 10)
//   J[x2, f, g] = int_0^T ( 1/2 (int_0^t f ds + x1(0) - x2(t))^2 + 1/2 g(t)^2 ) dt             (Eq. 6)
//
// g_o is the input that satisfies Pontryagin's conditions Eqs. (9a)-(9c) with x2(0) given and x2(T) = x1(T). For
// a constant a21 they reduce to x2'' - k^2 x2 = h(t) with k^2 = 1 + a21^2 and h = a21 f - k^2 x1, whose solution
// is (variation of parameters)
//   x2*(t) = e^{kt} (F1(t) + C1) + e^{-kt} (C2 - F2(t)),
//   F1(t) = int_0^t e^{-ks} h(s) / (2k) ds,  F2(t) = int_0^t e^{ks} h(s) / (2k) ds,
//   C1 = (x1(T) - e^{kT} F1(T) + e^{-kT} F2(T) - e^{-kT} x2(0)) / (e^{kT} - e^{-kT}),  C2 = x2(0) - C1,
//   g_o(t) = x2*'(t) - a21 (x1(t) - x2*(t)),  x2*'(t) = k e^{kt} (F1(t) + C1) - k e^{-kt} (C2 - F2(t)).
// With a21 = 1 this is the paper's Eq. (11) setting (k = sqrt 2, h = f - 2 x1, g_o = x2*' + x2* - x1), but the
// printed Eq. (11) differs from this solution: it has -(sqrt2 + 1) e^{-kt} (F2 - C2) where the solution has
// +(sqrt2 - 1) e^{-kt} (F2 - C2); it adds e^{kt} F1' + e^{-kt} F2' = h / sqrt2, where the solution's terms
// e^{kt} F1' - e^{-kt} F2' cancel; and with R = x1(T) - e^{kT} F1(T) + e^{-kT} F2(T) it prints
// C1 = (e^{-kT} x2(0) + R) / (e^{kT} - e^{-kT}) and C2 = (e^{kT} x2(0) + R) / (...) where the two boundary
// conditions give C1 = (R - e^{-kT} x2(0)) / (...) and C2 = (e^{kT} x2(0) - R) / (...). Taken literally it misses
// the ball at T (tests/firmware/ball_follow_test.cpp, eq11_as_printed_does_not_reach_the_ball). We follow
// Eqs. (9a)-(9c) and the boundary conditions, which the paper names as the definition of g_o; tests check that x2*
// solves them.
//
// F1(T), F2(T) and x1(T) need the ball's future: they come from a BallPrediction at the start of the episode.
// F1(t), F2(t) are accumulated from the measured ball each tick (trapezoid rule).
//
// Firmware rules: fixed-size state, no heap, no exceptions, float maths; links only kickscope_core_control.
#pragma once

#include <cstdint>

#include "kickscope/core/control/vec.h"

namespace kickscope::firmware {

struct BallFollowConfig {
  float horizon_s = 1.0f;  ///< T: the robot should be on the ball at t = T
  float a21 = 1.0f;        ///< constant communication weight (paper: a21 = 1)
};

/// The ball's motion predicted from its state: constant speed with a constant turn rate (0: straight line).
/// Field frame, metres, m/s, rad/s CCW.
struct BallPrediction {
  control::Vec2f pos_m = control::Vec2f::Zero();
  control::Vec2f vel_mps = control::Vec2f::Zero();
  float turn_radps = 0.0f;
};

/// Predicted ball position and velocity `s_s` seconds ahead.
control::Vec2f predicted_ball_pos(const BallPrediction& ball, float s_s);
control::Vec2f predicted_ball_vel(const BallPrediction& ball, float s_s);

enum class FollowInput : uint8_t {
  kConsensus,  ///< g_c, Eq. (10)
  kOptimal,    ///< g_o, Eqs. (9a)-(9c)
};

/// One follow episode from t0 (robot clock) to t0 + T. Plain data, per-axis vectors hold (x, y).
struct BallFollowState {
  BallFollowConfig config;
  float t0_s = 0.0f;
  control::Vec2f ball0_m = control::Vec2f::Zero();   ///< x1(0)
  control::Vec2f robot0_m = control::Vec2f::Zero();  ///< x2(0)
  control::Vec2f c1 = control::Vec2f::Zero();        ///< C1 per axis
  control::Vec2f c2 = control::Vec2f::Zero();        ///< C2 per axis
  control::Vec2f f1 = control::Vec2f::Zero();        ///< F1(t_last) per axis
  control::Vec2f f2 = control::Vec2f::Zero();        ///< F2(t_last) per axis
  control::Vec2f last_h = control::Vec2f::Zero();    ///< h(t_last) per axis
  float last_t_s = 0.0f;                             ///< episode time of f1, f2 (0 at the start)
  bool active = false;
};

/// Starts an episode at robot time `t_s`: x2(0) = robot_pos_m, x1(0) = ball.pos_m, and C1, C2 from the
/// prediction of the ball over [0, T] (Simpson's rule, kPredictionSteps intervals). `config.horizon_s` > 0.
void start_ball_follow(BallFollowState& state, const BallFollowConfig& config, float t_s,
                       const control::Vec2f& robot_pos_m, const BallPrediction& ball);
inline constexpr int kPredictionSteps = 256;

/// g_c(t), Eq. (10), at robot time t_s with the measured ball velocity f(t). For t >= T it is f(t).
control::Vec2f consensus_input(const BallFollowState& state, float t_s, const control::Vec2f& ball_vel_mps);

/// g_o(t) at robot time t_s from the measured ball x1(t), f(t); advances F1, F2 to t (call with non-decreasing
/// t_s, once per tick). For t >= T it is f(t).
control::Vec2f optimal_input(BallFollowState& state, float t_s, const control::Vec2f& ball_pos_m,
                             const control::Vec2f& ball_vel_mps);

/// The planned optimal trajectory x2*(t) at the episode time of the last optimal_input call (for tests and
/// telemetry).
control::Vec2f optimal_trajectory(const BallFollowState& state);

/// The field-frame velocity command of the model: v = a21 (x1 - x2) + g.
control::Vec2f follow_velocity(const BallFollowConfig& config, const control::Vec2f& robot_pos_m,
                               const control::Vec2f& ball_pos_m, const control::Vec2f& input);

/// One tick of the behaviour: the input `which` at t_s and the velocity command it gives.
control::Vec2f ball_follow_command(BallFollowState& state, FollowInput which, float t_s,
                                   const control::Vec2f& robot_pos_m, const control::Vec2f& ball_pos_m,
                                   const control::Vec2f& ball_vel_mps);

/// The integrand of J, Eq. (6), per axis: 1/2 (x1 - x2)^2 + 1/2 g^2.
control::Vec2f follow_cost_rate(const control::Vec2f& robot_pos_m, const control::Vec2f& ball_pos_m,
                                const control::Vec2f& input);

}  // namespace kickscope::firmware
