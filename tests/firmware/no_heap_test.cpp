// Proves that the firmware allocates nothing: global operator new/delete are replaced by counting versions and
// a full control tick of the robot controller and of the team AI must not call them.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "kickscope/firmware/ball_follow.h"
#include "kickscope/firmware/rcj/brain.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/firmware/team_ai.h"

namespace {
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t al) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) {
  return counted_alloc(n);
}
void* operator new[](std::size_t n) {
  return counted_alloc(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new(std::size_t n, std::align_val_t al) {
  return counted_aligned_alloc(n, al);
}
void* operator new[](std::size_t n, std::align_val_t al) {
  return counted_aligned_alloc(n, al);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace kickscope::firmware {
namespace {

TEST(no_heap_test, counting_new_works) {
  const long before = g_allocations.load();
  auto* p = new int(3);
  EXPECT_EQ(g_allocations.load() - before, 1);
  delete p;
}

TEST(no_heap_test, controller_tick_allocates_nothing) {
  RobotController controller(ControllerConfig::match());
  RobotSensors s;
  s.battery_v = 16.0f;
  const long before = g_allocations.load();
  for (int k = 0; k < 2000; ++k) {
    s.t_s = 0.001f * static_cast<float>(k);
    s.link_ok = k < 1500;
    const ActuatorOutputs out = controller.tick({1.0f, 0.5f, 2.0f, 3.0f, false, 1000.0f}, s, 0.001f);
    s.wheel_speed_radps = out.wheel_speed_radps;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(no_heap_test, team_ai_tick_allocates_nothing) {
  TeamAi ai(TeamAiConfig{});
  WorldView w;
  w.num_own = kMaxTeamRobots;
  w.num_opponents = kMaxTeamRobots;
  for (int i = 0; i < kMaxTeamRobots; ++i) {
    w.own[i].id = i;
    w.own[i].pos_m = {-0.4f * static_cast<float>(i), 0.3f * static_cast<float>(i % 5) - 0.6f};
    w.opponents[i].id = i;
    w.opponents[i].pos_m = {0.4f * static_cast<float>(i), 0.35f * static_cast<float>(i % 4) - 0.5f};
  }
  w.ball_vel_mps = {0.8f, 0.2f};
  const GameSituation all[] = {GameSituation::kHalt,
                               GameSituation::kStop,
                               GameSituation::kOurKickoff,
                               GameSituation::kTheirKickoff,
                               GameSituation::kOurFreeKick,
                               GameSituation::kTheirFreeKick,
                               GameSituation::kOurBallPlacement,
                               GameSituation::kTheirBallPlacement,
                               GameSituation::kRunning,
                               GameSituation::kOurPenalty,
                               GameSituation::kTheirPenalty};
  const long before = g_allocations.load();
  float t = 0.0f;
  for (GameSituation sit : all) {
    w.situation = sit;
    for (bool start : {false, true}) {
      w.normal_start = start;
      for (int k = 0; k < 30; ++k) {
        w.t_s = t;
        t += 1.0f / 60.0f;
        w.ball_pos_m = {0.05f * static_cast<float>(k) - 0.7f, 0.02f * static_cast<float>(k)};
        const TeamCommands& out = ai.tick(w);
        EXPECT_EQ(out.count, kMaxTeamRobots);
      }
    }
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

TEST(no_heap_test, ball_follow_allocates_nothing) {
  BallPrediction ball;
  ball.vel_mps = {1.0f, 0.0f};
  ball.turn_radps = 1.0f;
  const long before = g_allocations.load();
  BallFollowState state;
  start_ball_follow(state, BallFollowConfig{}, 0.0f, {0.0f, 1.0f}, ball);
  control::Vec2f robot(0.0f, 1.0f);
  for (int k = 0; k <= 200; ++k) {
    const float t = 0.005f * static_cast<float>(k);
    const FollowInput which = k % 2 == 0 ? FollowInput::kOptimal : FollowInput::kConsensus;
    robot +=
        0.005f * ball_follow_command(state, which, t, robot, predicted_ball_pos(ball, t), predicted_ball_vel(ball, t));
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_LT((robot - predicted_ball_pos(ball, 1.0f)).norm(), 0.05f);
}

TEST(no_heap_test, rcj_brain_step_allocates_nothing) {
  // A robot at about (-0.40, 0.60) facing +x (the sonar ranges of rcj_localize_test), the ball seen ahead, a
  // teammate's message arriving every tick: localisation, map, path, avoidance, radio and drive all run.
  rcj::Brain brain{rcj::BrainConfig{}};
  rcj::Sensors s;
  s.sonar_range_m = {1.535f, 0.4435f, 0.26053f, 0.23f, 0.26053f, 0.4435f,
                     0.735f, 0.678f,  1.27f,    1.43f, 1.5594f,  1.62307f};
  s.ball_seen = true;
  s.ball_x_px = 150.0f;
  s.ball_y_px = 140.0f;
  s.ball_width_px = 12.0f;
  s.ball_height_px = 12.0f;
  s.camera_tilt_rad = -0.2f;
  rcj::GameState game;
  game.playing = true;
  const long before = g_allocations.load();
  rcj::Actuators out;
  for (int k = 0; k < 500; ++k) {
    s.t_s = 0.01f * static_cast<float>(k);
    s.compass_rad = 0.002f * static_cast<float>(k % 7);
    s.sonar_range_m[3] = k % 50 < 25 ? 0.23f : 0.12f;  // something comes close on the left now and then
    s.radio_rx = out.radio_tx;                         // the teammate's frame has the same layout
    s.radio_rx[1] = 2;
    s.radio_rx_len = out.radio_tx_len;
    s.ball_in_mouth = k > 400;
    out = brain.step(s, game, 0.01f);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_TRUE(brain.estimate().pos_valid);
}

}  // namespace
}  // namespace kickscope::firmware
