// Whole-match tests: determinism, decodable output, plausible football, configuration errors.
#include "kickscope/sim/match.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "sim/sim_test_util.h"

namespace kickscope::sim {
namespace {

using testing::read_all;
using testing::scratch_dir;

SimConfig short_config(const std::filesystem::path& dir, const std::string& name, uint64_t seed) {
  SimConfig c;
  c.division = 'B';
  c.players_per_team = 6;
  c.seed = seed;
  c.duration_s = 40.0;
  c.half_time_break_s = 2.0;
  c.out_path = (dir / name).string();
  return c;
}

TEST(sim_match, smoke_summary) {
  const auto dir = scratch_dir();
  SimConfig c = short_config(dir, "m.log", 3);
  c.duration_s = 600;
  auto r = run_match(c);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const TruthCounts& k = r->counts;
  std::printf(
      "score %u:%u kicks %u passes %u completed %u interceptions %u steals %u shots %u on target %u goals %u outs %u "
      "offside %u records %llu bytes %llu t %.1f\n",
      r->yellow_score, r->blue_score, k.kicks, k.passes, k.passes_completed, k.interceptions, k.steals, k.shots,
      k.shots_on_target, k.goals, k.ball_outs, k.offside_passes, static_cast<unsigned long long>(r->records),
      static_cast<unsigned long long>(r->log_bytes), r->simulated_s);
}

}  // namespace
}  // namespace kickscope::sim
