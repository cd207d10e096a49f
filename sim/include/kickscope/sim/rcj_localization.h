// Localisation accuracy of the robots' own pose estimates (telemetry record 10100, est_x/est_y) against the
// simulator's true poses (truth file "robot_poses" lines) or, without a truth file, the log's vision detections:
// mean absolute deviation in x and in y (the indoor-navigation thesis's metric, docs/sources.md), split by whether
// another robot is near.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/core/world.h"

namespace kickscope::sim {

/// Sums of absolute deviations over a set of samples.
struct DeviationStats {
  uint64_t samples = 0;
  double sum_abs_x_m = 0.0;
  double sum_abs_y_m = 0.0;
  double sum_abs_heading_rad = 0.0;
  void add(double dx_m, double dy_m, double dheading_rad);
  void add(const DeviationStats& o);
  /// Mean absolute deviations (cm, cm, degrees); nullopt without samples.
  std::optional<double> mad_x_cm() const;
  std::optional<double> mad_y_cm() const;
  std::optional<double> mad_heading_deg() const;
};

struct RobotLocalization {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  DeviationStats near;       ///< another robot's centre within near_m
  DeviationStats alone;      ///< no robot that near
  uint64_t no_estimate = 0;  ///< telemetry samples without a pose estimate
  uint64_t unmatched = 0;    ///< estimates without a reference pose at their time
};

struct LocalizationReport {
  std::string log_path;
  std::optional<std::string> truth_path;  ///< the reference: truth when set, else the log's vision
  double near_m = 0.3;
  std::vector<RobotLocalization> robots;  ///< yellow before blue, by id
  DeviationStats near;                    ///< all robots
  DeviationStats alone;
  /// Non-fatal input problems ("path:offset: what" / "path:line: what"), in reading order.
  std::vector<std::string> problems;
};

/// Reads the log (and the truth file) and measures. Errors (the input cannot be read at all: missing file, not
/// an SSL log): "path:offset: what" / "path: what". Bad records and truth lines are skipped and listed in
/// `problems`, as is a log without any pose estimate.
Result<LocalizationReport> measure_localization(const std::string& log_path,
                                                const std::optional<std::string>& truth_path, double near_m = 0.3);

/// The report as a text table (cm) and as JSON.
std::string format_localization(const LocalizationReport& report);
std::string localization_json(const LocalizationReport& report);

}  // namespace kickscope::sim
