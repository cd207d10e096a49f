// Symmetry properties: mirroring the field (180-degree rotation, sides flipped) mirrors every event position
// and changes nothing else; swapping the team colours swaps every team and changes nothing else.
#include <gtest/gtest.h>

#include <algorithm>

#include "scenario.h"

namespace kickscope::analysis {
namespace {

using scenario::ScenarioOptions;
using scenario::short_match;

/// How one result maps onto another: positions (identity or negation) and teams (identity or swap).
struct Symmetry {
  bool mirror = false;
  bool swap = false;
  Vec2 pos(const Vec2& p) const { return mirror ? Vec2(-p) : p; }
  TeamColor team(TeamColor t) const { return swap ? other(t) : t; }
};

constexpr double kTol = 1e-6;

void expect_pos(const Vec2& expected, const Vec2& actual, const char* what, size_t i) {
  EXPECT_NEAR(expected.x(), actual.x(), kTol) << what << " " << i;
  EXPECT_NEAR(expected.y(), actual.y(), kTol) << what << " " << i;
}

void expect_mapped(const MatchResult& a, const MatchResult& b, const Symmetry& s) {
  ASSERT_EQ(a.kicks.size(), b.kicks.size());
  for (size_t i = 0; i < a.kicks.size(); ++i) {
    const Kick& x = a.kicks[i];
    const Kick& y = b.kicks[i];
    EXPECT_NEAR(x.t_s, y.t_s, kTol);
    expect_pos(s.pos(x.pos_m), y.pos_m, "kick", i);
    expect_pos(s.pos(x.dir), y.dir, "kick dir", i);
    EXPECT_NEAR(x.speed_mps, y.speed_mps, kTol);
    EXPECT_EQ(s.team(x.team), y.team);
    EXPECT_EQ(x.robot_id, y.robot_id);
    EXPECT_EQ(x.attack_dir * (s.mirror ? -1 : 1), y.attack_dir);  // a swap swaps the referee's sides too
    ASSERT_EQ(x.robots.size(), y.robots.size());
    for (const auto& r : x.robots) {
      const bool found = std::any_of(y.robots.begin(), y.robots.end(), [&](const RobotSnapshot& q) {
        return q.team == s.team(r.team) && q.id == r.id && (q.pos_m - s.pos(r.pos_m)).norm() < kTol;
      });
      EXPECT_TRUE(found) << "robot " << r.id << " at kick " << i;
    }
  }
  ASSERT_EQ(a.touches.size(), b.touches.size());
  for (size_t i = 0; i < a.touches.size(); ++i) {
    EXPECT_EQ(s.team(a.touches[i].team), b.touches[i].team);
    EXPECT_EQ(a.touches[i].robot_id, b.touches[i].robot_id);
    expect_pos(s.pos(a.touches[i].pos_m), b.touches[i].pos_m, "touch", i);
  }
  ASSERT_EQ(a.passes.size(), b.passes.size());
  for (size_t i = 0; i < a.passes.size(); ++i) {
    EXPECT_EQ(a.passes[i].outcome, b.passes[i].outcome);
    EXPECT_EQ(s.team(a.passes[i].team), b.passes[i].team);
    EXPECT_EQ(s.team(a.passes[i].receiver_team), b.passes[i].receiver_team);
    EXPECT_EQ(a.passes[i].receiver_id, b.passes[i].receiver_id);
    ASSERT_EQ(a.passes[i].offside.has_value(), b.passes[i].offside.has_value());
    if (a.passes[i].offside) {
      // Attack-frame quantities are invariant.
      EXPECT_NEAR(a.passes[i].offside->line_x_m, b.passes[i].offside->line_x_m, kTol);
      EXPECT_EQ(a.passes[i].offside->offside, b.passes[i].offside->offside);
    }
  }
  ASSERT_EQ(a.shots.size(), b.shots.size());
  for (size_t i = 0; i < a.shots.size(); ++i) {
    EXPECT_EQ(s.team(a.shots[i].team), b.shots[i].team);
    EXPECT_EQ(a.shots[i].outcome, b.shots[i].outcome);
    EXPECT_EQ(a.shots[i].zone, b.shots[i].zone);
    expect_pos(s.pos(a.shots[i].pos_m), b.shots[i].pos_m, "shot", i);
  }
  ASSERT_EQ(a.goals.size(), b.goals.size());
  for (size_t i = 0; i < a.goals.size(); ++i) {
    EXPECT_EQ(s.team(a.goals[i].team), b.goals[i].team);
    EXPECT_EQ(a.goals[i].kick, b.goals[i].kick);
    EXPECT_EQ(a.goals[i].revoked, b.goals[i].revoked);
  }
  ASSERT_EQ(a.possessions.size(), b.possessions.size());
  for (size_t i = 0; i < a.possessions.size(); ++i) {
    EXPECT_EQ(s.team(a.possessions[i].team), b.possessions[i].team);
    EXPECT_EQ(a.possessions[i].cause, b.possessions[i].cause);
    EXPECT_EQ(a.possessions[i].end, b.possessions[i].end);
    EXPECT_EQ(a.possessions[i].reached_attacking_third, b.possessions[i].reached_attacking_third);
    expect_pos(s.pos(a.possessions[i].start_pos_m), b.possessions[i].start_pos_m, "possession", i);
  }
  ASSERT_EQ(a.attack_starts.size(), b.attack_starts.size());
  for (size_t i = 0; i < a.attack_starts.size(); ++i) {
    EXPECT_EQ(s.team(a.attack_starts[i].team), b.attack_starts[i].team);
    EXPECT_EQ(a.attack_starts[i].zone, b.attack_starts[i].zone);
    expect_pos(s.pos(a.attack_starts[i].pos_m), b.attack_starts[i].pos_m, "attack start", i);
  }
  // Samples of one moment come yellow first: compare them as sets per moment.
  ASSERT_EQ(a.offside_samples.size(), b.offside_samples.size());
  for (size_t i = 0; i < a.offside_samples.size(); ++i) {
    const OffsideSample& x = a.offside_samples[i];
    const bool found = std::any_of(b.offside_samples.begin(), b.offside_samples.end(), [&](const OffsideSample& y) {
      return std::abs(y.t_s - x.t_s) < kTol && y.defending == s.team(x.defending) &&
             std::abs(y.line_x_m - x.line_x_m) < kTol;
    });
    EXPECT_TRUE(found) << "offside sample " << i;
  }
}

class property_test : public ::testing::TestWithParam<uint32_t> {};

TEST_P(property_test, mirroring_the_field_mirrors_the_events) {
  ScenarioOptions o;
  o.seed = GetParam();
  o.miss_probability = 0.05;
  o.false_ball_probability = 0.02;
  const MatchResult plain = short_match(o);
  ASSERT_FALSE(plain.shots.empty());
  ASSERT_FALSE(plain.passes.empty());
  o.mirror = true;
  expect_mapped(plain, short_match(o), Symmetry{true, false});
}

TEST_P(property_test, swapping_the_colours_swaps_the_teams) {
  ScenarioOptions o;
  o.seed = GetParam();
  o.miss_probability = 0.05;
  o.false_ball_probability = 0.02;
  const MatchResult plain = short_match(o);
  o.swap_colors = true;
  const MatchResult swapped = short_match(o);
  expect_mapped(plain, swapped, Symmetry{false, true});
  EXPECT_EQ(plain.info.yellow_name, swapped.info.blue_name);
  EXPECT_EQ(plain.info.yellow_score, swapped.info.blue_score);
}

TEST_P(property_test, mirroring_and_swapping_together) {
  ScenarioOptions o;
  o.seed = GetParam();
  const MatchResult plain = short_match(o);
  o.mirror = true;
  o.swap_colors = true;
  expect_mapped(plain, short_match(o), Symmetry{true, true});
}

INSTANTIATE_TEST_SUITE_P(seeds, property_test, ::testing::Values(1u, 2u, 3u));

}  // namespace
}  // namespace kickscope::analysis
