// TrackerGate's contract: a decoder that drops the objects of every detection frame its own gate calls
// tracker-driven changes no result of the analysis, also across a gap in the tracker packets (fallback to the
// raw detections and back); and `kickscope import`, whose decoder does exactly that, finds the same kicks, also
// when the tracker packets it leaves to the analysis thread would have changed its gate's answer.
#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/analyzer/sqlite.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/sim/match.h"
#include "support/run.h"
#include "support/temp_dir.h"

namespace kickscope::analysis {
namespace {

/// Feeds a log to an analyzer; with `strip`, detection frames lose their objects whenever a gate fed alongside
/// says the tracker drives the analysis. Tracker packets between gap_from_s and gap_to_s (log time) are left out.
MatchResult analyse(const std::string& path, bool strip, double gap_from_s, double gap_to_s, int* stripped) {
  AnalysisConfig config;
  MatchAnalyzer analyzer(config);
  TrackerGate gate(config.tracking);
  auto reader = ssl_log::LogReader::open(path);
  EXPECT_TRUE(reader.ok());
  ssl_log::MessageDecoder dec;
  ssl_log::Record rec;
  VisionPacket vision;
  TrackedFrame tracked;
  RefereeMessage referee;
  double t0 = -1.0;
  while (reader->next(rec)) {
    const double t = static_cast<double>(rec.receiver_ns) * 1e-9;
    if (t0 < 0) t0 = t;
    if (rec.type == ssl_log::kVision2014) {
      EXPECT_TRUE(dec.decode_vision(rec.payload, false, vision));
      if (vision.geometry) analyzer.add_geometry(*vision.geometry);
      if (!vision.detection) continue;
      if (gate.on_detection(vision.detection->t_capture_s) && strip) {
        vision.detection->balls.clear();
        vision.detection->robots.clear();
        ++*stripped;
      }
      analyzer.add_detection(*vision.detection);
    } else if (rec.type == ssl_log::kTracker2020) {
      if (t - t0 >= gap_from_s && t - t0 < gap_to_s) continue;
      if (!dec.decode_tracker(rec.payload, tracked)) continue;  // (a damaged packet, on purpose)
      gate.on_tracked(tracked);
      analyzer.add_tracked(tracked);
    } else if (rec.type == ssl_log::kRefbox2013) {
      EXPECT_TRUE(dec.decode_referee(rec.payload, referee));
      analyzer.add_referee(referee);
    }
  }
  return analyzer.finish();
}

/// A copy of the log without telemetry (so that no velocity tracking asks for the detections) and without the
/// tracker packets between gap_from_s and gap_to_s of log time.
void write_without(const std::string& in_path, const std::string& out_path, double gap_from_s, double gap_to_s) {
  auto reader = ssl_log::LogReader::open(in_path);
  ASSERT_TRUE(reader.ok());
  auto writer = ssl_log::LogWriter::create(out_path);
  ASSERT_TRUE(writer.ok());
  ssl_log::Record rec;
  double t0 = -1.0;
  while (reader->next(rec)) {
    const double t = static_cast<double>(rec.receiver_ns) * 1e-9;
    if (t0 < 0) t0 = t;
    if (rec.type == ssl_log::kKickscopeTelemetry) continue;
    if (rec.type == ssl_log::kTracker2020 && t - t0 >= gap_from_s && t - t0 < gap_to_s) continue;
    ASSERT_TRUE(writer->write(rec.receiver_ns, rec.type, rec.payload));
  }
  ASSERT_TRUE(writer->finish());
}

/// A 60-second Division B 4 v 4 match with tracker packets, written to `path`.
bool simulate(uint64_t seed, const std::string& path) {
  sim::SimConfig cfg;
  cfg.division = 'B';
  cfg.players_per_team = 4;
  cfg.seed = seed;
  cfg.duration_s = 60.0;
  cfg.half_time_break_s = 2.0;
  cfg.tracker = true;
  cfg.out_path = path;
  return sim::run_match(cfg).ok();
}

/// Kicks and tracked samples (x) of the match `kickscope import` stored in `db`.
std::pair<std::vector<double>, std::vector<double>> stored_kicks_and_xs(const std::string& db) {
  auto h = analysis::Connection::open(db, analysis::OpenMode::kReadWriteCreate);
  EXPECT_TRUE(h.ok()) << h.error().message;
  if (!h) return {};
  auto column = [&](const char* sql) {
    std::vector<double> v;
    auto st = h->prepare(sql);
    EXPECT_TRUE(st.ok()) << sql;
    if (!st) return v;
    while (st->next()) v.push_back(st->real(0));
    return v;
  };
  auto kicks = column("SELECT t_s FROM kicks ORDER BY kick_idx");
  auto xs = column("SELECT x_m FROM tracked_samples ORDER BY rowid");
  return {kicks, xs};
}

TEST(tracker_gate_test, dropping_what_the_gate_calls_unused_changes_no_result) {
  testing::TempDir dir;
  const std::string simulated = dir.file("m.log");
  ASSERT_TRUE(simulate(21, simulated));
  int stripped = 0;
  int none = 0;
  // The tracker falls silent from 20 s to 32 s of the log: the raw detections carry the analysis meanwhile.
  const MatchResult full = analyse(simulated, false, 20.0, 32.0, &none);
  const MatchResult quick = analyse(simulated, true, 20.0, 32.0, &stripped);
  EXPECT_GT(stripped, 1000);
  ASSERT_GT(full.kicks.size(), 3u);
  EXPECT_TRUE(quick.kicks == full.kicks);
  EXPECT_TRUE(quick.touches == full.touches);
  EXPECT_TRUE(quick.possessions == full.possessions);
  EXPECT_TRUE(quick.passes == full.passes);
  EXPECT_TRUE(quick.shots == full.shots);
  EXPECT_TRUE(quick.goals == full.goals);
  EXPECT_TRUE(quick.attack_starts == full.attack_starts);
  EXPECT_TRUE(quick.tracked == full.tracked);
  EXPECT_EQ(quick.info.t_first_s, full.info.t_first_s);
  EXPECT_EQ(quick.info.t_last_s, full.info.t_last_s);
  EXPECT_EQ(quick.stats.detection_frames, full.stats.detection_frames);
  // The gap was analysed from raw detections: tracked samples exist inside it.
  bool in_gap = false;
  for (const auto& s : full.tracked)
    in_gap = in_gap || (s.t_s - full.info.t_first_s > 22.0 && s.t_s - full.info.t_first_s < 30.0);
  EXPECT_TRUE(in_gap);
}

TEST(tracker_gate_test, the_import_finds_the_kicks_of_the_full_analysis) {
  testing::TempDir dir;
  const std::string simulated = dir.file("m.log");
  ASSERT_TRUE(simulate(22, simulated));
  const std::string log = dir.file("gap.log");
  write_without(simulated, log, 20.0, 32.0);
  int unused = 0;
  const MatchResult full = analyse(log, false, 0.0, 0.0, &unused);
  ASSERT_GT(full.kicks.size(), 3u);
  const std::string db = dir.file("m.db");
  const auto r = testing::run_kickscope("import '" + log + "' --db '" + db + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The tracked samples inside the gap come from the raw detections: there the objects must have been decoded.
  const auto [kicks, xs] = stored_kicks_and_xs(db);
  ASSERT_EQ(kicks.size(), full.kicks.size());
  for (size_t i = 0; i < kicks.size(); ++i) EXPECT_EQ(kicks[i], full.kicks[i].t_s) << i;
  ASSERT_EQ(xs.size(), full.tracked.size());
  for (size_t i = 0; i < xs.size(); ++i) EXPECT_EQ(xs[i], full.tracked[i].pos_m.x()) << i;
}

TEST(tracker_gate_test, the_import_decodes_dropped_objects_again_when_the_deferred_tracker_packets_say_so) {
  // The import's decoding thread decodes the tracker packets 0, 2, 4, ... of a plain log and leaves 1, 3, 5, ...
  // to the analysis thread, so its gate misses those. Packet 0 is damaged, so for the analysis the first
  // tracker is packet 1's, "other", which falls silent after 20 s; the decoding thread only ever sees the
  // simulator's tracker, which goes on. After 20 s the analysis runs on raw detections whose objects the
  // decoding thread dropped: the analysis thread has to decode them again.
  testing::TempDir dir;
  const std::string simulated = dir.file("m.log");
  ASSERT_TRUE(simulate(23, simulated));
  const std::string log = dir.file("two-trackers.log");
  std::vector<uint64_t> damaged_at;  // offsets in the copy
  {
    auto reader = ssl_log::LogReader::open(simulated);
    ASSERT_TRUE(reader.ok());
    auto writer = ssl_log::LogWriter::create(log);
    ASSERT_TRUE(writer.ok());
    ssl_log::MessageDecoder dec;
    ssl_log::Record rec;
    TrackedFrame tracked;
    double t0 = -1.0;
    int tracker_packets = 0;
    damaged_at.clear();
    uint64_t written = ssl_log::kHeaderSize;  // the copy's offset of the next record
    auto write = [&](const ssl_log::Record& r, std::span<const uint8_t> payload) {
      ASSERT_TRUE(writer->write(r.receiver_ns, r.type, payload));
      written += ssl_log::kRecordHeaderSize + payload.size();
    };
    const std::string damaged = "\xff\xff\xff";
    while (reader->next(rec)) {
      const double t = static_cast<double>(rec.receiver_ns) * 1e-9;
      if (t0 < 0) t0 = t;
      if (rec.type == ssl_log::kKickscopeTelemetry) continue;
      if (rec.type != ssl_log::kTracker2020) {
        write(rec, rec.payload);
        continue;
      }
      const int k = tracker_packets++;
      if (k == 0 || k == 3 || k == 4) {
        damaged_at.push_back(written);
        write(rec, std::span(reinterpret_cast<const uint8_t*>(damaged.data()), damaged.size()));
        continue;
      }
      if (k % 2 == 1 && t - t0 >= 20.0) continue;  // "other" falls silent
      ASSERT_TRUE(dec.decode_tracker(rec.payload, tracked));
      if (k % 2 == 1) tracked.source_name = "other";
      const std::string bytes = ssl_log::encode_tracker(tracked);
      write(rec, std::span(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    }
    ASSERT_TRUE(writer->finish());
  }
  int unused = 0;
  const MatchResult full = analyse(log, false, 0.0, 0.0, &unused);
  ASSERT_GT(full.kicks.size(), 3u);
  bool raw_after_20 = false;
  for (const auto& s : full.tracked) raw_after_20 = raw_after_20 || s.t_s - full.info.t_first_s > 25.0;
  ASSERT_TRUE(raw_after_20);
  const std::string db = dir.file("m.db");
  const auto r = testing::run_kickscope("import '" + log + "' --db '" + db + "'");
  EXPECT_EQ(r.exit_code, 1) << r.err;  // the damaged packet: reported, the rest analysed
  // Packets 0 and 4 are reported by the decoding thread, 3 by the analysis thread: all three in log order.
  ASSERT_EQ(damaged_at.size(), 3u);
  size_t at = 0;
  for (uint64_t offset : damaged_at) {
    const std::string line = log + ":" + std::to_string(offset) + ": payload (3 bytes) does not parse as";
    const size_t found = r.err.find(line, at);
    ASSERT_NE(found, std::string::npos) << line << "\n" << r.err;
    at = found + line.size();
  }
  const auto [kicks, xs] = stored_kicks_and_xs(db);
  ASSERT_EQ(kicks.size(), full.kicks.size());
  for (size_t i = 0; i < kicks.size(); ++i) EXPECT_EQ(kicks[i], full.kicks[i].t_s) << i;
  ASSERT_EQ(xs.size(), full.tracked.size());
  for (size_t i = 0; i < xs.size(); ++i) EXPECT_EQ(xs[i], full.tracked[i].pos_m.x()) << i;
}

}  // namespace
}  // namespace kickscope::analysis
