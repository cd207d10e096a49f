// The RoboCupJunior match end to end: determinism, the truth file, the log into the database and the report,
// the localisation command and its errors, and the telemetry's pose estimate on the wire.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/sim/rcj_localization.h"
#include "kickscope/sim/rcj_match.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope::sim {
namespace {

using kickscope::testing::read_bytes;
using kickscope::testing::run_kickscope;
using kickscope::testing::TempDir;
using Json = nlohmann::json;

std::vector<Json> read_jsonl(const std::string& path) {
  std::ifstream in(path);
  std::vector<Json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(Json::parse(line));
  return out;
}

RcjSimConfig short_config(const std::string& out, uint64_t seed, double duration_s) {
  RcjSimConfig c;
  c.out_path = out;
  c.seed = seed;
  c.duration_s = duration_s;
  c.half_time_break_s = 1.0;
  return c;
}

TEST(RcjMatch, Validation) {
  RcjSimConfig c;
  EXPECT_EQ(validate(c).error().message, "out: an output file is required");
  c.out_path = "x.txt";
  EXPECT_EQ(validate(c).error().message, "out: must end in .log or .log.gz, got 'x.txt'");
  c.out_path = "x.log";
  c.robots_per_team = 3;
  EXPECT_EQ(validate(c).error().message, "robots: must be 1 or 2, got 3");
  c.robots_per_team = 2;
  c.duration_s = -1;
  EXPECT_EQ(validate(c).error().message, "duration: must be a positive number of seconds, got -1");
  c.duration_s = 10;
  c.radio_byte_loss = 2;
  EXPECT_EQ(validate(c).error().message, "radio-loss: must be in [0, 1], got 2");
}

TEST(RcjMatch, SameSeedSameBytes) {
  TempDir dir;
  ASSERT_TRUE(run_rcj_match(short_config(dir.file("a.log"), 11, 6.0)).ok());
  ASSERT_TRUE(run_rcj_match(short_config(dir.file("b.log"), 11, 6.0)).ok());
  ASSERT_TRUE(run_rcj_match(short_config(dir.file("c.log"), 12, 6.0)).ok());
  EXPECT_EQ(read_bytes(dir.file("a.log")), read_bytes(dir.file("b.log")));
  EXPECT_EQ(read_bytes(dir.file("a.truth.jsonl")), read_bytes(dir.file("b.truth.jsonl")));
  EXPECT_NE(read_bytes(dir.file("a.log")), read_bytes(dir.file("c.log")));
}

TEST(RcjMatch, LogCarriesGeometryRefereeAndEstimates) {
  TempDir dir;
  auto r = run_rcj_match(short_config(dir.file("m.log"), 3, 8.0));
  ASSERT_TRUE(r.ok()) << r.error().message;
  auto reader = ssl_log::LogReader::open(dir.file("m.log"));
  ASSERT_TRUE(reader.ok());
  ssl_log::MessageDecoder dec;
  ssl_log::Record rec;
  VisionPacket vision;
  RefereeMessage referee;
  std::vector<RobotTelemetry> tel;
  int geometry = 0;
  int estimates = 0;
  int detections = 0;
  bool second_half = false;
  while (reader->next(rec)) {
    if (rec.type == ssl_log::kVision2014) {
      ASSERT_TRUE(dec.decode_vision(rec.payload, false, vision).ok());
      if (vision.geometry) {
        ++geometry;
        EXPECT_EQ(vision.geometry->field.kind, FieldKind::kRoboCupJunior);
        EXPECT_NEAR(vision.geometry->field.length_m, 2.19, 1e-9);
        EXPECT_NEAR(vision.geometry->field.width_m, 1.58, 1e-9);
        EXPECT_NEAR(vision.geometry->field.boundary_width_m, 0.12, 1e-9);
        EXPECT_NEAR(vision.geometry->field.goal_width_m, 0.60, 1e-9);
      }
      if (vision.detection) detections += static_cast<int>(vision.detection->robots.size());
    } else if (rec.type == ssl_log::kRefbox2013) {
      ASSERT_TRUE(dec.decode_referee(rec.payload, referee).ok());
      second_half = second_half || referee.stage == Stage::kNormalSecondHalf;
    } else if (rec.type == ssl_log::kKickscopeTelemetry) {
      ASSERT_TRUE(dec.decode_telemetry(rec.payload, tel).ok());
      EXPECT_EQ(tel.size(), 4u);
      for (const RobotTelemetry& t : tel) estimates += t.est_pose ? 1 : 0;
    }
  }
  EXPECT_EQ(reader->end(), ssl_log::ReadEnd::kEndOfFile);
  EXPECT_GE(geometry, 10);
  EXPECT_GT(detections, 1000);
  EXPECT_GT(estimates, 1000);
  EXPECT_TRUE(second_half);
  // Truth: one robot_poses line per telemetry record, with every robot.
  int poses = 0;
  for (const Json& j : read_jsonl(r->truth_path)) {
    if (j["type"] == "robot_poses") {
      ++poses;
      EXPECT_EQ(j["robots"].size(), 4u);
    }
  }
  EXPECT_EQ(poses * 4, estimates);
}

TEST(RcjMatch, EndToEndIntoTheDatabaseAndTheReport) {
  TempDir dir;
  const std::string log = dir.file("rcj.log");
  const std::string db = dir.file("m.db");
  auto sim = run_kickscope("rcj-sim --out '" + log + "' --duration 40 --seed 3");
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_NE(sim.out.find("Simulated 40 s of RoboCupJunior play (2 v 2, seed 3)"), std::string::npos) << sim.out;
  int yellow_goals = 0;
  int blue_goals = 0;
  for (const Json& j : read_jsonl(dir.file("rcj.truth.jsonl"))) {
    if (j["type"] == "goal") (j["by_team"] == "yellow" ? yellow_goals : blue_goals) += 1;
  }
  EXPECT_GT(yellow_goals + blue_goals, 0);  // the firmware scores in 40 s with this seed
  auto imp = run_kickscope("import '" + log + "' --db '" + db + "'");
  ASSERT_EQ(imp.exit_code, 0) << imp.err;
  auto ana = run_kickscope("analyze --db '" + db + "' --json");
  ASSERT_EQ(ana.exit_code, 0) << ana.err;
  const Json j = Json::parse(ana.out);
  ASSERT_EQ(j["matches"].size(), 1u);
  EXPECT_EQ(j["matches"][0]["division"], "rcj");
  EXPECT_EQ(j["matches"][0]["yellow_score"], yellow_goals);
  EXPECT_EQ(j["matches"][0]["blue_score"], blue_goals);
  auto rep = run_kickscope("report --db '" + db + "' --out '" + dir.file("report") + "'");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  std::ifstream html(dir.file("report/index.html"));
  std::stringstream ss;
  ss << html.rdbuf();
  EXPECT_NE(ss.str().find("rcj field 2.19 x 1.58 m"), std::string::npos);

  // Localisation against the truth and against the log's vision: sane figures.
  auto loc = run_kickscope("localization '" + log + "' --truth '" + dir.file("rcj.truth.jsonl") + "' --json");
  ASSERT_EQ(loc.exit_code, 0) << loc.err;
  const Json l = Json::parse(loc.out);
  EXPECT_EQ(l["reference"], "truth");
  ASSERT_EQ(l["robots"].size(), 4u);
  const Json& all = l["overall"]["all"];
  EXPECT_GT(all["samples"].get<int>(), 7000);
  // Sane figures: the localiser works for most robots (MAD of a few cm; the thesis reports 1 and 4.6 cm),
  // while one robot wedged into a goal may lose itself for a while, so the overall bound is looser (a robot that
  // knew nothing but its kick-off spot would be off by about 50 cm).
  int good = 0;
  for (const Json& r : l["robots"]) {
    if (r["all"]["mad_x_cm"].get<double>() < 10.0 && r["all"]["mad_y_cm"].get<double>() < 10.0) ++good;
  }
  EXPECT_GE(good, 3) << loc.out;
  EXPECT_LT(all["mad_x_cm"].get<double>(), 25.0);
  EXPECT_LT(all["mad_y_cm"].get<double>(), 25.0);
  EXPECT_GT(all["mad_x_cm"].get<double>(), 0.05);  // noisy sensors: never exact
  EXPECT_EQ(l["overall"]["near"]["samples"].get<int>() + l["overall"]["alone"]["samples"].get<int>(),
            all["samples"].get<int>());
  auto vis = run_kickscope("localization '" + log + "'");
  ASSERT_EQ(vis.exit_code, 0) << vis.err;
  EXPECT_NE(vis.out.find("against the log's vision detections"), std::string::npos);
  EXPECT_NE(vis.out.find("overall"), std::string::npos);
}

TEST(RcjMatch, SimFieldRcjRunsTheRoboCupJuniorMatch) {
  TempDir dir;
  auto a = run_kickscope("sim --field rcj --out '" + dir.file("a.log") + "' --duration 4 --seed 5");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out.rfind("Simulated 4 s of RoboCupJunior play (2 v 2, seed 5)", 0), 0u) << a.out;
  auto b = run_kickscope("rcj-sim --out '" + dir.file("b.log") + "' --duration 4 --seed 5");
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(read_bytes(dir.file("a.log")), read_bytes(dir.file("b.log")));
  auto bad = run_kickscope("sim --field hockey --out '" + dir.file("c.log") + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.err, "kickscope sim: --field: expected ssl-div-a, ssl-div-b or rcj, got 'hockey'\n");
  auto ssl = run_kickscope("rcj-sim --field ssl-div-b --out '" + dir.file("e.log") + "'");
  EXPECT_EQ(ssl.exit_code, 2);
  EXPECT_EQ(ssl.err, "kickscope rcj-sim: --field: the RoboCupJunior simulator runs on rcj only, got 'ssl-div-b'\n");
  auto robots = run_kickscope("rcj-sim --out '" + dir.file("d.log") + "' --robots 3");
  EXPECT_EQ(robots.exit_code, 2);
  EXPECT_EQ(robots.err, "kickscope rcj-sim: robots: must be 1 or 2, got 3\n");
}

TEST(RcjLocalization, Errors) {
  TempDir dir;
  auto none = run_kickscope("localization");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, "kickscope localization: need a LOG (see --help)\n");
  auto missing = run_kickscope("localization '" + dir.file("nope.log") + "'");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_EQ(missing.err.rfind(dir.file("nope.log") + ":", 0), 0u) << missing.err;

  // A log with a telemetry record without estimates, and one that does not parse.
  const std::string log = dir.file("t.log");
  size_t second_record = 0;
  {
    auto w = ssl_log::LogWriter::create(log);
    ASSERT_TRUE(w.ok());
    RobotTelemetry s;
    s.t_s = 1.0;
    s.team = TeamColor::kBlue;
    const std::vector<RobotTelemetry> v = {s};
    const std::string payload = ssl_log::encode_telemetry(v);
    second_record = ssl_log::kHeaderSize + ssl_log::kRecordHeaderSize + payload.size();
    ASSERT_TRUE(w->write(1000000000, ssl_log::kKickscopeTelemetry, payload).ok());
    ASSERT_TRUE(w->write(1000000001, ssl_log::kKickscopeTelemetry, std::string_view("\xff\xff\xff")).ok());
    ASSERT_TRUE(w->finish().ok());
  }
  auto no_est = run_kickscope("localization '" + log + "'");
  EXPECT_EQ(no_est.exit_code, 1);
  EXPECT_NE(no_est.err.find(log + ":" + std::to_string(second_record) + ": kickscope-telemetry record: "),
            std::string::npos)
      << no_est.err;
  EXPECT_NE(no_est.err.find(log + ": no pose estimates in the telemetry (record 10100 without est_x/est_y)\n"),
            std::string::npos)
      << no_est.err;

  auto no_truth = run_kickscope("localization '" + log + "' --truth '" + dir.file("none.jsonl") + "'");
  EXPECT_EQ(no_truth.exit_code, 3);
  EXPECT_EQ(no_truth.err, dir.file("none.jsonl") + ": cannot open the truth file\n");

  const std::string truth = dir.file("bad.truth.jsonl");
  {
    std::ofstream f(truth);
    f << "{\"t\":1.0,\"type\":\"robot_poses\",\"robots\":[{\"team\":\"blue\",\"robot\":0,\"pos\":[0,0]}]}\n"
      << "not json\n"
      << "{\"t\":2.0,\"type\":\"robot_poses\",\"robots\":[{\"team\":\"blue\"}]}\n";
  }
  auto bad = run_kickscope("localization '" + log + "' --truth '" + truth + "'");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find(truth + ":2: not a JSON object; skipped\n"), std::string::npos) << bad.err;
  EXPECT_NE(
      bad.err.find(truth + ":3: robot_poses needs \"robots\": [{\"team\", \"robot\", \"pos\": [x, y]}]; skipped\n"),
      std::string::npos)
      << bad.err;
}

TEST(RcjLocalization, MeansOverSamples) {
  DeviationStats s;
  EXPECT_FALSE(s.mad_x_cm());
  s.add(0.01, -0.03, 0.0);
  s.add(-0.03, 0.01, 0.0);
  EXPECT_NEAR(*s.mad_x_cm(), 2.0, 1e-12);
  EXPECT_NEAR(*s.mad_y_cm(), 2.0, 1e-12);
}

TEST(RcjTelemetry, PoseEstimateRoundTrip) {
  RobotTelemetry a;
  a.t_s = 1782900000.25;
  a.team = TeamColor::kYellow;
  a.id = 1;
  a.est_pose = Vec3(0.5, -0.25, 1.5);
  RobotTelemetry b = a;
  b.est_pose.reset();
  const std::vector<RobotTelemetry> in = {a, b};
  const std::string bytes = ssl_log::encode_telemetry(in);
  ssl_log::MessageDecoder dec;
  std::vector<RobotTelemetry> out;
  ASSERT_TRUE(
      dec.decode_telemetry(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), out)
          .ok());
  ASSERT_EQ(out.size(), 2u);
  ASSERT_TRUE(out[0].est_pose);
  EXPECT_EQ(*out[0].est_pose, Vec3(0.5, -0.25, 1.5));  // exact in float
  EXPECT_FALSE(out[1].est_pose);
}

}  // namespace
}  // namespace kickscope::sim
