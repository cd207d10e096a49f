// `kickscope import` speed on three log shapes, each of a plain .log and a .log.gz: wall time, MB/s of the plain
// log, `zcat` of the same .log.gz in the same run and the ratio, peak RSS and CPU time of the import (a child
// process: CPU above wall means both cores were busy).
//
// Shapes (synthetic logs, importers/synthetic_log.h, seed 1; generated once into $KICKSCOPE_BENCH_DIR, default
// /tmp/kickscope-bench; KICKSCOPE_BENCH_MINUTES of play, default 30; KICKSCOPE_BENCH_RUNS alternating runs,
// default 5, medians; KICKSCOPE_BENCH_SHAPES a subset such as "ab"):
//   a: Division B, 6 v 6, 2 cameras at 60 Hz, referee 60 Hz, no tracker;
//   b: Division A, 11 v 11, 4 cameras at 60 Hz whose areas overlap by 0.4 m (objects near the middle lines are
//      seen 2-4 times), tracker packets at 150 Hz with all robots and the ball, referee 60 Hz;
//   c: b plus kickscope telemetry of every robot at 100 Hz (velocity tracking in the import).
// Targets: plain >= 400 MB/s, .log.gz <= 0.6x zcat, peak RSS < 200 MB.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "kickscope/importers/synthetic_log.h"
#include "run_kickscope.h"

namespace {

using namespace kickscope;

std::string env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

struct Shape {
  char name;
  const char* what;
  ssl_log::SyntheticLogOptions options;
};

std::vector<Shape> shapes(double duration_s) {
  ssl_log::SyntheticLogOptions a;
  a.duration_s = duration_s;
  a.cameras = 2;
  a.robots_per_team = 6;
  a.tracker_hz = 0;
  a.referee_hz = 60;
  ssl_log::SyntheticLogOptions b = a;
  b.cameras = 4;
  b.robots_per_team = 11;
  b.tracker_hz = 150;
  ssl_log::SyntheticLogOptions c = b;
  c.telemetry_hz = 100;
  return {{'a', "Division B 6 v 6, 2 cameras, no tracker", a},
          {'b', "Division A 11 v 11, 4 overlapping cameras, tracker 150 Hz, referee 60 Hz", b},
          {'c', "b plus telemetry of 22 robots at 100 Hz", c}};
}

/// The shape's .log.gz and .log (the plain one is the .gz decompressed by zcat), made once.
std::pair<std::string, std::string> logs(const Shape& shape, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string base =
      dir + "/shape-" + shape.name + "-" + std::to_string(static_cast<int>(shape.options.duration_s)) + "s.log";
  const std::string gz = base + ".gz";
  if (!std::filesystem::exists(gz)) {
    std::fprintf(stderr, "generating %s ...\n", gz.c_str());
    ssl_log::SyntheticLogOptions o = shape.options;
    o.writer.gzip = true;
    if (auto r = ssl_log::write_synthetic_log(gz, o); !r) {
      std::fprintf(stderr, "%s\n", r.error().message.c_str());
      std::exit(1);
    }
  }
  if (!std::filesystem::exists(base)) {
    const std::string cmd = "zcat '" + gz + "' > '" + base + ".tmp' && mv '" + base + ".tmp' '" + base + "'";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "cannot write %s\n", base.c_str());
      std::exit(1);
    }
  }
  return {base, gz};
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

double max_of(const std::vector<double>& v) {
  return *std::max_element(v.begin(), v.end());
}

struct Runs {
  std::vector<double> wall, cpu, peak;
  void add(const bench::ChildRun& r) {
    wall.push_back(r.seconds);
    cpu.push_back(r.cpu_seconds);
    peak.push_back(r.peak_mb);
  }
};

bench::ChildRun import(const std::string& log, const std::string& db) {
  std::filesystem::remove(db);
  auto r = bench::run_kickscope({"import", log, "--db", db});
  if (r.exit_code != 0) {
    std::fprintf(stderr, "kickscope import %s failed (exit %d)\n", log.c_str(), r.exit_code);
    std::exit(1);
  }
  return r;
}

}  // namespace

int main() {
  const std::string dir = env_or("KICKSCOPE_BENCH_DIR", "/tmp/kickscope-bench");
  const double minutes = std::atof(env_or("KICKSCOPE_BENCH_MINUTES", "30").c_str());
  const int runs = std::max(1, std::atoi(env_or("KICKSCOPE_BENCH_RUNS", "5").c_str()));
  const std::string wanted = env_or("KICKSCOPE_BENCH_SHAPES", "abc");
  const std::string db = dir + "/bench-shapes.db";
  for (const Shape& shape : shapes(60.0 * minutes)) {
    if (wanted.find(shape.name) == std::string::npos) continue;
    const auto [plain, gz] = logs(shape, dir);
    Runs p, g;
    std::vector<double> zcat;
    for (int i = 0; i < runs; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      if (std::system(("zcat '" + gz + "' >/dev/null").c_str()) != 0) std::exit(1);
      zcat.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      g.add(import(gz, db));
      p.add(import(plain, db));
    }
    const double mb = static_cast<double>(std::filesystem::file_size(plain)) / 1e6;
    const double gz_mb = static_cast<double>(std::filesystem::file_size(gz)) / 1e6;
    std::printf("shape %c: %s; %.0f min, %.0f MB plain, %.0f MB gzip; medians of %d\n", shape.name, shape.what, minutes,
                mb, gz_mb, runs);
    std::printf("  plain: %.2f s, %.0f MB/s (target >= 400), CPU %.2f s (%.2f cores), peak RSS %.0f MB\n",
                median(p.wall), mb / median(p.wall), median(p.cpu), median(p.cpu) / median(p.wall), max_of(p.peak));
    std::printf(
        "  gzip:  %.2f s against zcat %.2f s: ratio %.2f (target <= 0.6), CPU %.2f s (%.2f cores), peak RSS %.0f "
        "MB\n",
        median(g.wall), median(zcat), median(g.wall) / median(zcat), median(g.cpu), median(g.cpu) / median(g.wall),
        max_of(g.peak));
    std::fflush(stdout);
  }
  return 0;
}
