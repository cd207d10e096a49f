// One controller regression run end to end: manifest -> scenario in the simulator with the current firmware
// controller -> scenario metrics plus the velocity-tracking metrics of analyzer/velocity.h -> comparison with the
// baseline (format and metrics: docs/regress.md).
#pragma once

#include <map>
#include <string>

#include "kickscope/sim/regress.h"
#include "kickscope/sim/scenario.h"

namespace kickscope::evaluation {

/// Adds, per axis A in {forward, left, angular} (unit suffix mps, or radps for angular): vel_rmse_A, vel_max_error_A
/// (command as sent vs. true local velocity), vel_rmse_aligned_A (the same with the command delayed by the
/// latency: the controller's tracking without the link delay), latency_A_s (NaN when the command does not vary), and
/// over the command's step/ramp segments of that axis the worst overshoot_A (fraction of the step), rise_A_s and
/// settling_A_s (NaN when the axis has no segment or one never settles). Options: analysis::VelocityOptions defaults.
void add_velocity_metrics(const sim::ScenarioTrace& trace, std::map<std::string, double>& metrics);

/// For a real-log run: the recorded local velocity (analysis::local_velocity_from_poses over 0.05 s) as the
/// reference, the simulated true local velocity as the measurement: vs_recorded_rmse_A and vs_recorded_latency_A_s
/// (the simulated robot behind the real one when positive). Nothing for a run without recorded poses.
void add_recorded_metrics(const sim::ScenarioSpec& spec, const sim::ScenarioTrace& trace,
                          std::map<std::string, double>& metrics);

/// Runs the manifest's scenario with its controller and returns every metric the run produces.
std::map<std::string, double> measure_run(const sim::Manifest& manifest);

/// Evaluates an already loaded manifest against its baseline.
sim::RunResult evaluate_run(const sim::Manifest& manifest);

/// Loads and evaluates the run file at `path`; with `update` the baselines are rewritten with the fresh values
/// afterwards (the returned comparison is still against the old baseline). Errors end up in RunResult::error.
sim::RunResult regress_run(const std::string& path, bool update);

}  // namespace kickscope::evaluation
