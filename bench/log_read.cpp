// Log reading throughput on a realistic full-match log: container only, container + protobuf decode of
// every vision and referee record (plain and gzip), next to `zcat` on the same file, and peak memory of
// `kickscope info` (a full decode) measured on a child process.
//
// The log is generated once into $KICKSCOPE_BENCH_DIR (default /tmp/kickscope-bench): 30 minutes, 4 cameras at
// 60 Hz, 11 v 11 robots, referee at 60 Hz, tracker at 150 Hz. Set KICKSCOPE_BENCH_MINUTES to change the length.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/importers/synthetic_log.h"
#include "run_kickscope.h"

namespace {

using namespace kickscope;
using namespace kickscope::ssl_log;

std::string g_plain;
std::string g_gzip;

std::string bench_dir() {
  const char* d = std::getenv("KICKSCOPE_BENCH_DIR");
  return d != nullptr ? d : "/tmp/kickscope-bench";
}

double minutes() {
  const char* m = std::getenv("KICKSCOPE_BENCH_MINUTES");
  return m != nullptr ? std::atof(m) : 30.0;
}

void prepare() {
  std::filesystem::create_directories(bench_dir());
  const std::string stem = bench_dir() + "/match-" + std::to_string(static_cast<int>(minutes() * 60)) + "s";
  g_plain = stem + ".log";
  g_gzip = stem + ".log.gz";
  SyntheticLogOptions o;
  o.duration_s = minutes() * 60.0;
  o.cameras = 4;
  o.robots_per_team = 11;
  o.tracker_hz = 150;
  o.referee_hz = 60;
  for (const bool gz : {false, true}) {
    const std::string& path = gz ? g_gzip : g_plain;
    if (std::filesystem::exists(path)) continue;
    o.writer.gzip = gz;
    std::fprintf(stderr, "generating %s ...\n", path.c_str());
    auto r = write_synthetic_log(path, o);
    if (!r) {
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      std::exit(1);
    }
  }
}

void BM_container_plain(benchmark::State& state) {
  uint64_t bytes = 0, records = 0;
  for (auto _ : state) {
    auto r = LogReader::open(g_plain);
    Record rec;
    while (r->next(rec)) {
      ++records;
      benchmark::DoNotOptimize(rec.payload.data());
    }
    bytes += r->offset();
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["records/s"] = benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}

void decode_all(benchmark::State& state, const std::string& path, Inflater inflater = Inflater::kIsal) {
  uint64_t bytes = 0, records = 0;
  MessageDecoder dec;
  VisionPacket v;
  RefereeMessage ref;
  for (auto _ : state) {
    ReaderOptions options;
    options.inflater = inflater;
    auto r = LogReader::open(path, options);
    Record rec;
    while (r->next(rec)) {
      ++records;
      if (rec.type == kVision2014 || rec.type == kVision2010) {
        if (!dec.decode_vision(rec.payload, rec.type == kVision2010, v)) state.SkipWithError("bad vision record");
      } else if (rec.type == kRefbox2013) {
        if (!dec.decode_referee(rec.payload, ref)) state.SkipWithError("bad referee record");
      }
    }
    bytes += r->offset();
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["records/s"] = benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}

void BM_decode_plain(benchmark::State& state) {
  decode_all(state, g_plain);
}
void BM_decode_gzip(benchmark::State& state) {
  decode_all(state, g_gzip);
}
void BM_decode_gzip_zlib(benchmark::State& state) {
  decode_all(state, g_gzip, Inflater::kZlib);
}

// zcat on the same file, for comparison; bytes are the uncompressed log bytes so MB/s compare directly.
void BM_zcat(benchmark::State& state) {
  const auto size = std::filesystem::file_size(g_plain);
  const std::string cmd = "zcat '" + g_gzip + "' >/dev/null";
  for (auto _ : state) {
    if (std::system(cmd.c_str()) != 0) state.SkipWithError("zcat failed");
  }
  state.SetBytesProcessed(static_cast<int64_t>(size * state.iterations()));
}

BENCHMARK(BM_container_plain)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_decode_plain)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_decode_gzip)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_decode_gzip_zlib)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);
BENCHMARK(BM_zcat)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2);

// Peak resident memory of `kickscope info FILE` (a full decode), from the child's rusage.
void report_peak_memory(const std::string& path) {
  const auto r = kickscope::bench::run_kickscope({"info", path});
  std::printf("kickscope info %s: exit %d, %.2f s, peak RSS %.1f MB\n", path.c_str(), r.exit_code, r.seconds,
              r.peak_mb);
}

}  // namespace

int main(int argc, char** argv) {
  prepare();
  std::printf("log: %s (%.1f MB), %s (%.1f MB)\n", g_plain.c_str(),
              static_cast<double>(std::filesystem::file_size(g_plain)) / 1e6, g_gzip.c_str(),
              static_cast<double>(std::filesystem::file_size(g_gzip)) / 1e6);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  report_peak_memory(g_plain);
  report_peak_memory(g_gzip);
  return 0;
}
