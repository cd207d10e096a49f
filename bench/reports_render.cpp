// Report rendering speed: the whole report (8 figures and index.html) of one synthetic 20-minute Division A match
// with full-rate analyzer output (ball track at 10 Hz, 60 shots, 200 attack starts, offside samples at 10 Hz),
// and the two heaviest figures alone. Target: one match's report in under 3 s on the 2-core machine, so that
// `kickscope report` over a tournament's 30 matches finishes within a couple of minutes.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "kickscope/analyzer/match_db.h"
#include "kickscope/reports/export.h"
#include "kickscope/reports/report.h"

namespace {

using namespace kickscope;

constexpr double kMinutes = 20.0;

/// A deterministic synthetic match: the ball moves on a Lissajous path, events are spread over the field.
analysis::MatchResult synthetic_match() {
  analysis::MatchResult r;
  r.info.field_kind = FieldKind::kSslDivisionA;
  r.info.yellow_name = "Bench Yellow";
  r.info.blue_name = "Bench Blue";
  r.info.t_first_s = 0.0;
  r.info.t_last_s = kMinutes * 60.0;
  const FieldGeometry field = ssl_2024::division_a();
  for (int i = 0; i < static_cast<int>(kMinutes * 600); ++i) {
    analysis::TrackedSample b;
    b.t_s = 0.1 * i;
    b.pos_m = Vec2(5.5 * std::sin(0.013 * i), 4.0 * std::sin(0.021 * i));
    r.tracked.push_back(b);
    for (TeamColor t : {TeamColor::kBlue, TeamColor::kYellow}) {
      r.offside_samples.push_back({b.t_s, t, 2.0 + 1.5 * std::sin(0.003 * i + (t == TeamColor::kBlue ? 0.0 : 1.0))});
    }
  }
  for (int i = 0; i < 60; ++i) {
    analysis::Kick k;
    k.t_s = 20.0 * i + 1.0;
    const int dir = i % 2 ? 1 : -1;
    k.pos_m = Vec2(dir * (3.0 + 0.05 * i), -2.5 + 0.09 * i);
    k.team = dir > 0 ? TeamColor::kBlue : TeamColor::kYellow;
    k.attack_dir = dir;
    r.kicks.push_back(k);
    analysis::Shot s;
    s.kick = r.kicks.size() - 1;
    s.team = k.team;
    s.t_s = k.t_s;
    s.pos_m = k.pos_m;
    s.outcome = analysis::kShotOutcomes[static_cast<size_t>(i) % analysis::kShotOutcomes.size()];
    s.zone = analysis::zone_of(field, s.pos_m, dir);
    r.shots.push_back(s);
  }
  for (int i = 0; i < 200; ++i) {
    analysis::Possession p;
    p.team = i % 2 ? TeamColor::kBlue : TeamColor::kYellow;
    p.t_start_s = 6.0 * i;
    p.t_end_s = 6.0 * i + 5.0;
    r.possessions.push_back(p);
    analysis::AttackStart a;
    a.possession = static_cast<size_t>(i);
    a.team = p.team;
    a.t_s = p.t_start_s;
    a.pos_m = Vec2(5.0 * std::cos(0.7 * i), 3.5 * std::sin(1.3 * i));
    a.zone = analysis::zone_of(field, a.pos_m, p.team == TeamColor::kBlue ? 1 : -1);
    r.attack_starts.push_back(a);
  }
  return r;
}

std::string bench_dir() {
  const char* d = std::getenv("KICKSCOPE_BENCH_DIR");
  return (std::filesystem::path(d ? d : "/tmp/kickscope-bench") / "reports").string();
}

const std::string& bench_db() {
  static const std::string path = [] {
    const std::string dir = bench_dir();
    std::filesystem::create_directories(dir);
    const std::string p = dir + "/bench.db";
    std::filesystem::remove(p);
    auto db = analysis::MatchDatabase::open(p);
    if (!db || !db->store({"bench.log.gz", "bench", "bench"}, synthetic_match())) std::abort();
    return p;
  }();
  return path;
}

void BM_report_one_match(benchmark::State& state) {
  const std::string db = bench_db();
  for (auto _ : state) {
    auto files = reports::write_report({db, std::nullopt, bench_dir() + "/out"});
    if (!files) state.SkipWithError(files.error().message.c_str());
    benchmark::DoNotOptimize(files);
  }
  state.counters["images"] = 8;
}
BENCHMARK(BM_report_one_match)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_export_attack_starts_json(benchmark::State& state) {
  const std::string db = bench_db();
  for (auto _ : state) {
    auto text = reports::export_table(db, "attack_starts", reports::ExportFormat::kJson);
    benchmark::DoNotOptimize(text);
  }
}
BENCHMARK(BM_export_attack_starts_json)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
