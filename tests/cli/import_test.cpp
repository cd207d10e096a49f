// The import pipeline end to end through the command line: a simulated log is imported once, and the match,
// its referee statistics and its velocity tracking are all in the database; importing it again replaces them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>

#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope {
namespace {

using testing::read_bytes;
using testing::run_kickscope;
using testing::TempDir;
using testing::write_bytes;

/// Simulates a match (`sim` with `sim_args`) into `path` and returns the log's bytes (empty after a failure).
std::vector<uint8_t> simulated_log(const std::string& path, const std::string& sim_args) {
  auto r = run_kickscope("sim " + sim_args + " --out '" + path + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.exit_code == 0 ? read_bytes(path) : std::vector<uint8_t>{};
}

/// A short simulated Division B match in `dir`/m.log and its import into m.db: the reference that the tests of
/// an edited copy compare with. `bytes` is empty after a failure (the failure is reported).
struct ImportedLog {
  std::vector<uint8_t> bytes;
  testing::RunResult good;
};
ImportedLog simulated_and_imported(TempDir& dir) {
  ImportedLog r;
  r.bytes = simulated_log(dir.file("m.log"), "--division B --players 4 --seed 3 --duration 20");
  if (r.bytes.empty()) return r;
  r.good = run_kickscope("import '" + dir.file("m.log") + "' --db '" + dir.file("m.db") + "'");
  EXPECT_EQ(r.good.exit_code, 0) << r.good.err;
  if (r.good.exit_code != 0) r.bytes.clear();
  return r;
}

std::string sha256sum(const std::string& path) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(::popen(("sha256sum '" + path + "'").c_str(), "r"), ::pclose);
  char hex[65] = {};
  if (!p || std::fread(hex, 1, 64, p.get()) != 64) return "";
  return hex;
}

TEST(import_cli_test, referee_statistics_and_velocity_tracking_are_stored_with_the_match) {
  TempDir dir;
  const std::string log = dir.file("m.log.gz");
  const std::string db = dir.file("m.db");
  auto r = run_kickscope("sim --division B --players 3 --seed 5 --duration 30 --out '" + log + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int round = 0; round < 2; ++round) {
    r = run_kickscope("import '" + log + "' --db '" + db + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  r = run_kickscope("analyze --db '" + db + "' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["matches"].size(), 1u) << "a re-import must replace, not duplicate";
  const std::string id = std::to_string(j["matches"][0]["id"].get<int64_t>());
  const auto& referee = j["referee"][id];
  EXPECT_GT(referee["duration_s"].get<double>(), 30.0);
  EXPECT_GT(referee["time_per_command"]["running"]["total_s"].get<double>(), 0.0);
  EXPECT_EQ(referee["teams"]["yellow"]["name"], "KS Yellow");
  EXPECT_FALSE(referee["phases"].empty());

  r = run_kickscope("velocity --db '" + db + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Every robot of both teams: command vs vision and vision vs firmware, three axes each.
  for (const char* team : {"yellow", "blue"}) {
    for (int robot = 0; robot < 3; ++robot) {
      const std::string row = std::string(team) + " ";
      EXPECT_NE(r.out.find(row), std::string::npos) << r.out;
    }
  }
  size_t rows = 0;
  for (size_t p = r.out.find("command   vision"); p != std::string::npos; p = r.out.find("command   vision", p + 1)) {
    ++rows;
  }
  EXPECT_EQ(rows, 2u * 3u * 3u) << r.out;
}

TEST(import_cli_test, a_log_simulated_without_telemetry_has_no_velocity_tracking_and_the_same_events) {
  // --telemetry-hz 0 writes a log as the league's official ones are: vision, tracker and referee only.
  TempDir dir;
  const std::string with = dir.file("with.log"), without = dir.file("without.log");
  const std::string args = "--division B --players 3 --seed 5 --duration 20 --tracker";
  ASSERT_FALSE(simulated_log(with, args).empty());
  ASSERT_FALSE(simulated_log(without, args + " --telemetry-hz 0").empty());
  auto r = run_kickscope("info '" + without + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("telemetry"), std::string::npos) << r.out;
  EXPECT_NE(run_kickscope("info '" + with + "'").out.find("telemetry"), std::string::npos);
  std::vector<std::string> summaries;  // "match 1: KS Yellow 0:0 KS Blue, 6 kicks, 5 passes, ..."
  for (const std::string& log : {with, without}) {
    const std::string db = log + ".db";
    r = run_kickscope("import '" + log + "' --db '" + db + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ASSERT_NE(r.out.find(": match "), std::string::npos) << r.out;
    summaries.push_back(r.out.substr(r.out.find(": match ")));
    r = run_kickscope("velocity --db '" + db + "'");
    if (log == with) {
      EXPECT_NE(r.out.find("command   vision"), std::string::npos) << r.out << r.err;
    } else {
      EXPECT_EQ(r.out.find("command   vision"), std::string::npos) << r.out;
    }
  }
  // Telemetry is output only: the play, and so the score and every event, is the same.
  EXPECT_NE(summaries[0].find(" kicks, "), std::string::npos) << summaries[0];
  EXPECT_EQ(summaries[0], summaries[1]);
}

TEST(import_cli_test, the_stored_digest_is_the_whole_files_sha256_also_when_the_read_stops_early) {
  // A plain log's digest is taken from the bytes its reading thread reads; when the records end early (here a
  // negative size field at a quarter of the file), the rest of the file is read for the digest afterwards.
  TempDir dir;
  const std::string log = dir.file("m.log");
  std::vector<uint8_t> bytes = simulated_log(log, "--division B --players 6 --seed 9 --duration 120");
  testing::RunResult r;
  // The break must lie more than the reading thread's look-ahead (8 MiB) before the end.
  ASSERT_GT(bytes.size(), size_t{16} << 20);
  size_t at = 16;  // walk the record headers to a quarter of the file
  while (at < bytes.size() / 4) {
    at += 16 + ((size_t{bytes[at + 12]} << 24) | (size_t{bytes[at + 13]} << 16) | (size_t{bytes[at + 14]} << 8) |
                size_t{bytes[at + 15]});
  }
  std::vector<uint8_t> broken = bytes;
  for (int i = 12; i < 16; ++i) broken[at + static_cast<size_t>(i)] = 0xff;  // size -1
  write_bytes(dir.file("broken.log"), broken);
  for (const std::string name : {"m.log", "broken.log"}) {
    for (const std::string jobs : {"", " -j 2"}) {
      SCOPED_TRACE(name + jobs);
      const std::string db = dir.file(name + std::to_string(jobs.size()) + ".db");
      r = run_kickscope("import" + jobs + " '" + dir.file(name) + "' --db '" + db + "'");
      EXPECT_EQ(r.exit_code, name == "m.log" ? 0 : 1) << r.err;
      if (name != "m.log") {
        EXPECT_NE(r.err.find(":" + std::to_string(at) + ": record size -1 is negative"), std::string::npos) << r.err;
      }
      r = run_kickscope("analyze --db '" + db + "' --json");
      ASSERT_EQ(r.exit_code, 0) << r.err;
      const auto j = nlohmann::json::parse(r.out);
      ASSERT_EQ(j["matches"].size(), 1u);
      EXPECT_EQ(j["matches"][0]["sha256"], sha256sum(dir.file(name)));
    }
  }
  EXPECT_NE(sha256sum(log), sha256sum(dir.file("broken.log")));
}

TEST(import_cli_test, a_log_whose_clock_goes_back_is_analysed_up_to_the_step_and_says_so) {
  // A simulated match joined to itself (its records again after its own, the second header dropped): the
  // second copy starts on the same clock again, 42 s back, from the same cameras.
  TempDir dir;
  std::vector<uint8_t> joined = simulated_log(dir.file("m.log"), "--division B --players 4 --seed 3 --duration 20");
  ASSERT_FALSE(joined.empty());
  const std::vector<uint8_t> again = joined;
  joined.insert(joined.end(), again.begin() + 16, again.end());
  write_bytes(dir.file("joined.log"), joined);
  testing::RunResult r;
  std::string once;
  for (const std::string name : {"m", "joined"}) {
    r = run_kickscope("import '" + dir.file(name + ".log") + "' --db '" + dir.file(name + ".db") + "'");
    if (name == "m") {
      ASSERT_EQ(r.exit_code, 0) << r.err;
      once = r.out.substr(r.out.find(": match"));
      continue;
    }
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(dir.file("joined.log") + ": the log's clock went back (by up to 4"), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("frames before the latest analysed one were skipped"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(dir.file("joined.log") + ": the referee's clock went back: "), std::string::npos) << r.err;
    // The events are those of the match once (kicks, passes, shots, goals, attack starts).
    EXPECT_EQ(r.out.substr(r.out.find(": match")), once);
  }
  // So are the referee statistics.
  nlohmann::json referee[2];
  for (int i = 0; i < 2; ++i) {
    r = run_kickscope("analyze --db '" + dir.file(i == 0 ? "m.db" : "joined.db") + "' --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    referee[i] = nlohmann::json::parse(r.out)["referee"];
  }
  EXPECT_FALSE(referee[0].empty());
  EXPECT_EQ(referee[1], referee[0]);
}

/// Copies the log `bytes` to `path` through `copy(record, write)`, which writes the record's replacement (none,
/// one or more payloads) with `write(payload)` at the record's time and type.
template <class Copy>
void rewrite_log(const std::vector<uint8_t>& bytes, const std::string& path, Copy&& copy) {
  auto reader = ssl_log::LogReader::open_buffer("m.log", bytes);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  auto writer = ssl_log::LogWriter::create(path);
  ASSERT_TRUE(writer.ok()) << writer.error().message;
  ssl_log::Record rec;
  while (reader->next(rec)) {
    copy(rec, [&](auto payload) { ASSERT_TRUE(writer->write(rec.receiver_ns, rec.type, payload).ok()); });
  }
  ASSERT_TRUE(writer->finish().ok());
}

/// Copies the log `bytes` to `path` with its 300th camera frame repeated right after itself, changed by `edit`.
template <class Edit>
void write_with_a_repeated_camera_frame(const std::vector<uint8_t>& bytes, const std::string& path, Edit&& edit) {
  ssl_log::MessageDecoder decoder;
  int frames = 0;
  rewrite_log(bytes, path, [&](const ssl_log::Record& rec, auto&& write) {
    write(rec.payload);
    if (rec.type != ssl_log::kVision2014) return;
    VisionPacket packet;
    ASSERT_TRUE(decoder.decode_vision(rec.payload, false, packet).ok());
    if (!packet.detection || ++frames != 300) return;
    edit(*packet.detection);
    write(ssl_log::encode_vision(packet));
  });
  ASSERT_GT(frames, 300);
}

TEST(import_cli_test, a_camera_frame_with_a_time_far_in_the_future_is_skipped_and_named) {
  // A simulated match (camera frames, no tracker) with one camera frame repeated right after itself, its time
  // 1000 s ahead (a bad timestamp): the rest of the log is analysed as without it, and the import says what
  // it skipped.
  TempDir dir;
  const std::vector<uint8_t> bytes =
      simulated_log(dir.file("m.log"), "--division B --players 4 --seed 3 --duration 20");
  ASSERT_FALSE(bytes.empty());
  write_with_a_repeated_camera_frame(bytes, dir.file("bad.log"), [](DetectionFrame& d) {
    d.t_capture_s += 1000.0;
    d.t_sent_s += 1000.0;
  });
  auto good = run_kickscope("import '" + dir.file("m.log") + "' --db '" + dir.file("m.db") + "'");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  auto bad = run_kickscope("import '" + dir.file("bad.log") + "' --db '" + dir.file("bad.db") + "'");
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_NE(bad.err.find(dir.file("bad.log") + ": 1 frames lay far ahead of the log's clock (by up to 1000.0 s, "),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.err.find("went back"), std::string::npos) << bad.err;
  EXPECT_EQ(bad.out.substr(bad.out.find(": match")), good.out.substr(good.out.find(": match")));
  // A time 1e300 s away is written with an exponent; 300 digits would have cut the message short.
  write_with_a_repeated_camera_frame(bytes, dir.file("far.log"), [](DetectionFrame& d) { d.t_capture_s = 1e300; });
  auto far = run_kickscope("import '" + dir.file("far.log") + "' --db '" + dir.file("far.db") + "'");
  EXPECT_EQ(far.exit_code, 1) << far.err;
  EXPECT_NE(far.err.find("far ahead of the log's clock (by up to 1e+300 s, first "), std::string::npos) << far.err;
  EXPECT_NE(far.err.find("they were skipped as bad timestamps\n"), std::string::npos) << far.err;
}

TEST(import_cli_test, a_camera_frame_with_a_value_that_is_not_a_number_is_skipped_and_named) {
  // One NaN time or position used to reach the estimates, and the import failed at storing a NaN
  // ("NOT NULL constraint failed: tracked_samples.x_m", exit 4, nothing stored).
  TempDir dir;
  const auto [bytes, good] = simulated_and_imported(dir);
  ASSERT_FALSE(bytes.empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto edits = {std::function<void(DetectionFrame&)>([nan](DetectionFrame& d) { d.t_capture_s = nan; }),
                      std::function<void(DetectionFrame&)>([nan](DetectionFrame& d) {
                        for (auto& r : d.robots) r.pos_m.x() = nan;
                      })};
  for (const auto& edit : edits) {
    write_with_a_repeated_camera_frame(bytes, dir.file("bad.log"), edit);
    std::filesystem::remove(dir.file("bad.db"));
    auto bad = run_kickscope("import '" + dir.file("bad.log") + "' --db '" + dir.file("bad.db") + "'");
    EXPECT_EQ(bad.exit_code, 1) << bad.err;
    EXPECT_NE(bad.err.find(dir.file("bad.log") + ":"), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find(": detection frame of camera "), std::string::npos) << bad.err;
    EXPECT_NE(bad.err.find("not a finite number"), std::string::npos) << bad.err;
    EXPECT_EQ(bad.out.substr(bad.out.find(": match")), good.out.substr(good.out.find(": match")));
  }
}

TEST(import_cli_test, a_referee_packet_with_a_float_that_is_not_a_number_is_skipped_and_named) {
  // The 200th referee packet repeated right after itself with a NaN ball placement position or game event
  // location: that copy is rejected with the field's name, as a camera packet's NaN is, and the rest is kept.
  TempDir dir;
  const auto [bytes, good] = simulated_and_imported(dir);
  ASSERT_FALSE(bytes.empty());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::pair<std::function<void(RefereeMessage&)>, std::string>> edits = {
      {[nan](RefereeMessage& r) { r.designated_position_m = Vec2(nan, 0.5); },
       ": referee: designated_position.x is not a finite number (nan)\n"},
      {[nan](RefereeMessage& r) {
         GameEvent e;
         e.type = GameEventType::kBallLeftFieldTouchLine;
         e.by_team = TeamColor::kBlue;
         e.location_m = Vec2(1.0, nan);
         r.game_events.push_back(e);
       },
       ".ball_left_field_touch_line.location.y is not a finite number (nan)\n"}};
  for (const auto& [edit, message] : edits) {
    ssl_log::MessageDecoder decoder;
    int packets = 0;
    rewrite_log(bytes, dir.file("bad.log"), [&](const ssl_log::Record& rec, auto&& write) {
      write(rec.payload);
      if (rec.type != ssl_log::kRefbox2013 || ++packets != 200) return;
      RefereeMessage r;
      ASSERT_TRUE(decoder.decode_referee(rec.payload, r).ok());
      edit(r);
      write(ssl_log::encode_referee(r));
    });
    ASSERT_GT(packets, 200);
    std::filesystem::remove(dir.file("bad.db"));
    auto bad = run_kickscope("import '" + dir.file("bad.log") + "' --db '" + dir.file("bad.db") + "'");
    EXPECT_EQ(bad.exit_code, 1) << bad.err;
    EXPECT_EQ(bad.err.rfind(dir.file("bad.log") + ":", 0), 0u) << bad.err;
    EXPECT_NE(bad.err.find(message), std::string::npos) << bad.err;
    EXPECT_EQ(bad.out.substr(bad.out.find(": match")), good.out.substr(good.out.find(": match")));
  }
}

/// Copies the log `bytes` to `path` with the samples of telemetry record number `record` changed by `edit`.
template <class Edit>
void write_with_an_edited_telemetry_record(const std::vector<uint8_t>& bytes, const std::string& path, Edit&& edit,
                                           int record = 300) {
  ssl_log::MessageDecoder decoder;
  int records = 0;
  rewrite_log(bytes, path, [&](const ssl_log::Record& rec, auto&& write) {
    if (rec.type != ssl_log::kKickscopeTelemetry || ++records != record) return write(rec.payload);
    std::vector<RobotTelemetry> samples;
    ASSERT_TRUE(decoder.decode_telemetry(rec.payload, samples).ok());
    edit(samples);
    write(ssl_log::encode_telemetry(samples));
  });
  ASSERT_GT(records, record);
}

/// The velocity rows of a database as JSON (kickscope export), keyed "team robot reference signal axis".
std::map<std::string, nlohmann::json> velocity_rows(const std::string& db) {
  auto r = run_kickscope("export --db '" + db + "' --table velocity --format json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, nlohmann::json> out;
  for (const auto& row : nlohmann::json::parse(r.out)) {
    out[row["team"].get<std::string>() + " " + std::to_string(row["robot_id"].get<int>()) + " " +
        row["reference"].get<std::string>() + " " + row["signal"].get<std::string>() + " " +
        row["axis"].get<std::string>()] = row;
  }
  return out;
}

/// The comparisons in `rows` have the samples of those in `good` but for `tolerance`; where `near_only` names a
/// robot ("team id "), the others' rows are the very same.
void expect_rows_like(const std::map<std::string, nlohmann::json>& rows,
                      const std::map<std::string, nlohmann::json>& good, double tolerance, const std::string& context,
                      const std::string& near_only = "") {
  ASSERT_EQ(rows.size(), good.size()) << context;
  for (const auto& [key, row] : rows) {
    if (near_only.empty() || key.starts_with(near_only)) {
      EXPECT_NEAR(row["samples"].get<double>(), good.at(key)["samples"].get<double>(), tolerance)
          << key << " " << context;
    } else {
      EXPECT_EQ(row, good.at(key)) << key << " " << context;
    }
  }
}

TEST(import_cli_test, a_telemetry_sample_with_a_bad_time_or_velocity_loses_no_more_than_itself) {
  TempDir dir;
  const std::vector<uint8_t> bytes =
      simulated_log(dir.file("m.log"), "--division B --players 2 --seed 3 --duration 20");
  ASSERT_FALSE(bytes.empty());
  auto good = run_kickscope("import '" + dir.file("m.log") + "' --db '" + dir.file("m.db") + "'");
  ASSERT_EQ(good.exit_code, 0) << good.err;
  const auto good_rows = velocity_rows(dir.file("m.db"));
  ASSERT_EQ(good_rows.size(), 2u * 2u * 2u * 3u);

  // A NaN time or velocity rejects its record, named; the rest is analysed (a NaN used to be sorted and
  // interpolated with the other samples).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int field = 0; field < 2; ++field) {
    const std::string log = dir.file("nan" + std::to_string(field) + ".log");
    write_with_an_edited_telemetry_record(bytes, log, [&](std::vector<RobotTelemetry>& s) {
      if (field == 0) s[0].t_s = nan;
      if (field == 1) s[0].cmd_local_vel.x() = nan;
    });
    const std::string db = log + ".db";
    auto bad = run_kickscope("import '" + log + "' --db '" + db + "'");
    EXPECT_EQ(bad.exit_code, 1) << bad.err;
    EXPECT_NE(bad.err.find(field == 0 ? ": telemetry of yellow robot 0: t is not a finite number (nan)"
                                      : ": telemetry of yellow robot 0 has a velocity or pose that is not a finite"),
              std::string::npos)
        << bad.err;
    EXPECT_EQ(bad.out.substr(bad.out.find(": match")), good.out.substr(good.out.find(": match")));
    expect_rows_like(velocity_rows(db), good_rows, 10.0, log);
  }

  // A finite but far-off time (a bad clock in one sample) sorts to an end of its robot's series, beyond a gap:
  // the robot's comparison keeps all but a few grid points. Unsorted, it cut the series there. (A time far back
  // does so only within the first 1024 samples of a series, as here; later, see below.)
  for (double t : {1e300, 1e9, -1e300}) {
    const std::string log = dir.file("far.log");
    write_with_an_edited_telemetry_record(bytes, log, [&](std::vector<RobotTelemetry>& s) { s[0].t_s = t; });
    const std::string db = dir.file("far" + std::to_string(static_cast<int>(std::log10(std::abs(t)))) + ".db");
    auto r = run_kickscope("import '" + log + "' --db '" + db + "'");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    expect_rows_like(velocity_rows(db), good_rows, 10.0, std::to_string(t));
  }

  // Read back in time order through a buffer of 1024 samples per series: a sample earlier than one more than 1024
  // samples before it cannot take its place; it is left out and named, the rest is analysed (the other robot's
  // results are the same).
  const std::string log = dir.file("late.log");
  write_with_an_edited_telemetry_record(
      bytes, log, [&](std::vector<RobotTelemetry>& s) { s[0].t_s -= 15.0; }, 1500);
  const std::string db = dir.file("late.db");
  auto r = run_kickscope("import '" + log + "' --db '" + db + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  for (const char* series : {"commands", "firmware estimates"}) {
    EXPECT_NE(r.err.find(log + ": velocity tracking: yellow 0: " + series +
                         ": 1 sample left out: earlier than a sample more than 1024 samples before it in the log"),
              std::string::npos)
        << r.err;
  }
  EXPECT_EQ(r.out.substr(r.out.find(": match")), good.out.substr(good.out.find(": match")));
  expect_rows_like(velocity_rows(db), good_rows, 10.0, log, "yellow 0 ");
}

TEST(import_cli_test, parallel_import_stores_the_same_matches_in_the_order_given) {
  TempDir dir;
  std::string logs;
  for (int i = 0; i < 3; ++i) {
    const std::string log = dir.file("m" + std::to_string(i) + ".log");
    auto r = run_kickscope("sim --division B --players 2 --seed " + std::to_string(40 + i) + " --duration 20 --out '" +
                           log + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    logs += " '" + log + "'";
    if (i == 1) logs += " '" + dir.file("missing.log") + "'";
  }
  auto sequential = run_kickscope("import" + logs + " --db '" + dir.file("seq.db") + "'");
  auto parallel = run_kickscope("import -j 3" + logs + " --db '" + dir.file("par.db") + "'");
  EXPECT_EQ(sequential.exit_code, 3) << "a missing log is unreadable; the others are stored";
  EXPECT_EQ(parallel.exit_code, 3);
  EXPECT_EQ(parallel.out, sequential.out);
  EXPECT_EQ(parallel.err, sequential.err);
  EXPECT_NE(parallel.err.find("missing.log"), std::string::npos) << parallel.err;
  for (const std::string table : {"shots", "passes", "possessions", "attack_starts", "offside", "velocity"}) {
    auto a = run_kickscope("export --db '" + dir.file("seq.db") + "' --table " + table);
    auto b = run_kickscope("export --db '" + dir.file("par.db") + "' --table " + table);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    EXPECT_EQ(a.out, b.out) << table;
    if (table == "possessions" || table == "velocity") {
      EXPECT_GT(a.out.size(), 200u) << table;
    }
  }
  EXPECT_EQ(run_kickscope("import -j -1" + logs + " --db '" + dir.file("x.db") + "'").exit_code, 2);
}

}  // namespace
}  // namespace kickscope
