// Kick detection on the real RobôCIn vs TIGERs windows (each cut around one automatically detected kick).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/importers/csv_tracking.h"

namespace kickscope::analysis {
namespace {

namespace fs = std::filesystem;

TEST(real_data_test, kicks_found_in_the_robocin_windows) {
  const fs::path dir = fs::path(KICKSCOPE_SHARED_DIR) / "data" / "real" / "robocin-div-a" / "robocin-vs-tigers";
  if (!fs::exists(dir)) GTEST_SKIP() << "real data not available: " << dir;
  int windows = 0, with_kick = 0;
  std::vector<double> speeds;
  for (int n = 0; n < 1000; ++n) {
    const fs::path ball = dir / ("kickEvent" + std::to_string(n) + "_raw_ball.csv");
    if (!fs::exists(ball)) continue;
    const fs::path robots = dir / ("kickEvent" + std::to_string(n) + "_raw_robots.csv");
    auto frames = csv::read_tracking_csv(ball.string(), fs::exists(robots) ? robots.string() : "");
    ASSERT_TRUE(frames.ok()) << frames.error().message;
    AnalysisConfig cfg;
    cfg.field = ssl_2024::division_a();
    MatchAnalyzer a(cfg);
    for (const auto& f : *frames) a.add_detection(f);
    const MatchResult r = a.finish();
    ++windows;
    if (!r.kicks.empty()) {
      ++with_kick;
      const auto fastest = std::max_element(r.kicks.begin(), r.kicks.end(),
                                            [](const Kick& x, const Kick& y) { return x.speed_mps < y.speed_mps; });
      speeds.push_back(fastest->speed_mps);
    }
  }
  ASSERT_GT(windows, 100);
  std::sort(speeds.begin(), speeds.end());
  const auto pct = [&](double q) {
    return speeds.empty() ? 0.0 : speeds[static_cast<size_t>(q * static_cast<double>(speeds.size() - 1))];
  };
  std::printf(
      "real windows: %d, with a kick: %d (%.1f %%); fastest kick per window: min %.2f, median %.2f, "
      "p90 %.2f, max %.2f m/s\n",
      windows, with_kick, 100.0 * with_kick / windows, pct(0.0), pct(0.5), pct(0.9), pct(1.0));
  // The windows without a kick hold dribbled ball placements or a ball already rolling when the window starts:
  // no velocity change of kick_min_dv_mps within fit_window_s (docs/analysis.md).
  EXPECT_GE(with_kick, windows * 8 / 10);
}

}  // namespace
}  // namespace kickscope::analysis
