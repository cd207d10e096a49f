// One controller regression run end to end (see regress_run.h).
#include "kickscope/evaluation/regress_run.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "kickscope/analyzer/velocity.h"

namespace kickscope::evaluation {

void add_velocity_metrics(const sim::ScenarioTrace& trace, std::map<std::string, double>& metrics) {
  const auto convert = [](const std::vector<sim::VelocitySample>& in) {
    std::vector<analysis::LocalVelocitySample> out;
    out.reserve(in.size());
    for (const sim::VelocitySample& s : in) out.push_back({s.t_s, s.vel});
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

void add_recorded_metrics(const sim::ScenarioSpec& spec, const sim::ScenarioTrace& trace,
                          std::map<std::string, double>& metrics) {
  if (spec.recorded_poses.empty()) return;
  std::vector<analysis::PoseSample> poses;
  for (const sim::PoseTrace& p : spec.recorded_poses) poses.push_back({p.t_s, p.pos_m, p.theta_rad});
  const auto recorded = analysis::local_velocity_from_poses(poses, 0.05);
  std::vector<analysis::LocalVelocitySample> simulated;
  for (const sim::VelocitySample& s : trace.truth) simulated.push_back({s.t_s, s.vel});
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

std::map<std::string, double> measure_run(const sim::Manifest& manifest) {
  sim::ScenarioTrace trace = sim::run_scenario(manifest.scenario, manifest.controller);
  std::map<std::string, double> metrics = std::move(trace.metrics);
  add_velocity_metrics(trace, metrics);
  add_recorded_metrics(manifest.scenario, trace, metrics);
  return metrics;
}

sim::RunResult evaluate_run(const sim::Manifest& manifest) {
  sim::RunResult run;
  run.path = manifest.path;
  run.name = manifest.name;
  auto compared = sim::compare_metrics(manifest, measure_run(manifest));
  if (!compared) {
    run.error = compared.error().message;
  } else {
    run.metrics = std::move(*compared);
  }
  return run;
}

sim::RunResult regress_run(const std::string& path, bool update) {
  auto manifest = sim::load_manifest(path);
  if (!manifest) {
    sim::RunResult run;
    run.path = path;
    run.error = manifest.error().message;
    return run;
  }
  const std::map<std::string, double> now = measure_run(*manifest);
  sim::RunResult run;
  run.path = path;
  run.name = manifest->name;
  auto compared = sim::compare_metrics(*manifest, now);
  if (!compared) {
    run.error = compared.error().message;
    return run;
  }
  run.metrics = std::move(*compared);
  if (update) {
    const Status st = sim::write_baselines(path, now);
    if (!st) {
      run.error = st.error().message;
      return run;
    }
    run.updated = true;
  }
  return run;
}

}  // namespace kickscope::evaluation
