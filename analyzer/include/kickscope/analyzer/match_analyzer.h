// The streaming match analysis: feed it a log's packets in log order, then finish() gives the match events.
//
// Memory is bounded: the analyzer keeps about one second of ball and robot estimates, the small event
// lists, and tracked samples at the configured reduced rate. The pipeline: the add_* calls track the objects and
// detect kicks, touches, ball outs and third visits (match_analyzer.cpp); finish() hands them to analyze()
// (stages.h): kick attack directions -> contacts -> goals -> shots and passes -> offside -> possessions -> attack
// starts.
#pragma once

#include <algorithm>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis {

/// Whether tracker packets (type 5) drive the analysis at a moment, by AnalysisConfig::tracking: while they do,
/// raw detections are not used (their objects need not even be decoded). Fed the same records in the same
/// order, every gate decides alike: the analyzer keeps one (also as its clock), and a decoder running ahead of
/// it can keep another.
class TrackerGate {
 public:
  explicit TrackerGate(const TrackingConfig& config)
      : use_(config.use_tracker_packets), timeout_s_(config.tracker_timeout_s) {}

  /// Whether a tracked frame comes from the tracker in use: the first source (name and uuid) seen. Notes only
  /// the source, not the frame's time.
  bool in_use(const TrackedFrame& frame) {
    if (!use_) return false;
    const std::string_view name = frame.source_name ? std::string_view(*frame.source_name) : std::string_view();
    if (!have_source_) {
      have_source_ = true;
      source_name_ = name;
      uuid_ = frame.uuid;
    }
    return name == source_name_ && frame.uuid == uuid_;
  }
  /// A tracked frame. Returns whether it comes from the tracker in use (see in_use).
  bool on_tracked(const TrackedFrame& frame) {
    if (!in_use(frame)) return false;
    last_tracked_s_ = frame.t_s;
    now_s_ = std::max(now_s_.value_or(frame.t_s), frame.t_s);
    return true;
  }
  /// A detection frame captured at `t_capture_s`. Returns true when the tracker drives the analysis then.
  bool on_detection(double t_capture_s) {
    now_s_ = std::max(now_s_.value_or(t_capture_s), t_capture_s);
    return use_ && last_tracked_s_ && *now_s_ - *last_tracked_s_ <= timeout_s_;
  }
  /// The latest detection time or time of a frame from the tracker in use; none before the first.
  std::optional<double> now_s() const { return now_s_; }

 private:
  bool use_;
  double timeout_s_;
  bool have_source_ = false;
  std::string source_name_;
  std::string uuid_;
  std::optional<double> now_s_;
  std::optional<double> last_tracked_s_;
};

class MatchAnalyzer {
 public:
  explicit MatchAnalyzer(const AnalysisConfig& config);
  ~MatchAnalyzer();
  MatchAnalyzer(MatchAnalyzer&&) noexcept;
  MatchAnalyzer& operator=(MatchAnalyzer&&) noexcept;

  void add_detection(const DetectionFrame& frame);
  /// False when the message was skipped: its packet time lies more than 0.25 s before the latest analysed
  /// message's (the referee's clock went back; see AnalysisStats::referee_back_in_time).
  bool add_referee(const RefereeMessage& message);
  void add_tracked(const TrackedFrame& frame);
  void add_geometry(const GeometryPacket& geometry);
  /// Hands tracked samples to `sink` as they are taken instead of keeping them in MatchResult::tracked
  /// (memory independent of the log length when the sink writes them out).
  void set_tracked_sink(std::function<void(const TrackedSample&)> sink);
  /// The same for offside-line samples (MatchResult::offside_samples stays empty then).
  void set_offside_sink(std::function<void(const OffsideSample&)> sink);
  /// Ends the match and runs the event stages (analyze() in stages.h) on what was detected. Call once.
  MatchResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kickscope::analysis
