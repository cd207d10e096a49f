// Whole-match tests: determinism, decodable output, a plausible football match, configuration errors.
#include "kickscope/sim/match.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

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
  c.duration_s = 30.0;
  c.half_time_break_s = 2.0;
  c.out_path = (dir / name).string();
  return c;
}

TEST(sim_match, same_seed_same_bytes_other_seed_differs) {
  const auto dir = scratch_dir();
  for (const char* ext : {".log", ".log.gz"}) {
    SimConfig a = short_config(dir, std::string("a") + ext, 11);
    SimConfig b = short_config(dir, std::string("b") + ext, 11);
    SimConfig c = short_config(dir, std::string("c") + ext, 12);
    a.tracker = b.tracker = c.tracker = true;
    ASSERT_TRUE(run_match(a).ok());
    ASSERT_TRUE(run_match(b).ok());
    ASSERT_TRUE(run_match(c).ok());
    const std::string la = read_all(a.out_path);
    ASSERT_GT(la.size(), 100000u);
    EXPECT_EQ(la, read_all(b.out_path)) << ext;
    EXPECT_NE(la, read_all(c.out_path)) << ext;
    const std::string ta = read_all(truth_path_for(a.out_path));
    ASSERT_FALSE(ta.empty());
    EXPECT_EQ(ta, read_all(truth_path_for(b.out_path))) << ext;
    EXPECT_NE(ta, read_all(truth_path_for(c.out_path))) << ext;
  }
}

/// Every record of a log as (receiver time, type, payload), read with the importers.
std::vector<std::tuple<int64_t, int32_t, std::string>> records_of(const std::string& path) {
  std::vector<std::tuple<int64_t, int32_t, std::string>> out;
  auto reader = ssl_log::LogReader::open(path);
  EXPECT_TRUE(reader.ok()) << (reader.ok() ? "" : reader.error().message);
  if (!reader.ok()) return out;
  ssl_log::Record rec;
  while (reader->next(rec)) {
    out.emplace_back(rec.receiver_ns, rec.type, std::string(rec.payload.begin(), rec.payload.end()));
  }
  EXPECT_EQ(reader->end(), ssl_log::ReadEnd::kEndOfFile);
  return out;
}

// Both outputs go through the record thread and a writer thread (compressing for .gz): they hold the same
// records, in receiver-time order.
TEST(sim_match, plain_and_gzip_logs_of_a_seed_hold_the_same_records_in_time_order) {
  const auto dir = scratch_dir();
  SimConfig plain = short_config(dir, "p.log", 5);
  SimConfig gz = short_config(dir, "p.log.gz", 5);
  plain.division = gz.division = 'A';
  plain.players_per_team = gz.players_per_team = 11;
  plain.tracker = gz.tracker = true;
  ASSERT_TRUE(run_match(plain).ok());
  ASSERT_TRUE(run_match(gz).ok());
  ASSERT_TRUE(ssl_log::is_gzip_file(gz.out_path));
  const auto a = records_of(plain.out_path);
  ASSERT_GT(a.size(), 10000u);
  EXPECT_TRUE(a == records_of(gz.out_path));
  for (size_t i = 1; i < a.size(); ++i) ASSERT_LE(std::get<0>(a[i - 1]), std::get<0>(a[i])) << "record " << i;
}

TEST(sim_match, truth_path_next_to_the_log) {
  EXPECT_EQ(truth_path_for("out/x.log"), "out/x.truth.jsonl");
  EXPECT_EQ(truth_path_for("out/x.log.gz"), "out/x.truth.jsonl");
}

/// Reads every record of `path` with the importers and counts records per type and camera ids.
struct Decoded {
  std::map<int32_t, int> per_type;
  std::set<uint32_t> cameras;
  int geometry = 0;
  int telemetry_samples = 0;
  int64_t last_ns = 0;
  bool monotonic = true;
  RefereeMessage last_referee;
  std::set<Command> commands;
};

Decoded decode_all(const std::string& path) {
  Decoded d;
  auto reader = ssl_log::LogReader::open(path);
  EXPECT_TRUE(reader.ok()) << (reader.ok() ? "" : reader.error().message);
  if (!reader.ok()) return d;
  ssl_log::MessageDecoder dec;
  ssl_log::Record rec;
  VisionPacket vp;
  TrackedFrame tf;
  std::vector<RobotTelemetry> tel;
  while (reader->next(rec)) {
    d.per_type[rec.type] += 1;
    d.monotonic = d.monotonic && rec.receiver_ns >= d.last_ns;
    d.last_ns = rec.receiver_ns;
    Status s = Ok{};
    switch (rec.type) {
      case ssl_log::kVision2014:
        s = dec.decode_vision(rec.payload, false, vp);
        if (s.ok() && vp.detection) d.cameras.insert(vp.detection->camera_id);
        if (s.ok() && vp.geometry) d.geometry += 1;
        break;
      case ssl_log::kRefbox2013:
        s = dec.decode_referee(rec.payload, d.last_referee);
        if (s.ok()) d.commands.insert(d.last_referee.command);
        break;
      case ssl_log::kTracker2020:
        s = dec.decode_tracker(rec.payload, tf);
        break;
      case ssl_log::kKickscopeTelemetry:
        s = dec.decode_telemetry(rec.payload, tel);
        d.telemetry_samples += static_cast<int>(tel.size());
        break;
      default:
        ADD_FAILURE() << "unexpected record type " << rec.type;
    }
    EXPECT_TRUE(s.ok()) << "offset " << rec.offset << ": " << (s.ok() ? "" : s.error().message);
  }
  EXPECT_EQ(reader->end(), ssl_log::ReadEnd::kEndOfFile);
  return d;
}

TEST(sim_match, every_record_decodes_division_b) {
  const auto dir = scratch_dir();
  SimConfig c = short_config(dir, "b.log.gz", 3);
  c.tracker = true;
  auto r = run_match(c);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const Decoded d = decode_all(c.out_path);
  EXPECT_TRUE(d.monotonic);
  EXPECT_EQ(d.cameras, (std::set<uint32_t>{0, 1}));
  const double span = r->simulated_s;
  // 60 Hz per camera, 20 Hz referee, 1 Hz geometry, 100 Hz telemetry of 12 robots, 60 Hz tracker.
  EXPECT_NEAR(d.per_type.at(ssl_log::kRefbox2013), 20 * span, 2);
  EXPECT_NEAR(d.geometry, span, 1.5);
  EXPECT_NEAR(d.per_type.at(ssl_log::kVision2014) - d.geometry, 2 * 60 * span, 3);
  EXPECT_NEAR(d.per_type.at(ssl_log::kTracker2020), 60 * span, 2);
  EXPECT_NEAR(d.telemetry_samples, 12 * 100 * span, 12 * 2);
  EXPECT_EQ(static_cast<uint64_t>(std::accumulate(d.per_type.begin(), d.per_type.end(), 0,
                                                  [](int s, const auto& kv) { return s + kv.second; })),
            r->records);
  EXPECT_EQ(d.last_referee.stage, Stage::kPostGame);
  EXPECT_EQ(d.last_referee.yellow.score, r->yellow_score);
  EXPECT_EQ(d.last_referee.blue.score, r->blue_score);
  EXPECT_TRUE(d.commands.count(Command::kPrepareKickoffBlue));
  EXPECT_TRUE(d.commands.count(Command::kNormalStart));
}

TEST(sim_match, division_a_has_four_cameras_and_eleven_robots) {
  const auto dir = scratch_dir();
  SimConfig c = short_config(dir, "a.log", 4);
  c.division = 'A';
  c.players_per_team = 11;
  c.duration_s = 10.0;
  auto r = run_match(c);
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto reader = ssl_log::LogReader::open(c.out_path);
  ASSERT_TRUE(reader.ok());
  ssl_log::MessageDecoder dec;
  ssl_log::Record rec;
  VisionPacket vp;
  std::set<uint32_t> cameras;
  std::set<std::pair<int, uint32_t>> robots;
  bool geometry_a = false;
  while (reader->next(rec)) {
    if (rec.type != ssl_log::kVision2014) continue;
    ASSERT_TRUE(dec.decode_vision(rec.payload, false, vp).ok());
    if (vp.geometry)
      geometry_a = geometry_a || (vp.geometry->field.length_m == 12.0 && vp.geometry->calibrations.size() == 4);
    if (!vp.detection) continue;
    cameras.insert(vp.detection->camera_id);
    for (const auto& rd : vp.detection->robots) robots.insert({static_cast<int>(rd.team), rd.id.value_or(99)});
  }
  EXPECT_EQ(cameras, (std::set<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(robots.size(), 22u);
  EXPECT_TRUE(geometry_a);
}

TEST(sim_match, ten_minute_division_b_match_looks_like_football) {
  const auto dir = scratch_dir();
  SimConfig c;  // the CLI defaults: Division B, 6 v 6, 600 s
  c.seed = 4;
  c.out_path = (dir / "match.log").string();
  auto r = run_match(c);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const TruthCounts& k = r->counts;
  EXPECT_GE(k.passes_completed, 5u);
  EXPECT_GE(k.steals, 5u);
  EXPECT_GE(k.interceptions, 3u);
  EXPECT_GE(k.shots, 5u);
  EXPECT_LE(k.shots, 20u);
  EXPECT_GE(k.ball_outs, 3u);
  EXPECT_EQ(k.goals, r->yellow_score + r->blue_score);
  EXPECT_GE(r->simulated_s, 600.0);
  // The truth file parses, is sorted by time, and agrees with the counts.
  std::istringstream lines(read_all(r->truth_path));
  std::string line;
  double last_t = 0.0;
  std::map<std::string, uint32_t> types;
  uint32_t goals_in_truth = 0, shots_in_truth = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    const double t = j.at("t").get<double>();
    EXPECT_GE(t, last_t);
    EXPECT_GE(t, kSimEpochUnixS);
    last_t = t;
    const std::string type = j.at("type");
    types[type] += 1;
    if (type == "goal") ++goals_in_truth;
    if (type == "shot") {
      ++shots_in_truth;
      const std::string outcome = j.at("outcome");
      EXPECT_TRUE(outcome == "goal" || outcome == "saved" || outcome == "blocked" || outcome == "missed" ||
                  outcome == "wide")
          << line;
      // A shot aimed past a post (beyond the margin) is wide unless it scored.
      if (j.value("aimed_wide", false)) {
        EXPECT_TRUE(outcome == "wide" || outcome == "goal") << line;
      }
    }
    if (type == "pass") {
      EXPECT_TRUE(j.contains("offside_line_x")) << line;
      EXPECT_TRUE(j.contains("receiver_offside")) << line;
    }
  }
  EXPECT_EQ(goals_in_truth, k.goals);
  EXPECT_EQ(shots_in_truth, k.shots);
  EXPECT_EQ(types["kick"], k.kicks);
  EXPECT_GT(types["referee_command"], 10u);
  EXPECT_GT(types["possession"], 10u);
  EXPECT_EQ(types["interception"], k.interceptions);
  EXPECT_GE(types["reception"], k.passes_completed);
}

struct BadCase {
  const char* name;
  void (*mutate)(SimConfig&);
  const char* message;
};

TEST(sim_match, bad_configuration_errors_exactly_and_writes_nothing) {
  const auto dir = scratch_dir();
  const BadCase cases[] = {
      {"division", [](SimConfig& c) { c.division = 'C'; }, "division: must be A or B, got 'C'"},
      {"players", [](SimConfig& c) { c.players_per_team = 12; }, "players: must be between 1 and 11, got 12"},
      {"no players", [](SimConfig& c) { c.players_per_team = 0; }, "players: must be between 1 and 11, got 0"},
      {"duration", [](SimConfig& c) { c.duration_s = -5; }, "duration: must be a positive number of seconds, got -5"},
      {"extension", [](SimConfig& c) { c.out_path = "x.txt"; }, "out: must end in .log or .log.gz, got 'x.txt'"},
      {"miss rate", [](SimConfig& c) { c.noise.miss_rate = 1.5; }, "miss-rate: must be in [0, 1), got 1.5"},
      {"noise", [](SimConfig& c) { c.noise.position_sigma_m = -0.001; }, "noise-mm: must not be negative"},
  };
  for (const BadCase& bc : cases) {
    SimConfig c = short_config(dir, "bad.log", 1);
    bc.mutate(c);
    EXPECT_EQ(validate(c).error().message, bc.message) << bc.name;
    auto r = run_match(c);
    ASSERT_FALSE(r.ok()) << bc.name;
    EXPECT_EQ(r.error().message, bc.message) << bc.name;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(sim_match, unwritable_output_errors_and_leaves_no_file) {
  const auto dir = scratch_dir();
  SimConfig c = short_config(dir, "missing/sub/x.log", 1);
  auto r = run_match(c);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find((dir / "missing/sub/x.log").string()), std::string::npos) << r.error().message;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(sim_match, demo_config_is_short_and_valid) {
  const SimConfig c = demo_config("out/demo.log");
  EXPECT_TRUE(validate(c).ok());
  EXPECT_EQ(c.division, 'B');
  // A few minutes: goals and shots in every figure, and `kickscope demo` well under 30 s on 2 cores.
  EXPECT_GE(c.duration_s, 180.0);
  EXPECT_LE(c.duration_s, 360.0);
}

}  // namespace
}  // namespace kickscope::sim
