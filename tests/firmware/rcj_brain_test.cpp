// Tests of the RoboCupJunior Brain: sane commands from a fixed sensor sequence, standing still when not playing,
// kicking, line escape, two brains talking, and determinism.
#include <array>
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "kickscope/core/control/omni.h"
#include "kickscope/firmware/rcj/brain.h"
#include "rcj_fixture.h"

namespace kickscope::firmware::rcj {
namespace {

using fixture::body_of;
using fixture::kRanges;

/// Sensors of a robot at (-0.40, 0.60) facing +x with the ball `ahead_m` in front of it, camera tilted -0.2 rad.
Sensors fixed_sensors(float ahead_m) {
  Sensors s;
  s.sonar_range_m = kRanges;
  s.compass_rad = 0.0f;
  s.camera_tilt_rad = -0.2f;
  const CameraModel cam;
  const float pz = 0.021f - cam.height_m;
  const float forward = ahead_m * std::cos(s.camera_tilt_rad) + pz * std::sin(s.camera_tilt_rad);
  const float up = -ahead_m * std::sin(s.camera_tilt_rad) + pz * std::cos(s.camera_tilt_rad);
  const float fy = 100.0f / std::tan(0.5f * cam.vfov_rad);
  s.ball_seen = true;
  s.ball_x_px = 160.0f;
  s.ball_y_px = 100.0f - fy * up / forward;
  s.ball_height_px = fy * 0.042f / std::sqrt(ahead_m * ahead_m + pz * pz);
  s.ball_width_px = s.ball_height_px;
  return s;
}

GameState playing() {
  GameState g;
  g.playing = true;
  g.attack_sign = 1;
  g.robot_address = 1;
  g.teammate_address = 2;
  return g;
}

TEST(rcj_brain_test, fixed_sensor_sequence_gives_a_sane_command) {
  Brain brain{BrainConfig{}};
  EXPECT_FALSE(brain.estimate().pos_valid);
  Actuators out;
  for (int i = 0; i < 20; ++i) out = brain.step(fixed_sensors(0.8f), playing(), 0.01f);
  const Estimate& e = brain.estimate();
  ASSERT_TRUE(e.pos_valid);  // found from the sonars alone, without reset()
  EXPECT_NEAR(e.x_m, -0.40f, 0.01f);
  EXPECT_NEAR(e.y_m, 0.60f, 0.01f);
  EXPECT_FLOAT_EQ(e.heading_rad, 0.0f);
  ASSERT_TRUE(e.ball_valid);
  EXPECT_NEAR(e.ball_x_m, 0.40f, 0.02f);
  EXPECT_NEAR(e.ball_y_m, 0.60f, 0.02f);
  EXPECT_EQ(e.role, Role::kAttacker);
  // The point behind the ball (towards the goal at +x, y = 0) is in sight: drive at it, slightly to the left.
  const control::BodyVelocity v = body_of(out.motor_duty);
  EXPECT_GT(v.vx_mps, 0.2f);
  const float dir = std::atan2(v.vy_mps, v.vx_mps);
  EXPECT_GT(dir, -0.1f);
  EXPECT_LT(dir, 0.5f);
  for (float d : out.motor_duty) EXPECT_LE(std::abs(d), 1.0f);
  EXPECT_FALSE(out.kick);
  EXPECT_FLOAT_EQ(out.dribbler_duty, 0.0f);
  EXPECT_GE(out.camera_tilt_cmd_rad, CameraModel{}.tilt_min_rad);
  EXPECT_LE(out.camera_tilt_cmd_rad, CameraModel{}.tilt_max_rad);
  EXPECT_EQ(out.radio_tx_len, kTeamMessageBytes);
  EXPECT_EQ(out.radio_tx[0], 0);
  EXPECT_EQ(out.radio_tx[1], 1);
  EXPECT_FALSE(brain.path().empty());
}

TEST(rcj_brain_test, stands_still_when_not_playing_but_keeps_its_estimate) {
  Brain brain{BrainConfig{}};
  GameState g = playing();
  g.playing = false;
  Actuators out;
  for (int i = 0; i < 5; ++i) out = brain.step(fixed_sensors(0.8f), g, 0.01f);
  for (float d : out.motor_duty) EXPECT_FLOAT_EQ(d, 0.0f);
  EXPECT_FALSE(out.kick);
  EXPECT_FLOAT_EQ(out.dribbler_duty, 0.0f);
  EXPECT_TRUE(brain.estimate().pos_valid);
  EXPECT_NEAR(brain.estimate().x_m, -0.40f, 1e-3f);
  EXPECT_TRUE(brain.estimate().ball_valid);
  EXPECT_EQ(out.radio_tx_len, kTeamMessageBytes);
}

TEST(rcj_brain_test, kicks_with_the_ball_in_the_mouth_and_the_goal_ahead) {
  Brain brain{BrainConfig{}};
  brain.reset(0.5f, 0.0f, 0.0f);
  Sensors s = fixed_sensors(0.1f);
  s.sonar_range_m = {};  // no echoes: the estimate stays at the reset pose
  s.ball_in_mouth = true;
  const Actuators out = brain.step(s, playing(), 0.01f);
  EXPECT_TRUE(out.kick);
  EXPECT_FLOAT_EQ(out.dribbler_duty, 1.0f);
  EXPECT_NEAR(brain.estimate().x_m, 0.5f, 1e-6f);
  GameState other_way = playing();
  other_way.attack_sign = -1;
  Brain b2{BrainConfig{}};
  b2.reset(0.5f, 0.0f, 0.0f);
  const Actuators out2 = b2.step(s, other_way, 0.01f);
  EXPECT_FALSE(out2.kick);  // facing the own goal
  EXPECT_FLOAT_EQ(out2.dribbler_duty, 1.0f);
}

TEST(rcj_brain_test, backs_off_a_line_under_its_front) {
  Brain brain{BrainConfig{}};
  Sensors s = fixed_sensors(0.8f);
  s.line = {true, false, false};
  const Actuators out = brain.step(s, playing(), 0.01f);
  const control::BodyVelocity v = body_of(out.motor_duty);
  EXPECT_LT(v.vx_mps, -0.2f);
  EXPECT_NEAR(v.vy_mps, 0.0f, 0.05f);
}

TEST(rcj_brain_test, with_a_position_only_the_outer_line_is_backed_off) {
  // A defender on its kick-off spot (0.85, 0) facing -x has the penalty-area line (x = 0.845) under its left and
  // right modules: no reason to back off (it backed into its own goal in a simulated match).
  Brain defender{BrainConfig{}};
  defender.reset(0.85f, 0.0f, 3.1415927f);
  Sensors s;
  s.compass_rad = 3.1415927f;
  s.line = {false, true, true};
  GameState g = playing();
  g.attack_sign = -1;
  Actuators out;
  for (int i = 0; i < 3; ++i) out = defender.step(s, g, 0.01f);
  const control::BodyVelocity v = body_of(out.motor_duty);
  EXPECT_GE(v.vx_mps, 0.0f);  // towards its guard point at x = 0.695, ahead of it (facing -x)
  // Near the side line (y = -0.79) the robot escapes into the field, whatever module saw it.
  Brain attacker{BrainConfig{}};
  attacker.reset(0.0f, -0.70f, 0.0f);
  Sensors t;
  t.line = {true, false, false};
  out = attacker.step(t, playing(), 0.01f);
  const control::BodyVelocity w = body_of(out.motor_duty);
  EXPECT_GT(w.vy_mps, 0.2f);  // +y, to the robot's left at heading 0
  EXPECT_NEAR(w.vx_mps, 0.0f, 0.05f);
}

TEST(rcj_brain_test, two_brains_share_the_ball_and_split_the_roles) {
  BrainConfig ca;
  ca.initial_role = Role::kAttacker;
  BrainConfig cb;
  cb.initial_role = Role::kAttacker;  // both start as attackers: the radio must settle it
  Brain a{ca};
  Brain b{cb};
  GameState ga = playing();
  GameState gb = playing();
  gb.robot_address = 2;
  gb.teammate_address = 1;
  b.reset(-0.9f, 0.0f, 0.0f);
  Actuators oa;
  Actuators ob;
  for (int i = 0; i < 10; ++i) {
    Sensors sa = fixed_sensors(0.8f);
    Sensors sb;  // sees no ball, no echoes
    sa.radio_rx = ob.radio_tx;
    sa.radio_rx_len = ob.radio_tx_len;
    sb.radio_rx = oa.radio_tx;
    sb.radio_rx_len = oa.radio_tx_len;
    oa = a.step(sa, ga, 0.01f);
    ob = b.step(sb, gb, 0.01f);
  }
  EXPECT_TRUE(a.teammate_heard());
  EXPECT_TRUE(b.teammate_heard());
  EXPECT_EQ(a.estimate().role, Role::kAttacker);
  EXPECT_EQ(b.estimate().role, Role::kDefender);
  ASSERT_TRUE(b.estimate().ball_valid);  // from the teammate's message
  EXPECT_NEAR(b.estimate().ball_x_m, a.estimate().ball_x_m, 0.011f);
  EXPECT_NEAR(b.estimate().ball_y_m, a.estimate().ball_y_m, 0.011f);
  // The teammate falls silent: after the timeout b attacks, and without a ball it turns to search.
  for (int i = 0; i < 60; ++i) ob = b.step(Sensors{}, gb, 0.01f);
  EXPECT_EQ(b.estimate().role, Role::kAttacker);
  EXPECT_FALSE(b.estimate().ball_valid);
  EXPECT_GT(body_of(ob.motor_duty).omega_radps, 0.5f);
}

TEST(rcj_brain_test, same_inputs_give_the_same_outputs) {
  auto run = [](std::array<float, 4 * 300>* duties, std::array<float, 3 * 300>* est) {
    Brain brain{BrainConfig{}};
    for (int i = 0; i < 300; ++i) {
      Sensors s = fixed_sensors(0.5f + 0.002f * static_cast<float>(i % 100));
      s.compass_rad = 0.01f * static_cast<float>(i % 7);
      s.ball_seen = (i % 11) != 0;
      s.line[1] = (i % 97) == 50;
      const Actuators out = brain.step(s, playing(), 0.01f);
      for (size_t k = 0; k < 4; ++k) (*duties)[static_cast<size_t>(i) * 4 + k] = out.motor_duty[k];
      (*est)[static_cast<size_t>(i) * 3] = brain.estimate().x_m;
      (*est)[static_cast<size_t>(i) * 3 + 1] = brain.estimate().y_m;
      (*est)[static_cast<size_t>(i) * 3 + 2] = brain.estimate().ball_x_m;
    }
  };
  auto d1 = std::make_unique<std::array<float, 1200>>();
  auto d2 = std::make_unique<std::array<float, 1200>>();
  auto e1 = std::make_unique<std::array<float, 900>>();
  auto e2 = std::make_unique<std::array<float, 900>>();
  run(d1.get(), e1.get());
  run(d2.get(), e2.get());
  EXPECT_EQ(*d1, *d2);
  EXPECT_EQ(*e1, *e2);
  float moved = 0.0f;
  for (float d : *d1) moved += std::abs(d);
  EXPECT_GT(moved, 10.0f);  // it did drive
}

}  // namespace
}  // namespace kickscope::firmware::rcj
