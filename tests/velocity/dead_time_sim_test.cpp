// Dead time against the simulator: Division B matches (6 v 6, 300 s) with a command link delay L of 0, 20, 50 and
// 100 ms, imported, and the velocity tracking's dead times and latencies read back from the match database.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kickscope/analyzer/dead_time.h"
#include "kickscope/analyzer/match_db.h"
#include "kickscope/analyzer/velocity_db.h"
#include "kickscope/pipeline/import.h"
#include "kickscope/sim/match.h"
#include "support/sanitized.h"
#include "support/temp_dir.h"

namespace kickscope::analysis {
namespace {

struct Imported {
  VelocityTables tables;
  std::string truth;  ///< the truth file's text
};

Imported simulate_and_import(const kickscope::testing::TempDir& dir, double latency_s) {
  Imported out;
  const std::string log = dir.file("l" + std::to_string(std::lround(latency_s * 1e3)) + ".log");
  sim::SimConfig c;
  c.division = 'B';
  c.players_per_team = 6;
  c.seed = 3;
  c.duration_s = 300.0;
  c.link_latency_s = latency_s;
  c.out_path = log;
  auto run = sim::run_match(c);
  EXPECT_TRUE(run.ok()) << run.error().message;
  if (!run.ok()) return out;
  std::ifstream truth(run->truth_path);
  std::stringstream text;
  text << truth.rdbuf();
  out.truth = text.str();
  auto db = MatchDatabase::open(log + ".db");
  EXPECT_TRUE(db.ok()) << db.error().message;
  if (!db.ok()) return out;
  pipeline::ImportProgress progress;
  progress.problem = [](const std::string& m) { ADD_FAILURE() << m; };
  const std::vector<pipeline::ImportSource> sources{{log, std::nullopt}};
  auto logs = pipeline::import_logs(*db, sources, pipeline::ImportOptions{}, progress);
  EXPECT_TRUE(logs.ok()) << logs.error().message;
  auto tables = load_velocity(*db, std::nullopt, std::nullopt);
  EXPECT_TRUE(tables.ok()) << tables.error().message;
  if (tables.ok()) out.tables = std::move(*tables);
  return out;
}

/// The goals' figures of one match: robot-axes (forward, left) with a dead time and those within 10 ms of L, robots
/// whose vision delay (both axes that have one) lies within 5 ms of the simulated camera delay.
struct Figures {
  int axes = 0, with_value = 0, within = 0;
  int robots = 0, delay_within = 0;
};

Figures figures(const VelocityTables& t, double latency_s, double camera_delay_s) {
  Figures f;
  for (const VelocityRow& r : t.rows) {
    if (r.axis == Axis::kAngular) continue;
    const DeadTime& d = r.metrics.dead_time;
    if (r.reference == "command") {
      ++f.axes;
      if (std::isnan(d.dead_time_s)) continue;
      ++f.with_value;
      if (std::abs(d.dead_time_s - latency_s) <= 0.010) ++f.within;
    } else if (r.axis == Axis::kForward) {
      ++f.robots;
      if (!std::isnan(d.dead_time_s) && std::abs(d.dead_time_s - camera_delay_s) <= 0.005) ++f.delay_within;
    }
  }
  return f;
}
/// The link delays simulated: all four, or under the sanitizers (about seven times slower) the largest only, where
/// the memory checks are what is tested.
std::vector<double> latencies() {
  if (kickscope::testing::kSanitized) return {0.1};
  return {0.0, 0.02, 0.05, 0.1};
}

// What holds of every row: no latency or dead time at a bound of its search, a reason wherever a value is
// missing, an event count wherever there is one; and the truth file records the link it was simulated with.
TEST(dead_time_sim_test, no_value_at_a_search_bound_and_every_missing_value_has_a_reason) {
  kickscope::testing::TempDir dir;
  const VelocityOptions latency;
  const DeadTimeOptions dead;
  for (double latency_s : latencies()) {
    const Imported m = simulate_and_import(dir, latency_s);
    ASSERT_EQ(m.tables.rows.size(), 12u * 2u * 3u) << latency_s;
    if (latency_s > 0.0) {
      char expected[96];
      std::snprintf(expected, sizeof expected, "\"link_latency_s\":%g", latency_s);
      EXPECT_NE(m.truth.find(expected), std::string::npos) << expected;
      EXPECT_NE(m.truth.find("\"camera_delay_s\":-0.005"), std::string::npos);
    } else {
      EXPECT_EQ(m.truth.find("\"timing\""), std::string::npos);  // the default link: the truth file as before
    }
    for (const VelocityRow& r : m.tables.rows) {
      const AxisMetrics& a = r.metrics;
      const std::string what = r.team + " " + std::to_string(r.robot_id) + " " + r.reference + " " +
                               std::string(to_string(r.axis)) + " L " + std::to_string(latency_s);
      if (!std::isnan(a.latency_s)) {
        EXPECT_LT(std::abs(a.latency_s), latency.max_lag_s - 1e-9) << what;
      }
      if (a.latency_at_bound) {
        EXPECT_TRUE(std::isnan(a.latency_s)) << what;
      }
      const DeadTime& d = a.dead_time;
      if (std::isnan(d.dead_time_s)) {
        EXPECT_FALSE(d.reason.empty()) << what;
        EXPECT_EQ(d.events, 0) << what;
      } else {
        EXPECT_TRUE(d.reason.empty()) << what;
        EXPECT_GT(d.dead_time_s, dead.min_dead_time_s + dead.grid_dt_s) << what;
        EXPECT_LT(d.dead_time_s, dead.max_dead_time_s - dead.grid_dt_s) << what;
        EXPECT_GE(d.events, dead.min_events) << what;
      }
      EXPECT_FALSE(d.basis.empty()) << what;
    }
  }
}

// The goals for the dead time: a value for 80 % of the robot-axes (forward, left), within 10 ms of L for 90 %
// of them. The command rows compare the limiter-shaped command with the firmware's estimate (dead_time_basis).
TEST(dead_time_sim_test, dead_time_within_10_ms_of_the_link_delay) {
  kickscope::testing::TempDir dir;
  for (double latency_s : latencies()) {
    const Imported m = simulate_and_import(dir, latency_s);
    const Figures f = figures(m.tables, latency_s, -0.005);
    std::printf("L %3.0f ms: %d of %d robot-axes with a dead time, %d within 10 ms\n", latency_s * 1e3, f.with_value,
                f.axes, f.within);
    ASSERT_EQ(f.axes, 24) << latency_s;
    EXPECT_GE(f.with_value, (8 * f.axes + 9) / 10) << latency_s;
    EXPECT_GE(f.within, (9 * f.with_value + 9) / 10) << latency_s;
  }
}

// The goal for the vision delay: vision's positions behind the IMU integrated in the field frame
// (estimate_vision_delay) within 5 ms of the simulated camera delay for 90 % of the robots.
TEST(dead_time_sim_test, vision_delay_within_5_ms_of_the_camera_delay) {
  kickscope::testing::TempDir dir;
  for (double latency_s : latencies()) {
    const Imported m = simulate_and_import(dir, latency_s);
    const Figures f = figures(m.tables, latency_s, -0.005);
    std::vector<double> delays, spreads;
    for (const VelocityRow& r : m.tables.rows) {
      if (r.reference == "command" || r.axis != Axis::kForward) continue;
      const DeadTime& d = r.metrics.dead_time;
      if (std::isnan(d.dead_time_s)) continue;
      delays.push_back(d.dead_time_s * 1e3);
      spreads.push_back(d.spread_s * 1e3);
    }
    std::sort(delays.begin(), delays.end());
    std::sort(spreads.begin(), spreads.end());
    if (!delays.empty()) {
      std::printf(
          "L %3.0f ms: vision delay within 5 ms for %d of %d robots: %.1f .. %.1f ms, median %.1f ms, "
          "spread %.1f .. %.1f ms\n",
          latency_s * 1e3, f.delay_within, f.robots, delays.front(), delays.back(),
          0.5 * (delays[(delays.size() - 1) / 2] + delays[delays.size() / 2]), spreads.front(), spreads.back());
    }
    ASSERT_EQ(f.robots, 12) << latency_s;
    EXPECT_GE(f.delay_within, (9 * f.robots + 9) / 10) << latency_s;
  }
}

}  // namespace
}  // namespace kickscope::analysis
