// `kickscope import` throughput on the full-match benchmark log: read + decode + analyse + store,
// next to `zcat` of the same .gz, and the peak memory of an import in a child process for two log lengths
// (bounded memory: the peak must not grow with the log); and the import of a simulated match with telemetry.
//
// The logs are the synthetic full-match logs of bench/log_read.cpp, generated once into $KICKSCOPE_BENCH_DIR
// (default /tmp/kickscope-bench): 4 cameras at 60 Hz, 11 v 11, referee 60 Hz, tracker 150 Hz;
// KICKSCOPE_BENCH_MINUTES (default 30) sets the long one, the short one is a sixth of it.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "kickscope/importers/synthetic_log.h"
#include "run_kickscope.h"

namespace {

using namespace kickscope;

std::string bench_dir() {
  const char* d = std::getenv("KICKSCOPE_BENCH_DIR");
  return d != nullptr ? d : "/tmp/kickscope-bench";
}

double minutes() {
  const char* m = std::getenv("KICKSCOPE_BENCH_MINUTES");
  return m != nullptr ? std::atof(m) : 30.0;
}

/// The same log as bench/log_read.cpp for a given length (shared file names, generated if missing).
std::string gzip_log(double duration_s) {
  std::filesystem::create_directories(bench_dir());
  const std::string path = bench_dir() + "/match-" + std::to_string(static_cast<int>(duration_s)) + "s.log.gz";
  if (std::filesystem::exists(path)) return path;
  ssl_log::SyntheticLogOptions o;
  o.duration_s = duration_s;
  o.cameras = 4;
  o.robots_per_team = 11;
  o.tracker_hz = 150;
  o.referee_hz = 60;
  o.writer.gzip = true;
  std::fprintf(stderr, "generating %s ...\n", path.c_str());
  auto r = ssl_log::write_synthetic_log(path, o);
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().message.c_str());
    std::exit(1);
  }
  return path;
}

/// What `kickscope import` does for one log: hash, read, decode, analyse, store (tracked samples streamed
/// into the open transaction, as pipeline/src/import.cpp does).
std::string g_long;  // the full-length log

void BM_zcat(benchmark::State& state) {
  const std::string cmd = "zcat '" + g_long + "' >/dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("zcat failed");
  }
}

// Runs the real `kickscope import` (so the benchmark measures the product, not a copy of its pipeline);
// `config` is an analysis config file or empty.
kickscope::bench::ChildRun import_with_kickscope(const std::string& path, const std::string& db_path,
                                                 const std::string& config) {
  std::filesystem::remove(db_path);
  std::vector<std::string> args = {"import", path, "--db", db_path};
  if (!config.empty()) args.insert(args.end(), {"--config", config});
  return kickscope::bench::run_kickscope(args);
}

void run_import(benchmark::State& state, const std::string& config) {
  const std::string db_path = bench_dir() + "/bench-import.db";
  double peak = 0.0;
  for (auto _ : state) {
    const auto r = import_with_kickscope(g_long, db_path, config);
    if (r.exit_code != 0) state.SkipWithError("kickscope import failed");
    peak = std::max(peak, r.peak_mb);
  }
  state.counters["peak_MB"] = peak;
}

void BM_import_gzip(benchmark::State& state) {
  run_import(state, "");
}
// The same with tracker packets ignored: tracking from the raw detections of the four cameras.
void BM_import_gzip_raw_tracking(benchmark::State& state) {
  const std::string config = bench_dir() + "/raw-tracking.json";
  std::ofstream(config) << R"({"tracking": {"use_tracker_packets": false}})"
                        << "\n";
  run_import(state, config);
}

BENCHMARK(BM_zcat)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_import_gzip)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_import_gzip_raw_tracking)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

/// The plain .log of the same match (the gzip one decompressed by our reader), made once next to it.
std::string plain_log(const std::string& gz) {
  const std::string path = gz.substr(0, gz.size() - 3);
  if (std::filesystem::exists(path)) return path;
  std::fprintf(stderr, "writing %s ...\n", path.c_str());
  const std::string cmd = "zcat '" + gz + "' > '" + path + ".tmp' && mv '" + path + ".tmp' '" + path + "'";
  if (std::system(cmd.c_str()) != 0) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::exit(1);
  }
  return path;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

/// The import speed figures in one run: median wall time of `zcat` and of `kickscope import` on the same .gz (their
/// ratio; target <= 0.6), and of `kickscope import` on the plain .log (MB/s; target >= 400).
void report_ratios(int runs) {
  const std::string plain = plain_log(g_long);
  const std::string db = bench_dir() + "/bench-ratio.db";
  std::vector<double> zcat, gz, raw, raw_cpu;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(("zcat '" + g_long + "' >/dev/null").c_str()) != 0) std::exit(1);
    zcat.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const auto a = import_with_kickscope(g_long, db, "");
    const auto b = import_with_kickscope(plain, db, "");
    if (a.exit_code != 0 || b.exit_code != 0) std::exit(1);
    gz.push_back(a.seconds);
    raw.push_back(b.seconds);
    raw_cpu.push_back(b.cpu_seconds);
  }
  const double mb = static_cast<double>(std::filesystem::file_size(plain)) / 1e6;
  std::printf("zcat %.2f s, import .log.gz %.2f s: ratio %.2f (target <= 0.6); median of %d\n", median(zcat),
              median(gz), median(gz) / median(zcat), runs);
  // The CPU time shows what a shared host did to a run: there the same work's CPU time varies from run to run.
  std::printf(
      "import .log (%.0f MB) %.2f s: %.0f MB/s (target >= 400; best %.0f MB/s); median of %d; CPU %.2f s "
      "(%.2f-%.2f)\n",
      mb, median(raw), mb / median(raw), mb / *std::min_element(raw.begin(), raw.end()), runs, median(raw_cpu),
      *std::min_element(raw_cpu.begin(), raw_cpu.end()), *std::max_element(raw_cpu.begin(), raw_cpu.end()));
}

/// Peak resident memory of one import (of the real command) for a log length.
void report_peak_memory(const std::string& path) {
  const auto r = import_with_kickscope(path, bench_dir() + "/bench-peak.db", "");
  std::printf("import %s: exit %d, %.2f s, peak RSS %.1f MB\n", path.c_str(), r.exit_code, r.seconds, r.peak_mb);
}

/// A log as kickscope's own simulator writes it (what a team records of its own robots): Division A, 11 v 11,
/// tracker packets, and 100 Hz telemetry of every robot, which adds velocity tracking (two cross-correlations
/// per robot and axis over the whole match) to the import. Simulated once into the bench directory;
/// KICKSCOPE_BENCH_TELEMETRY_MINUTES (default 10) of play.
void report_telemetry_match(int runs) {
  const char* m = std::getenv("KICKSCOPE_BENCH_TELEMETRY_MINUTES");
  const int seconds = static_cast<int>(60.0 * (m != nullptr ? std::atof(m) : 10.0));
  const std::string log = bench_dir() + "/sim-telemetry-" + std::to_string(seconds) + "s.log.gz";
  if (!std::filesystem::exists(log)) {
    std::fprintf(stderr, "simulating %s ...\n", log.c_str());
    const auto r = kickscope::bench::run_kickscope({"sim", "--division", "A", "--players", "11", "--tracker",
                                                    "--duration", std::to_string(seconds), "--out", log});
    if (r.exit_code != 0) {
      std::fprintf(stderr, "kickscope sim failed (exit %d)\n", r.exit_code);
      std::exit(1);
    }
  }
  std::vector<double> zcat, import, cpu, peak;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    if (std::system(("zcat '" + log + "' >/dev/null").c_str()) != 0) std::exit(1);
    zcat.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    const auto r = import_with_kickscope(log, bench_dir() + "/bench-telemetry.db", "");
    if (r.exit_code != 0) std::exit(1);
    import.push_back(r.seconds);
    cpu.push_back(r.cpu_seconds);
    peak.push_back(r.peak_mb);
  }
  std::printf(
      "simulated match with telemetry (%d s of play, %.0f MB gzip): zcat %.2f s, import %.2f s (CPU %.2f s): ratio "
      "%.2f; peak RSS %.0f MB; median of %d\n",
      seconds, static_cast<double>(std::filesystem::file_size(log)) / 1e6, median(zcat), median(import), median(cpu),
      median(import) / median(zcat), *std::max_element(peak.begin(), peak.end()), runs);
}

}  // namespace

int main(int argc, char** argv) {
  const double long_s = minutes() * 60.0;
  const std::string short_log = gzip_log(long_s / 6.0);
  g_long = gzip_log(long_s);
  std::printf("log: %s (%.1f MB)\n", g_long.c_str(), static_cast<double>(std::filesystem::file_size(g_long)) / 1e6);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  report_ratios(5);
  report_peak_memory(short_log);
  report_peak_memory(g_long);
  report_telemetry_match(3);
  return 0;
}
