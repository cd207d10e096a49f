// Ball-following scenarios in the simulator (sim/ball_follow_scenario.h) and their stored regression runs
// (data/runs/ball_follow_*.json): the paper's two cases for T = 0.5, 1 and 3 s.
#include "kickscope/sim/ball_follow_scenario.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "kickscope/sim/regress.h"
#include "kickscope/sim/scenario.h"
#include "support/run.h"

namespace kickscope::sim {
namespace {

ScenarioSpec paper_case(int which, double horizon_s) {
  ScenarioSpec s;
  s.kind = ScenarioKind::kBallFollow;
  s.start_pos_m = Vec2(0.0, 1.0);  // x2(0) = (0, 1)
  s.ball_pos_m = Vec2(0.0, 0.0);   // x1(0) = (0, 0)
  s.ball_vel_mps = Vec2(1.0, 0.0);
  s.ball_follow.horizon_s = horizon_s;
  s.ball_follow.ball_turn_radps = which == 1 ? 0.0 : 1.0;
  s.duration_s = horizon_s;
  return s;
}

class ball_follow_cases_test : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(ball_follow_cases_test, optimal_cost_not_above_consensus_cost_in_the_papers_model) {
  const auto [which, horizon] = GetParam();
  const ScenarioSpec spec = paper_case(which, horizon);
  const auto c = ideal_ball_follow(spec, firmware::FollowInput::kConsensus);
  const auto o = ideal_ball_follow(spec, firmware::FollowInput::kOptimal);
  EXPECT_LE(o.at("cost_x"), c.at("cost_x") + 1e-6);
  EXPECT_LE(o.at("cost_y"), c.at("cost_y") + 1e-6);
  EXPECT_LT(o.at("cost"), c.at("cost"));
  EXPECT_LT(c.at("terminal_error_m"), 2e-3);
  EXPECT_LT(o.at("terminal_error_m"), 2e-3);
}

TEST_P(ball_follow_cases_test, simulated_robot_reports_every_metric) {
  const auto [which, horizon] = GetParam();
  const ScenarioTrace t = run_scenario(paper_case(which, horizon), firmware::ControllerConfig::match());
  for (const char* name : {"cost_consensus", "cost_consensus_x", "cost_consensus_y", "cost_optimal", "cost_optimal_x",
                           "cost_optimal_y", "cost_ratio", "terminal_error_consensus_m", "terminal_error_optimal_m",
                           "ideal_cost_consensus", "ideal_cost_optimal"}) {
    ASSERT_EQ(t.metrics.count(name), 1u) << name;
    EXPECT_TRUE(std::isfinite(t.metrics.at(name))) << name;
  }
  EXPECT_NEAR(t.metrics.at("cost_consensus"), t.metrics.at("cost_consensus_x") + t.metrics.at("cost_consensus_y"),
              1e-12);
  EXPECT_FALSE(t.poses.empty());
  EXPECT_EQ(t.command.size(), t.truth.size());
}

INSTANTIATE_TEST_SUITE_P(paper, ball_follow_cases_test,
                         ::testing::Combine(::testing::Values(1, 2), ::testing::Values(0.5, 1.0, 3.0)));

TEST(ball_follow_scenario_test, with_a_three_second_horizon_the_simulated_robot_also_does_better_with_g_o) {
  // At T = 3 s the robot can follow both inputs; at 0.5 and 1 s its 3 m/s^2 ramp and wheel grip cannot, and the
  // open-loop g_o then costs more than g_c (data/runs/ball_follow_*_T0_5.json, *_T1.json; docs/localization.md).
  for (int which : {1, 2}) {
    const ScenarioTrace t = run_scenario(paper_case(which, 3.0), firmware::ControllerConfig::match());
    EXPECT_LT(t.metrics.at("cost_optimal"), t.metrics.at("cost_consensus")) << which;
    EXPECT_LT(t.metrics.at("terminal_error_optimal_m"), 0.05) << which;
    EXPECT_LT(t.metrics.at("terminal_error_consensus_m"), 0.05) << which;
  }
}

TEST(ball_follow_scenario_test, manifest_parses_the_ball_follow_block) {
  const std::string text = R"({"format": "kickscope-run/1", "name": "bf", "scenario": {"kind": "ball_follow",
      "duration_s": 1.0, "ball_follow": {"horizon_s": 1.0, "ball_turn_radps": 1.0, "a21": 1.0}},
      "controller": {"preset": "match"}, "metrics": [{"name": "cost_optimal", "baseline": 0.5, "abs_tol": 0.01}]})";
  const auto m = parse_manifest(text, "run.json");
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->scenario.kind, ScenarioKind::kBallFollow);
  EXPECT_EQ(m->scenario.ball_follow.ball_turn_radps, 1.0);
  const auto bad = parse_manifest(R"({"format": "kickscope-run/1", "name": "bf", "scenario": {"kind": "ball_follow",
      "ball_follow": {"horizon_s": 1.0, "turn": 1.0}}, "controller": {}, "metrics": []})",
                                  "run.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().message, "run.json: scenario.ball_follow.turn: unknown key");
  const auto zero = parse_manifest(R"({"format": "kickscope-run/1", "name": "bf", "scenario": {"kind": "ball_follow",
      "ball_follow": {"horizon_s": 0.0}}, "controller": {}, "metrics": []})",
                                   "run.json");
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.error().message, "run.json: scenario.ball_follow.horizon_s: must be > 0");
}

TEST(ball_follow_scenario_test, stored_runs_pass_regress) {
  const std::string dir = std::string(KICKSCOPE_DATA_DIR) + "/runs/";
  std::string args;
  for (const char* c : {"straight", "circle"}) {
    for (const char* t : {"T0_5", "T1", "T3"}) args += " '" + dir + "ball_follow_" + c + "_" + t + ".json'";
  }
  const auto r = testing::run_kickscope("regress" + args);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("ball_follow_circle_T3"), std::string::npos);
}

}  // namespace
}  // namespace kickscope::sim
