// TrackerGate's contract: a decoder that drops the objects of every detection frame its own gate calls
// tracker-driven changes no result of the analysis, also across a gap in the tracker packets (fallback to the
// raw detections and back).
#include <gtest/gtest.h>

#include <filesystem>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/sim/match.h"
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
      EXPECT_TRUE(dec.decode_tracker(rec.payload, tracked));
      gate.on_tracked(tracked);
      analyzer.add_tracked(tracked);
    } else if (rec.type == ssl_log::kRefbox2013) {
      EXPECT_TRUE(dec.decode_referee(rec.payload, referee));
      analyzer.add_referee(referee);
    }
  }
  return analyzer.finish();
}

TEST(tracker_gate_test, dropping_what_the_gate_calls_unused_changes_no_result) {
  testing::TempDir dir;
  sim::SimConfig cfg;
  cfg.division = 'B';
  cfg.players_per_team = 4;
  cfg.seed = 21;
  cfg.duration_s = 60.0;
  cfg.half_time_break_s = 2.0;
  cfg.tracker = true;
  cfg.out_path = dir.file("m.log");
  ASSERT_TRUE(sim::run_match(cfg).ok());
  int stripped = 0;
  int none = 0;
  // The tracker falls silent from 20 s to 32 s of the log: the raw detections carry the analysis meanwhile.
  const MatchResult full = analyse(cfg.out_path, false, 20.0, 32.0, &none);
  const MatchResult quick = analyse(cfg.out_path, true, 20.0, 32.0, &stripped);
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

}  // namespace
}  // namespace kickscope::analysis
