// The streaming match analysis: feed it a log's packets in log order, then finish() gives the match events.
//
// Memory is bounded: the analyzer keeps about one second of ball and robot estimates, the small event
// lists, and tracked samples at the configured reduced rate. The pipeline (see analyze_events in
// match_analyzer.cpp): tracking -> touches/kicks -> possessions -> passes/shots/goals -> attack starts -> offside.
#pragma once

#include <functional>
#include <memory>

#include "kickscope/analyzer/config.h"
#include "kickscope/analyzer/events.h"
#include "kickscope/core/referee.h"
#include "kickscope/core/world.h"

namespace kickscope::analysis {

class MatchAnalyzer {
 public:
  explicit MatchAnalyzer(const AnalysisConfig& config);
  ~MatchAnalyzer();
  MatchAnalyzer(MatchAnalyzer&&) noexcept;
  MatchAnalyzer& operator=(MatchAnalyzer&&) noexcept;

  void add_detection(const DetectionFrame& frame);
  void add_referee(const RefereeMessage& message);
  void add_tracked(const TrackedFrame& frame);
  void add_geometry(const GeometryPacket& geometry);
  /// Hands tracked samples to `sink` as they are taken instead of keeping them in MatchResult::tracked
  /// (memory independent of the log length when the sink writes them out).
  void set_tracked_sink(std::function<void(const TrackedSample&)> sink);
  /// Ends the match and classifies the events. Call once.
  MatchResult finish();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kickscope::analysis
