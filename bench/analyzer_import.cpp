// `import` throughput on the full-match benchmark log (issue 4): read + decode + analyse + store in SQLite,
// next to `zcat` of the same .gz, and the peak memory of an import in a child process for two log lengths
// (bounded memory: the peak must not grow with the log).
//
// The logs are the synthetic full-match logs of bench/log_read.cpp, generated once into $KICKSCOPE_BENCH_DIR
// (default /tmp/kickscope-bench): 4 cameras at 60 Hz, 11 v 11, referee 60 Hz, tracker 150 Hz;
// KICKSCOPE_BENCH_MINUTES (default 30) sets the long one, the short one is a sixth of it.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/importers/synthetic_log.h"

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
/// into the open transaction, as cli/cmd_import.cpp does).
size_t import_log(const std::string& path, const std::string& db_path, const analysis::AnalysisConfig& config) {
  auto digest = analysis::sha256_file(path);
  auto reader = ssl_log::LogReader::open(path);
  auto db = analysis::MatchDatabase::open(db_path);
  if (!digest || !reader || !db) std::exit(2);
  auto writer = db->begin_match(analysis::MatchSource{path, *digest, "bench"});
  if (!writer) std::exit(3);
  ssl_log::MessageDecoder decoder;
  analysis::MatchAnalyzer analyzer(config);
  analyzer.set_tracked_sink([&](const analysis::TrackedSample& s) {
    if (!writer->add_tracked(s)) std::exit(3);
  });
  ssl_log::Record rec;
  VisionPacket vision;
  RefereeMessage referee;
  TrackedFrame tracked;
  while (reader->next(rec)) {
    if (rec.type == ssl_log::kVision2014 && decoder.decode_vision(rec.payload, false, vision).ok()) {
      if (vision.geometry) analyzer.add_geometry(*vision.geometry);
      if (vision.detection) analyzer.add_detection(*vision.detection);
    } else if (rec.type == ssl_log::kRefbox2013 && decoder.decode_referee(rec.payload, referee).ok()) {
      analyzer.add_referee(referee);
    } else if (rec.type == ssl_log::kTracker2020 && decoder.decode_tracker(rec.payload, tracked).ok()) {
      analyzer.add_tracked(tracked);
    }
  }
  const analysis::MatchResult result = analyzer.finish();
  if (!writer->finish(result)) std::exit(3);
  return result.kicks.size();
}

std::string g_long;

void BM_zcat(benchmark::State& state) {
  const std::string cmd = "zcat '" + g_long + "' >/dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("zcat failed");
  }
}

void run_import(benchmark::State& state, bool use_tracker) {
  analysis::AnalysisConfig config;
  config.field = ssl_2024::division_a();
  config.tracking.use_tracker_packets = use_tracker;
  const std::string db_path = bench_dir() + "/bench-import.db";
  size_t kicks = 0;
  for (auto _ : state) {
    kicks = import_log(g_long, db_path, config);
  }
  state.counters["kicks"] = static_cast<double>(kicks);
}

void BM_import_gzip(benchmark::State& state) {
  run_import(state, true);
}
void BM_import_gzip_raw_tracking(benchmark::State& state) {
  run_import(state, false);
}

BENCHMARK(BM_zcat)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_import_gzip)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);
BENCHMARK(BM_import_gzip_raw_tracking)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

/// Peak resident memory of one import in a fresh child process (this executable, re-run with
/// --child-import), from the child's rusage.
void report_peak_memory(const std::string& path) {
  const std::string db_path = bench_dir() + "/bench-peak.db";
  std::filesystem::remove(db_path);
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/proc/self/exe", "kickscope_bench_analyzer_import", "--child-import", path.c_str(), db_path.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  struct rusage ru {};
  const auto t0 = std::chrono::steady_clock::now();
  wait4(pid, &status, 0, &ru);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("import %s: exit %d, %.2f s, peak RSS %.1f MB\n", path.c_str(), WEXITSTATUS(status), s,
              static_cast<double>(ru.ru_maxrss) / 1024.0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--child-import") {
    analysis::AnalysisConfig config;
    config.field = ssl_2024::division_a();
    import_log(argv[2], argv[3], config);
    return 0;
  }
  const double long_s = minutes() * 60.0;
  const std::string short_log = gzip_log(long_s / 6.0);
  g_long = gzip_log(long_s);
  std::printf("log: %s (%.1f MB)\n", g_long.c_str(), static_cast<double>(std::filesystem::file_size(g_long)) / 1e6);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  report_peak_memory(short_log);
  report_peak_memory(g_long);
  return 0;
}
