// Tests of the sonar localisation: the seed's voting example, candidates from hand-computed ranges (with a
// sonar blocked by another robot), and the growing rejection gate.
#include <array>
#include <cmath>

#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/localize.h"
#include "rcj_fixture.h"

namespace kickscope::firmware::rcj {
namespace {

TEST(rcj_localize_test, seed_voting_example_keeps_92_87_90_93) {
  const std::array<float, 7> px{92.0f, 45.0f, 50.0f, 87.0f, 90.0f, 120.0f, 93.0f};
  std::array<bool, 7> keep{};
  EXPECT_EQ(consensus_filter(px, 7.0f, 2, keep), 4);
  const std::array<bool, 7> expected{true, false, false, true, true, false, true};
  EXPECT_EQ(keep, expected);
  float sum = 0.0f;
  for (size_t i = 0; i < px.size(); ++i) sum += keep[i] ? px[i] : 0.0f;
  EXPECT_FLOAT_EQ(sum / 4.0f, 90.5f);  // the seed's "mean of the remaining values"
}

TEST(rcj_localize_test, voting_counts_strictly_within_the_tolerance) {
  const std::array<float, 3> v{10.0f, 17.0f, 16.9f};
  std::array<bool, 3> keep{};
  // 10 and 17 differ by exactly 7: not "less than 7"; 10 and 16.9 do agree.
  EXPECT_EQ(consensus_filter(v, 7.0f, 2, keep), 1);
  EXPECT_FALSE(keep[0]);
  EXPECT_FALSE(keep[1]);
  EXPECT_TRUE(keep[2]);
}

// Robot at (-0.40, 0.60), heading 0, sonar mount radius 0.08 m, cone 15 degrees (half 7.5), field 2.43 x 1.82 m
// with the goals in the outer area (back walls at |x| = 1.169). Ranges by hand, d the sensor-to-wall distance:
//   sonar 0 (0 deg): sensor (-0.32, 0.60), end wall +1.215: r = 1.535 (cone edges reach y 0.40..0.80, no goal)
//   sonar 2 (60 deg): sensor (-0.36, 0.6693), side wall: d = 0.2407, off-axis 30 deg: r = d / cos(22.5) = 0.26053
//   sonar 3 (90 deg): sensor (-0.40, 0.68): r = 0.23
//   sonar 4 (120 deg): as sonar 2 mirrored: r = 0.26053
//   sonar 6 (180 deg): sensor (-0.48, 0.60), end wall -1.215: r = 0.735
//   sonar 9 (270 deg): sensor (-0.40, 0.52), side wall -0.91: r = 1.43
//   sonar 10 (300 deg): sensor (-0.36, 0.5307): d = 1.4407, r = 1.4407 / cos(22.5) = 1.55940
//   sonar 11 (330 deg): sensor (-0.33072, 0.56); the cone's upper edge (337.5 deg) enters the right goal's mouth
//     and meets its back wall x = 1.169 at t = (1.169 + 0.33072) / cos(22.5) = 1.62307 (y = -0.061), nearer
//     than anything else in the cone (the post (1.095, -0.30) is in it at 1.665 m): r = 1.62307, an x candidate
// Sonars 1, 5 (60 deg off the y axis) and 8 (60 deg off x) give no candidate; sonar 7 (210 deg, sensor
// (-0.4693, 0.56)) has the left goal's post (-1.095, 0.30) in its cone at 202.6 deg: its echo comes from the
// post at 0.678 m, not from the goal back (which would give x = -0.473), so it must be left out. Readings of
// 1, 5 and 8 below are what their nearest echo roughly is.
using fixture::kRanges;  // the readings above (rcj_fixture.h)

TEST(rcj_localize_test, candidates_from_hand_computed_ranges) {
  AxisCandidates xs;
  AxisCandidates ys;
  sonar_candidates(FieldModel{}, RobotGeometry{}, LocalizerConfig{}, kRanges, 0.0f, Vec2f(-0.38f, 0.58f), &xs, &ys);
  ASSERT_EQ(xs.count, 3);
  EXPECT_EQ(xs.sonar[0], 0);
  EXPECT_EQ(xs.sonar[1], 6);
  EXPECT_EQ(xs.sonar[2], 11);
  for (int i = 0; i < xs.count; ++i) EXPECT_NEAR(xs.value_m[static_cast<size_t>(i)], -0.40f, 5e-4f);
  ASSERT_EQ(ys.count, 5);
  const std::array<int, 5> y_sonars{2, 3, 4, 9, 10};
  for (int i = 0; i < ys.count; ++i) {
    EXPECT_EQ(ys.sonar[static_cast<size_t>(i)], y_sonars[static_cast<size_t>(i)]);
    EXPECT_NEAR(ys.value_m[static_cast<size_t>(i)], 0.60f, 1e-4f);
  }
}

TEST(rcj_localize_test, localises_the_known_pose) {
  SonarLocalizer loc(FieldModel{}, RobotGeometry{});
  loc.reset(-0.38f, 0.58f);
  EXPECT_EQ(loc.update(kRanges, 0.0f, 0.01f), 2);
  EXPECT_NEAR(loc.position().x(), -0.40f, 1e-4f);
  EXPECT_NEAR(loc.position().y(), 0.60f, 1e-4f);
  EXPECT_EQ(loc.y().accepted(), 5);
}

TEST(rcj_localize_test, a_sonar_blocked_by_a_robot_is_voted_out) {
  std::array<float, kSonarCount> r = kRanges;
  r[3] = 0.10f;  // another robot 10 cm above us: y candidate 0.73
  r[9] = 0.50f;  // and one below: y candidate -0.33
  SonarLocalizer loc(FieldModel{}, RobotGeometry{});
  loc.reset(-0.40f, 0.60f);
  loc.update(r, 0.0f, 0.01f);
  EXPECT_EQ(loc.last_y_candidates().count, 5);
  EXPECT_EQ(loc.y().accepted(), 3);
  EXPECT_NEAR(loc.position().y(), 0.60f, 1e-4f);
}

TEST(rcj_localize_test, same_pose_turned_by_the_heading) {
  // Heading 90 degrees: every sonar index shifts by 3, ranges follow their field directions.
  std::array<float, kSonarCount> r{};
  for (int i = 0; i < kSonarCount; ++i) r[static_cast<size_t>((i + 9) % kSonarCount)] = kRanges[static_cast<size_t>(i)];
  SonarLocalizer loc(FieldModel{}, RobotGeometry{});
  loc.reset(-0.38f, 0.62f);
  EXPECT_EQ(loc.update(r, 1.5707963f, 0.01f), 2);
  EXPECT_NEAR(loc.position().x(), -0.40f, 1e-3f);
  EXPECT_NEAR(loc.position().y(), 0.60f, 1e-3f);
}

TEST(rcj_localize_test, goal_back_wall_is_used_in_front_of_a_goal) {
  // Robot at (0.50, 0.0), heading 0: sonar 0's sensor at 0.58 sees the goal back at 1.169 (r 0.589), not the
  // end wall; sonar 6's sensor at 0.42 sees the other goal back at -1.169: r = 1.589. Both cones stay within
  // |y| < 0.21 at the goal, inside its 0.30 m half width.
  std::array<float, kSonarCount> r{};
  r[0] = 0.589f;
  r[6] = 1.589f;
  AxisCandidates xs;
  AxisCandidates ys;
  sonar_candidates(FieldModel{}, RobotGeometry{}, LocalizerConfig{}, r, 0.0f, Vec2f(0.5f, 0.0f), &xs, &ys);
  ASSERT_EQ(xs.count, 2);
  EXPECT_NEAR(xs.value_m[0], 0.50f, 1e-4f);
  EXPECT_NEAR(xs.value_m[1], 0.50f, 1e-4f);
}

TEST(rcj_localize_test, estimate_is_kept_where_the_robot_can_be) {
  SonarLocalizer loc(FieldModel{}, RobotGeometry{});  // robot radius 0.09
  loc.reset(1.5f, -1.2f);                             // dead reckoning pushed it through a wall
  loc.clamp_to_field(0.09f);
  EXPECT_FLOAT_EQ(loc.position().x(), 1.125f);  // 1.215 - 0.09: beside the goal, up to the end wall
  EXPECT_FLOAT_EQ(loc.position().y(), -0.82f);
  loc.reset(1.5f, 0.05f);
  loc.clamp_to_field(0.09f);
  EXPECT_FLOAT_EQ(loc.position().x(), 1.079f);  // in the goal mouth: up to the goal's back wall, 1.169 - 0.09
  loc.reset(-0.3f, 0.2f);
  loc.clamp_to_field(0.09f);
  EXPECT_FLOAT_EQ(loc.position().x(), -0.3f);
  EXPECT_FLOAT_EQ(loc.position().y(), 0.2f);
}

TEST(rcj_localize_test, jumps_are_rejected_until_the_gate_has_grown) {
  LocalizerConfig config;  // gate 0.15 m
  config.gate_growth_mps = 0.5f;
  AxisTracker t(config);
  t.reset(0.0f);
  AxisCandidates far;
  far.count = 3;
  far.value_m = {0.38f, 0.39f, 0.385f};
  EXPECT_FALSE(t.update(far, 0.1f));
  EXPECT_NEAR(t.gate(), 0.20f, 1e-6f);
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(t.update(far, 0.1f)) << i;  // gate 0.25, 0.30, 0.35, then 0.40
  EXPECT_FLOAT_EQ(t.value(), 0.0f);
  EXPECT_TRUE(t.update(far, 0.1f));  // all three within 0.40 of 0: accepted
  EXPECT_NEAR(t.value(), 0.385f, 1e-5f);
  EXPECT_NEAR(t.gate(), 0.15f, 1e-6f);  // back to its base after a fix
  AxisCandidates near;
  near.count = 2;
  near.value_m[0] = 0.45f;
  near.value_m[1] = 0.46f;
  EXPECT_TRUE(t.update(near, 0.01f));  // two agreeing candidates are enough when only two exist
  EXPECT_NEAR(t.value(), 0.455f, 1e-5f);
}

TEST(rcj_localize_test, a_lone_candidate_needs_the_estimate_as_its_second_voter) {
  LocalizerConfig config;  // vote tolerance 0.07, gate 0.15
  config.gate_growth_mps = 0.5f;
  AxisTracker t(config);
  t.reset(0.0f);
  AxisCandidates one;
  one.count = 1;
  one.value_m[0] = 0.10f;
  EXPECT_FALSE(t.update(one, 0.01f));  // 10 cm from the estimate: no agreement
  one.value_m[0] = 0.05f;
  EXPECT_TRUE(t.update(one, 0.01f));
  EXPECT_FLOAT_EQ(t.value(), 0.05f);
  // A disagreeing pair gives nothing either.
  AxisCandidates two;
  two.count = 2;
  two.value_m[0] = 0.06f;
  two.value_m[1] = 0.15f;
  EXPECT_FALSE(t.update(two, 0.01f));
  EXPECT_FLOAT_EQ(t.value(), 0.05f);
  // While nothing is accepted the lone candidate's tolerance grows with the gate, up to twice the vote
  // tolerance: 0.12 m away is accepted after the gate has grown by 0.05 m (0.1 s), 0.30 m never.
  AxisTracker u(config);
  u.reset(0.0f);
  one.value_m[0] = 0.12f;
  int ticks = 0;
  while (!u.update(one, 0.01f) && ticks < 200) ++ticks;
  EXPECT_GE(ticks, 9);
  EXPECT_LE(ticks, 11);
  EXPECT_FLOAT_EQ(u.value(), 0.12f);
  AxisTracker w(config);
  w.reset(0.0f);
  one.value_m[0] = 0.30f;
  for (int i = 0; i < 300; ++i) EXPECT_FALSE(w.update(one, 0.01f)) << i;
  // A robot held still (can_move false) keeps its gate.
  AxisTracker h(config);
  h.reset(0.0f);
  for (int i = 0; i < 100; ++i) h.update(one, 0.01f, false);
  EXPECT_FLOAT_EQ(h.gate(), 0.15f);
}

}  // namespace
}  // namespace kickscope::firmware::rcj
