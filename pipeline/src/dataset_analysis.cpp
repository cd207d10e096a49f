// A CSV dataset's pass through the analysis: one analysis per stretch of covered time, joined into one match.
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dataset_evidence.h"
#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/core/field.h"
#include "log_analysis.h"

namespace kickscope::pipeline {

namespace {

/// Appends `part`, the analysis of a later stretch of time, to `into`: events in time order, the indices between
/// them (a pass's kick, an attack start's possession) moved by what `into` held.
void append(analysis::MatchResult& into, analysis::MatchResult&& part, bool first) {
  if (first) {
    into = std::move(part);
    return;
  }
  const size_t kicks = into.kicks.size(), possessions = into.possessions.size();
  into.info.t_last_s = part.info.t_last_s;
  into.info.yellow_score = std::max(into.info.yellow_score, part.info.yellow_score);
  into.info.blue_score = std::max(into.info.blue_score, part.info.blue_score);
  auto& s = into.stats;
  const auto& p = part.stats;
  s.detection_frames += p.detection_frames;
  s.referee_messages += p.referee_messages;
  s.tracked_frames += p.tracked_frames;
  s.ball_estimates += p.ball_estimates;
  s.ball_candidates_rejected += p.ball_candidates_rejected;
  if (s.frames_back_in_time == 0) s.first_step_back_t_s = p.first_step_back_t_s;
  s.frames_back_in_time += p.frames_back_in_time;
  s.largest_step_back_s = std::max(s.largest_step_back_s, p.largest_step_back_s);
  s.referee_back_in_time += p.referee_back_in_time;
  if (s.frames_far_ahead == 0) s.first_far_ahead_t_s = p.first_far_ahead_t_s;
  s.frames_far_ahead += p.frames_far_ahead;
  s.largest_far_ahead_s = std::max(s.largest_far_ahead_s, p.largest_far_ahead_s);
  s.referee_far_ahead += p.referee_far_ahead;
  const auto move_all = [](auto& to, auto& from) {
    to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  };
  for (auto& x : part.passes) x.kick += kicks;
  for (auto& x : part.shots) x.kick += kicks;
  for (auto& x : part.goals) {
    if (x.kick) *x.kick += kicks;
  }
  for (auto& x : part.attack_starts) x.possession += possessions;
  move_all(into.kicks, part.kicks);
  move_all(into.touches, part.touches);
  move_all(into.possessions, part.possessions);
  move_all(into.passes, part.passes);
  move_all(into.shots, part.shots);
  move_all(into.goals, part.goals);
  move_all(into.attack_starts, part.attack_starts);
  move_all(into.offside_samples, part.offside_samples);
  move_all(into.commands, part.commands);
  move_all(into.game_events, part.game_events);
  move_all(into.tracked, part.tracked);
}

/// A command as the velocity tracking reads it: telemetry with the command only (no firmware estimate).
RobotTelemetry as_telemetry(const RobotCommand& c) {
  RobotTelemetry t;
  t.t_s = c.t_s;
  t.team = c.team;
  t.id = c.robot_id;
  t.cmd_local_vel = c.vel_local;
  t.cmd_kick_speed_mps = c.kick_speed_mps;
  t.cmd_chip = c.chip;
  return t;
}

}  // namespace

void analyze_dataset(ImportJob& job, const analysis::AnalysisConfig& base, SampleTarget samples) {
  csv::DatasetSpec& spec = *job.dataset;
  if (spec.ally_from_data || spec.frame_from_data) {
    const CommandEvidence e = examine_commands(spec);
    spec.ally = e.ally;
    spec.command_frame = e.frame;
    job.notes.push_back(job.path + ": " + e.text);
  }
  auto reader = csv::DatasetReader::open(spec);
  if (!reader) {
    job.result = reader.error();
    return;
  }
  job.dataset_files = reader->files();
  analysis::AnalysisConfig config = base;
  // The field until a geometry packet says otherwise: a dataset has none.
  config.field = spec.division == FieldKind::kSslDivisionB ? ssl_2024::division_b() : ssl_2024::division_a();
  LogExtras* extras = job.extras.get();
  std::optional<Error> sink_error;
  std::unique_ptr<analysis::MatchAnalyzer> analyzer;
  analysis::MatchResult result;
  bool first = true;
  const auto start_stretch = [&] {
    analyzer = std::make_unique<analysis::MatchAnalyzer>(config);
    connect_samples(*analyzer, samples, sink_error);
  };
  const auto end_stretch = [&] {
    append(result, analyzer->finish(), first);
    first = false;
  };
  start_stretch();
  csv::DatasetRecord r;
  while (reader->next(r)) {
    switch (r.kind) {
      case csv::DatasetRecord::Kind::kGap:
        end_stretch();
        start_stretch();
        if (extras != nullptr) extras->referee.gap(r.gap_from_s, r.t_s);
        break;
      case csv::DatasetRecord::Kind::kDetection:
        analyzer->add_detection(r.frame);
        if (extras != nullptr) extras->velocity.add_detection(r.frame);
        break;
      case csv::DatasetRecord::Kind::kReferee:
        if (analyzer->add_referee(r.referee) && extras != nullptr) extras->referee.add(r.referee);
        break;
      case csv::DatasetRecord::Kind::kCommand:
        job.commands.add(r.command);
        if (extras != nullptr) {
          const RobotTelemetry t = as_telemetry(r.command);
          extras->velocity.add_telemetry(std::span<const RobotTelemetry>(&t, 1));
        }
        break;
    }
  }
  end_stretch();
  for (auto& p : reader->problems()) job.problems.push_back(std::move(p));
  if (sink_error) throw std::runtime_error(sink_error->message);  // the database failed: an environment failure
  if (result.info.yellow_name.empty()) result.info.yellow_name = spec.yellow_name.empty() ? "Yellow" : spec.yellow_name;
  if (result.info.blue_name.empty()) result.info.blue_name = spec.blue_name.empty() ? "Blue" : spec.blue_name;
  job.result = std::move(result);
}

}  // namespace kickscope::pipeline
