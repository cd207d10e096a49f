// Ball-following scenarios (KIKS 2024 TDP section 3.3): a simulated robot runs the firmware ball-follow behaviour
// (firmware/ball_follow.h) with the consensus input g_c and with the optimal input g_o while the ball moves on a
// prescribed path (the paper's case 1, straight, or case 2, a circle); the cost J of each over the horizon T.
#pragma once

#include <map>
#include <string>

#include "kickscope/firmware/ball_follow.h"
#include "kickscope/firmware/robot_controller.h"

namespace kickscope::sim {

struct ScenarioSpec;
struct ScenarioTrace;

/// The ball-follow part of a ScenarioSpec (kind kBallFollow). The ball starts at ScenarioSpec::ball_pos_m with
/// velocity ScenarioSpec::ball_vel_mps and turns at ball_turn_radps (0: the paper's case 1, f = (1, 0) for a
/// velocity (1, 0); 1 rad/s: case 2, f = (cos t, sin t)); it moves kinematically (no friction, no walls). The
/// robot starts at ScenarioSpec::start_pos_m (paper: x1(0) = (0, 0), x2(0) = (0, 1)).
struct BallFollowSpec {
  double horizon_s = 1.0;  ///< T of the paper (0.5, 1 and 3 s)
  double ball_turn_radps = 0.0;
  double a21 = 1.0;  ///< the paper's communication weight
};

/// Runs the robot twice, once per input, each for max(duration_s, T) with the behaviour on the robot at the
/// control rate (true robot and ball state, no radio link), and the paper's ideal model x2' = a21 (x1 - x2) + g once
/// per input. Metrics (J by the trapezoid rule over [0, T], per axis and summed, Eq. 6):
///   cost_consensus[_x|_y], cost_optimal[_x|_y]  simulated robot; g = its true velocity - a21 (x1 - x2)
///   ideal_cost_consensus, ideal_cost_optimal    the ideal model
///   cost_ratio                                  cost_optimal / cost_consensus
///   terminal_error_consensus_m, terminal_error_optimal_m  |x1(T) - x2(T)| of the simulated robot
/// The trace (command and truth in the robot frame, poses) is the g_o run's. Deterministic for a given spec.
ScenarioTrace run_ball_follow(const ScenarioSpec& spec, const firmware::ControllerConfig& controller);

/// The paper's ideal model for `input` with the ball and robot starts of `spec` (integration step dt_s): J per
/// axis and |x1(T) - x2(T)|, under the keys cost_x, cost_y, cost, terminal_error_m.
std::map<std::string, double> ideal_ball_follow(const ScenarioSpec& spec, firmware::FollowInput input,
                                                double dt_s = 1e-4);

}  // namespace kickscope::sim
