// Simulated seconds per wall-clock second of whole matches with vision output and logging (target: >= 1000x
// real time for Division B 6 v 6 on one core).
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <string>

#include "kickscope/sim/match.h"

namespace {

void run(benchmark::State& state, char division, int players, const char* ext) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "kickscope_bench_sim";
  std::filesystem::create_directories(dir);
  kickscope::sim::SimConfig c;
  c.division = division;
  c.players_per_team = players;
  c.duration_s = static_cast<double>(state.range(0));
  c.half_time_break_s = 2.0;
  c.out_path = (dir / (std::string("bench") + ext)).string();
  double simulated = 0.0;
  uint64_t bytes = 0;
  double cpu_s = 0.0;
  for (auto _ : state) {
    c.seed += 1;
    const std::clock_t cpu0 = std::clock();
    auto r = kickscope::sim::run_match(c);
    cpu_s += static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
    if (!r.ok()) {
      state.SkipWithError(r.error().message.c_str());
      return;
    }
    simulated += r->simulated_s;
    bytes += r->log_bytes;
    // Deleting the previous run's files (the kernel drops their cached pages) is not part of simulating.
    state.PauseTiming();
    std::filesystem::remove(r->log_path);
    std::filesystem::remove(r->truth_path);
    state.ResumeTiming();
  }
  // Wall-clock rate (kIsRate with UseRealTime) and the rate per CPU second of this process, which is the
  // meaningful figure on a shared machine.
  state.counters["sim_s_per_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(cpu_s > 0.0 ? simulated / cpu_s : 0.0);
  state.counters["log_MB_per_sim_min"] = benchmark::Counter(60.0 * 1e-6 * static_cast<double>(bytes) / simulated);
  std::filesystem::remove_all(dir);
}

void div_b_6v6(benchmark::State& s) {
  run(s, 'B', 6, ".log");
}
void div_b_6v6_gzip(benchmark::State& s) {
  run(s, 'B', 6, ".log.gz");
}
void div_a_11v11(benchmark::State& s) {
  run(s, 'A', 11, ".log");
}

}  // namespace

BENCHMARK(div_b_6v6)->Arg(120)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(div_b_6v6_gzip)->Arg(120)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(div_a_11v11)->Arg(120)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
