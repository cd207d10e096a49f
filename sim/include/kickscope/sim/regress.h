// Controller regression runs (`kickscope regress`): the stored-run manifest (scenario, controller parameters,
// metrics with baselines and tolerances), the comparison of fresh metrics with the baseline, the text table,
// JUnit XML and the explicit baseline update. Format: docs/regress.md.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/sim/scenario.h"

namespace kickscope::sim {

enum class Better : uint8_t { kLower, kHigher };

/// One compared metric. A change counts as worse when it goes the wrong way by more than
/// max(abs_tol, rel_tol * |baseline|). A NaN baseline (JSON null) means "not reached" (e.g. never settled).
struct MetricSpec {
  std::string name;
  double baseline = 0.0;
  double abs_tol = 0.0;
  double rel_tol = 0.0;
  Better better = Better::kLower;
};

struct Manifest {
  std::string path;  ///< where it was read from (error messages, --update)
  std::string name;
  std::string description;
  ScenarioSpec scenario;
  firmware::ControllerConfig controller;
  std::vector<MetricSpec> metrics;
};

/// Parses a manifest; errors read "path:offset: message" for JSON syntax and "path: key: message" for content.
Result<Manifest> parse_manifest(std::string_view text, const std::string& path);
/// Reads and parses a manifest file ("path: cannot read file" when it cannot be opened).
Result<Manifest> load_manifest(const std::string& path);

enum class Verdict : uint8_t { kOk, kBetter, kWorse };
std::string_view to_string(Verdict verdict);

struct MetricResult {
  std::string name;
  double baseline = 0.0;
  double now = 0.0;
  double delta = 0.0;    ///< now - baseline (NaN when either is NaN)
  double allowed = 0.0;  ///< max(abs_tol, rel_tol * |baseline|)
  Verdict verdict = Verdict::kOk;
};

/// The outcome of one run: an error (unreadable manifest, metric the scenario does not produce) or the metrics.
struct RunResult {
  std::string path;
  std::string name;
  std::string error;  ///< non-empty: the run could not be evaluated (never a pass)
  std::vector<MetricResult> metrics;
  bool updated = false;  ///< the baseline file was rewritten (--update)
  bool regressed() const;
};

/// Compares `now` (metric values by name) with the manifest's baselines. A metric named in the manifest but
/// missing from `now` is an error "path: metrics.NAME: not produced by this scenario".
Result<std::vector<MetricResult>> compare_metrics(const Manifest& manifest, const std::map<std::string, double>& now);

/// Rewrites the baselines of the manifest at `path` with `now` (everything else in the file kept as is,
/// written to a temporary file and renamed over the original).
Status write_baselines(const std::string& path, const std::map<std::string, double>& now);

/// Table with one line per metric: run, metric, baseline, now, delta, allowed, verdict; errors on their own line.
std::string format_table(const std::vector<RunResult>& runs);

/// JUnit XML: one testsuite per run, one testcase per metric (failure when worse, error when unreadable).
std::string junit_xml(const std::vector<RunResult>& runs);

}  // namespace kickscope::sim
