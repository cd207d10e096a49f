// Particle filter cost per camera frame (vision/particle_filter.h): one predict + update on an all-round 72-ray
// scan, by particle count and field; a robot's localiser runs this at its camera rate (20 Hz in the simulator run).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "kickscope/vision/particle_filter.h"

namespace {

using kickscope::Vec2;
using namespace kickscope::vision;

PseudoScan scan_from(const WallMap& map, const Pose2& pose, double max_range_m) {
  PseudoScan scan;
  scan.max_range_m = max_range_m;
  for (int k = 0; k < 72; ++k) {
    const double b = -std::numbers::pi + 2.0 * std::numbers::pi * k / 72.0;
    scan.rays.push_back({b, cast_ray(map, pose.pos_m, pose.theta_rad + b, max_range_m)});
  }
  return scan;
}

void run(benchmark::State& state, const kickscope::FieldGeometry& field, double max_range_m) {
  const WallMap map = make_wall_map(field);
  ParticleFilterConfig config;
  config.num_particles = static_cast<int>(state.range(0));
  ParticleFilter pf(map, config);
  const Pose2 truth{Vec2(0.3, -0.2), 0.4};
  pf.init_around(truth, 0.2, 0.2);
  const PseudoScan scan = scan_from(map, truth, max_range_m);
  for (auto _ : state) {
    pf.predict({0.01, 0.0, 0.005});
    benchmark::DoNotOptimize(pf.update(scan));
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_UpdateRcj(benchmark::State& state) {
  run(state, kickscope::rcj_2024::soccer_field(), 3.0);
}
void BM_UpdateDivisionB(benchmark::State& state) {
  run(state, kickscope::ssl_2024::division_b(), 6.0);
}

BENCHMARK(BM_UpdateRcj)->Arg(100)->Arg(400)->Arg(2000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_UpdateDivisionB)->Arg(400)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
