// Simulated seconds per wall-clock second of the whole `kickscope sim` command (process start to exit, log and
// truth written) for 600 s of play: Division B 6 v 6 to a plain log (target >= 1000x real time) and to .log.gz
// (>= 800x), Division A 11 v 11 to a plain log (>= 500x).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "run_kickscope.h"

namespace {

constexpr double kPlayS = 600.0;

/// Runs `kickscope sim --division D --players N --duration 600 --seed S --out <tmp>/bench<ext>`; the files of
/// the run before are removed outside the timing, so each run writes new files (a run over existing ones also
/// pays for the kernel's handling of the replaced file, a few tens of milliseconds for 185 MB).
void run(benchmark::State& state, const char* division, const char* players, const char* ext) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "kickscope_bench_sim";
  std::filesystem::create_directories(dir);
  const std::string out = (dir / (std::string("bench") + ext)).string();
  double cpu_s = 0.0;
  double wall_s = 0.0;
  double peak_mb = 0.0;
  int seed = 20;
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove(out);
    std::filesystem::remove(dir / "bench.truth.jsonl");
    state.ResumeTiming();
    const auto r = kickscope::bench::run_kickscope({"sim", "--division", division, "--players", players, "--duration",
                                                    "600", "--seed", std::to_string(seed++), "--out", out});
    if (r.exit_code != 0) {
      state.SkipWithError("kickscope sim failed");
      break;
    }
    cpu_s += r.cpu_seconds;
    wall_s += r.seconds;
    peak_mb = std::max(peak_mb, r.peak_mb);
  }
  // x_real_time: simulated play per wall second (kIsIterationInvariantRate with UseRealTime); cpu_per_wall: the
  // CPU time of all the command's threads over its wall time (above 1: the second core carries part of the work).
  state.counters["x_real_time"] = benchmark::Counter(kPlayS, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cpu_s"] = benchmark::Counter(cpu_s, benchmark::Counter::kAvgIterations);
  state.counters["cpu_per_wall"] = benchmark::Counter(wall_s > 0.0 ? cpu_s / wall_s : 0.0);
  state.counters["peak_MB"] = peak_mb;
  std::filesystem::remove_all(dir);
}

void div_b_6v6(benchmark::State& s) {
  run(s, "B", "6", ".log");
}
void div_b_6v6_gzip(benchmark::State& s) {
  run(s, "B", "6", ".log.gz");
}
void div_a_11v11(benchmark::State& s) {
  run(s, "A", "11", ".log");
}

}  // namespace

BENCHMARK(div_b_6v6)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(div_b_6v6_gzip)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(div_a_11v11)->Iterations(5)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
