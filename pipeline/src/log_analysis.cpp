// One log's pass through the analysis (see log_analysis.h).
#include "log_analysis.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <utility>

#include "decoding_reader.h"
#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/core/text.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/platform/trace.h"

namespace kickscope::pipeline {

namespace {

/// Seconds for a message: one decimal, or three digits and an exponent for a time far off (a bad timestamp can
/// lie 1e300 s away, and 300 digits would bury the message).
std::string seconds_text(double s) {
  return std::abs(s) < 1e9 ? format_text("%.1f", s) : format_text("%.3g", s);
}

/// The clock's problems of a finished analysis: what was skipped (a clock that went back, or single frames far
/// ahead of it, see MatchAnalyzer). The referee has a clock of its own.
void add_clock_problems(const std::string& path, const analysis::MatchResult& result,
                        std::vector<std::string>& problems) {
  // A clock that went back, or single frames far ahead of it (see MatchAnalyzer): what was skipped. The referee
  // has a clock of its own.
  const auto& st = result.stats;
  if (st.frames_back_in_time > 0) {
    problems.push_back(path + ": the log's clock went back (by up to " + seconds_text(st.largest_step_back_s) +
                       " s, first " + seconds_text(st.first_step_back_t_s - result.info.t_first_s) +
                       " s into the log): " + std::to_string(st.frames_back_in_time) +
                       " frames before the latest analysed one were skipped");
  }
  if (st.frames_far_ahead > 0) {
    problems.push_back(path + ": " + std::to_string(st.frames_far_ahead) +
                       " frames lay far ahead of the log's clock (by up to " + seconds_text(st.largest_far_ahead_s) +
                       " s, first " + seconds_text(st.first_far_ahead_t_s - result.info.t_first_s) +
                       " s into the log) and no frame after them followed: they were skipped as bad timestamps");
  }
  if (st.referee_far_ahead > 0) {
    problems.push_back(path + ": " + std::to_string(st.referee_far_ahead) +
                       " referee messages lay far ahead of the referee's clock and no message after them followed: "
                       "their content was used, their time was not");
  }
  if (st.referee_back_in_time > 0) {
    problems.push_back(path + ": the referee's clock went back: " + std::to_string(st.referee_back_in_time) +
                       " referee messages before the latest analysed one were skipped");
  }
}

}  // namespace

void connect_samples(analysis::MatchAnalyzer& analyzer, SampleTarget target, std::optional<Error>& error) {
  if (auto* writer = std::get_if<analysis::MatchWriter*>(&target)) {
    analysis::MatchWriter* w = *writer;
    analyzer.set_tracked_sink([w, &error](const analysis::TrackedSample& s) {
      if (error) return;
      if (Status st = w->add_tracked(s); !st) error = st.error();
    });
    analyzer.set_offside_sink([w, &error](const analysis::OffsideSample& o) {
      if (error) return;
      if (Status st = w->add_offside(o); !st) error = st.error();
    });
  } else if (auto* spool = std::get_if<SampleSpool*>(&target)) {
    SampleSpool* sp = *spool;
    analyzer.set_tracked_sink([sp](const analysis::TrackedSample& s) { sp->add(s); });
    analyzer.set_offside_sink([sp](const analysis::OffsideSample& o) { sp->add(o); });
  }
}

void analyze(ImportJob& job, const analysis::AnalysisConfig& config, SampleTarget samples,
             analysis::Sha256* file_digest) {
  const std::string& path = job.path;
  LogExtras* extras = job.extras.get();
  ssl_log::ReaderOptions options;
  if (file_digest != nullptr) {
    // A plain log is read on a thread of its own that also feeds the digest: the file is read once, and the
    // decoding thread takes its records from that thread's buffers without a copy.
    options.background_read = true;
    options.on_file_bytes = [file_digest](std::span<const uint8_t> bytes) { file_digest->update(bytes); };
  }
  auto reader = ssl_log::LogReader::open(path, options);
  if (!reader) {
    job.result = reader.error();
    return;
  }
  analysis::MatchAnalyzer analyzer(config);
  std::optional<Error> sink_error;
  connect_samples(analyzer, samples, sink_error);
  const bool threaded = !reader->compressed();
  DecodingReader decoded(path, std::move(*reader), config.tracking, extras != nullptr, threaded);
  // What this thread decodes itself (kTrackedRaw, and the objects of a detection the decoding thread dropped
  // on a wrong guess), and a gate fed exactly like the analyzer's own, which says when the objects are needed.
  analysis::TrackerGate gate(config.tracking);
  bool velocity_has_telemetry = false;  // VelocityCollector's rule: poses are kept after the first telemetry
  ssl_log::MessageDecoder decoder;
  VisionPacket redecoded;
  TrackedFrame tracked;
  std::vector<Problem> late_problems;
  trace("analysis started");
  bool first_batch = true;
  while (auto batch = decoded.next()) {
    if (first_batch) trace("first batch");
    first_batch = false;
    for (size_t i = 0; i < batch->used; ++i) {
      const DecodedRecord& d = batch->records[i];
      switch (d.kind) {
        case DecodedRecord::Kind::kVision: {
          const VisionPacket* v = &d.vision;
          if (v->detection) {
            const bool tracker_drives = gate.on_detection(v->detection->t_capture_s);
            const bool objects_needed = !tracker_drives || (extras != nullptr && velocity_has_telemetry);
            if (d.objects_dropped && objects_needed) {
              // The quick scan accepted the objects, so the full decode does too.
              Status st = decoder.decode_vision(d.payload, false, redecoded);
              assert(st);
              if (st) v = &redecoded;
            }
          }
          if (v->geometry) analyzer.add_geometry(*v->geometry);
          if (v->detection) analyzer.add_detection(*v->detection);
          if (v->detection && extras != nullptr) extras->velocity.add_detection(*v->detection);
          break;
        }
        case DecodedRecord::Kind::kReferee:
          // The referee statistics count what the analysis counts (not a replayed stretch of a joined log).
          if (analyzer.add_referee(d.referee) && extras != nullptr) extras->referee.add(d.referee);
          break;
        case DecodedRecord::Kind::kTelemetry:
          velocity_has_telemetry = velocity_has_telemetry || !d.telemetry.empty();
          if (extras != nullptr) extras->velocity.add_telemetry(d.telemetry);
          break;
        case DecodedRecord::Kind::kTracked:
          gate.on_tracked(d.tracked);
          analyzer.add_tracked(d.tracked);
          break;
        case DecodedRecord::Kind::kTrackedRaw:
          if (Status st = decoder.decode_tracker(d.payload, tracked); !st) {
            late_problems.push_back({d.offset, path + ":" + std::to_string(d.offset) + ": " + st.error().message});
          } else {
            gate.on_tracked(tracked);
            analyzer.add_tracked(tracked);
          }
          break;
      }
    }
    decoded.recycle(std::move(batch));
  }
  // Both lists are in log order; merged, the problems are too.
  std::vector<Problem> all;
  std::merge(decoded.problems().begin(), decoded.problems().end(), late_problems.begin(), late_problems.end(),
             std::back_inserter(all), [](const Problem& a, const Problem& b) { return a.offset < b.offset; });
  for (auto& p : all) job.problems.push_back(std::move(p.message));
  if (sink_error) throw std::runtime_error(sink_error->message);  // the database failed: an environment failure
  trace("log read");
  job.result = analyzer.finish();
  trace("analysis finished");
  add_clock_problems(path, *job.result, job.problems);
}

}  // namespace kickscope::pipeline
