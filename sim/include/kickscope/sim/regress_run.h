// One regression run end to end: manifest -> scenario in the simulator with the current firmware controller ->
// scenario metrics plus the velocity-tracking metrics of analyzer/velocity.h -> comparison with the baseline.
//
// Header-only because kickscope_sim does not link kickscope_analyzer (sim/CMakeLists.txt); every user of this
// header (the kickscope command, tests) must link kickscope_analyzer.
#pragma once

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "kickscope/analyzer/velocity.h"
#include "kickscope/sim/regress.h"
#include "kickscope/sim/scenario.h"

namespace kickscope::sim {

/// Adds, per axis A in {forward, left, angular} (unit suffix mps, or radps for angular): vel_rmse_A, vel_max_error_A
/// (command as sent vs. true local velocity), vel_rmse_aligned_A (the same with the command delayed by the
/// latency: the controller's tracking without the link delay), latency_A_s (NaN when the command does not vary), and
/// over the command's step/ramp segments of that axis the worst overshoot_A (fraction of the step), rise_A_s and
/// settling_A_s (NaN when the axis has no segment or one never settles). Options: analysis::VelocityOptions defaults.
inline void add_velocity_metrics(const ScenarioTrace& trace, std::map<std::string, double>& metrics) {
  const auto convert = [](const std::vector<VelocitySample>& in) {
    std::vector<analysis::LocalVelocitySample> out;
    out.reserve(in.size());
    for (const VelocitySample& s : in) out.push_back({s.t_s, s.vel});
    return out;
  };
  const auto reference = convert(trace.command);
  const auto measured = convert(trace.truth);
  const analysis::TrackingReport report = analysis::track_velocity(reference, measured);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  for (analysis::Axis axis : analysis::kAxes) {
    const std::string a(analysis::to_string(axis));
    const std::string unit = axis == analysis::Axis::kAngular ? "_radps" : "_mps";
    const analysis::AxisMetrics& m = report.axes[static_cast<size_t>(axis)];
    metrics["vel_rmse_" + a + unit] = m.rmse;
    metrics["vel_rmse_aligned_" + a + unit] = m.rmse_aligned;
    metrics["vel_max_error_" + a + unit] = m.max_abs_error;
    metrics["latency_" + a + "_s"] = m.latency_s;
    double overshoot = kNaN, rise = kNaN, settling = kNaN;
    bool any = false, unsettled = false;
    for (const analysis::StepSegment& seg : report.segments) {
      if (seg.axis != axis) continue;
      if (!any) overshoot = rise = settling = 0.0;
      any = true;
      overshoot = std::max(overshoot, seg.overshoot);
      if (!std::isnan(seg.rise_time_s)) rise = std::max(rise, seg.rise_time_s);
      if (std::isnan(seg.settling_time_s))
        unsettled = true;
      else
        settling = std::max(settling, seg.settling_time_s);
    }
    metrics["overshoot_" + a] = overshoot;
    metrics["rise_" + a + "_s"] = rise;
    metrics["settling_" + a + "_s"] = unsettled ? kNaN : settling;
  }
}

/// For a real-log run: the recorded local velocity (analysis::local_velocity_from_poses over 0.05 s) as the
/// reference, the simulated true local velocity as the measurement: vs_recorded_rmse_A and vs_recorded_latency_A_s
/// (the simulated robot behind the real one when positive).
inline void add_recorded_metrics(const ScenarioSpec& spec, const ScenarioTrace& trace,
                                 std::map<std::string, double>& metrics) {
  if (spec.recorded_poses.empty()) return;
  std::vector<analysis::PoseSample> poses;
  for (const PoseTrace& p : spec.recorded_poses) poses.push_back({p.t_s, p.pos_m, p.theta_rad});
  const auto recorded = analysis::local_velocity_from_poses(poses, 0.05);
  std::vector<analysis::LocalVelocitySample> simulated;
  for (const VelocitySample& s : trace.truth) simulated.push_back({s.t_s, s.vel});
  analysis::VelocityOptions options;
  options.max_gap_s = 0.2;  // vision frames of the real log come irregularly
  const analysis::TrackingReport report = analysis::track_velocity(recorded, simulated, options);
  for (analysis::Axis axis : analysis::kAxes) {
    const std::string a(analysis::to_string(axis));
    const std::string unit = axis == analysis::Axis::kAngular ? "_radps" : "_mps";
    metrics["vs_recorded_rmse_" + a + unit] = report.axes[static_cast<size_t>(axis)].rmse;
    metrics["vs_recorded_latency_" + a + "_s"] = report.axes[static_cast<size_t>(axis)].latency_s;
  }
}

/// Runs the manifest's scenario with its controller and returns every metric the run produces.
inline std::map<std::string, double> measure_run(const Manifest& manifest) {
  ScenarioTrace trace = run_scenario(manifest.scenario, manifest.controller);
  std::map<std::string, double> metrics = std::move(trace.metrics);
  add_velocity_metrics(trace, metrics);
  add_recorded_metrics(manifest.scenario, trace, metrics);
  return metrics;
}

/// Evaluates an already loaded manifest against its baseline.
inline RunResult evaluate_run(const Manifest& manifest) {
  RunResult run;
  run.path = manifest.path;
  run.name = manifest.name;
  auto compared = compare_metrics(manifest, measure_run(manifest));
  if (!compared) {
    run.error = compared.error().message;
  } else {
    run.metrics = std::move(*compared);
  }
  return run;
}

/// Loads and evaluates the run file at `path`; with `update` the baselines are rewritten with the fresh values
/// afterwards (the returned comparison is still against the old baseline). Errors end up in RunResult::error.
inline RunResult regress_run(const std::string& path, bool update) {
  auto manifest = load_manifest(path);
  if (!manifest) {
    RunResult run;
    run.path = path;
    run.error = manifest.error().message;
    return run;
  }
  const std::map<std::string, double> now = measure_run(*manifest);
  RunResult run;
  run.path = path;
  run.name = manifest->name;
  auto compared = compare_metrics(*manifest, now);
  if (!compared) {
    run.error = compared.error().message;
    return run;
  }
  run.metrics = std::move(*compared);
  if (update) {
    const Status st = write_baselines(path, now);
    if (!st) {
      run.error = st.error().message;
      return run;
    }
    run.updated = true;
  }
  return run;
}

}  // namespace kickscope::sim
