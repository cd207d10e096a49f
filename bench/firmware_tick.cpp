// Benchmarks of one firmware control tick (robot controller at 1 kHz) and one team AI frame (11 v 11).
#include <benchmark/benchmark.h>

#include "kickscope/firmware/robot_controller.h"
#include "kickscope/firmware/team_ai.h"

namespace {

using kickscope::firmware::ActuatorOutputs;
using kickscope::firmware::ControllerConfig;
using kickscope::firmware::kMaxTeamRobots;
using kickscope::firmware::RobotController;
using kickscope::firmware::RobotSensors;
using kickscope::firmware::TeamAi;
using kickscope::firmware::TeamAiConfig;
using kickscope::firmware::WorldView;

void controller_tick(benchmark::State& state) {
  RobotController controller(ControllerConfig::match());
  RobotSensors s;
  s.battery_v = 16.0f;
  int k = 0;
  for (auto _ : state) {
    s.t_s = 0.001f * static_cast<float>(k++ % 100000);
    const ActuatorOutputs out = controller.tick({1.0f, 0.5f, 2.0f, 0.0f, false, 0.0f}, s, 0.001f);
    s.wheel_speed_radps = out.wheel_speed_radps;
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(controller_tick);

void team_ai_frame_11v11(benchmark::State& state) {
  TeamAi ai(TeamAiConfig{});
  WorldView w;
  w.situation = kickscope::firmware::GameSituation::kRunning;
  w.num_own = kMaxTeamRobots;
  w.num_opponents = kMaxTeamRobots;
  w.field_half_length_m = 6.0f;
  w.field_half_width_m = 4.5f;
  w.goal_width_m = 1.8f;
  w.defense_depth_m = 1.8f;
  w.defense_width_m = 3.6f;
  for (int i = 0; i < kMaxTeamRobots; ++i) {
    w.own[i].id = i;
    w.own[i].pos_m = {-0.5f * static_cast<float>(i), 0.7f * static_cast<float>(i % 6) - 1.8f};
    w.opponents[i].id = i;
    w.opponents[i].pos_m = {0.5f * static_cast<float>(i), 0.6f * static_cast<float>(i % 5) - 1.2f};
  }
  w.ball_pos_m = {0.3f, 0.2f};
  w.ball_vel_mps = {1.0f, -0.5f};
  int k = 0;
  for (auto _ : state) {
    w.t_s = static_cast<float>(k++) / 60.0f;
    benchmark::DoNotOptimize(ai.tick(w));
  }
}
BENCHMARK(team_ai_frame_11v11);

}  // namespace

BENCHMARK_MAIN();
