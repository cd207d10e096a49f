// What a dataset's commands say about themselves: which team's robots they drive and in which frame their
// velocities are given (neither is in RobôCIn's files), decided from how the robots moved after them.
#pragma once

#include <cstddef>
#include <string>

#include "kickscope/importers/csv_dataset.h"

namespace kickscope::pipeline {

struct CommandEvidence {
  size_t commands = 0;  ///< commands of a moving robot with vision on both sides (the samples used)
  double lag_s = 0.0;   ///< the delay from command to motion that fitted best
  /// Correlation of the commanded speed with the speed vision saw of the robot with the same id, per colour.
  double speed_corr_yellow = 0.0, speed_corr_blue = 0.0;
  TeamColor ally = TeamColor::kYellow;
  /// RMS difference (m/s) between the vision velocity and the command read in the robot frame (rotated by the
  /// robot's heading) or in the field frame, for the ally's robots.
  double rmse_robot_mps = 0.0, rmse_field_mps = 0.0;
  csv::CommandFrame frame = csv::CommandFrame::kRobot;
  bool decided = false;  ///< enough samples and a clear difference; otherwise the dataset's defaults stand
  /// One line for the user: what was decided, from what.
  std::string text;
};

/// Reads the dataset's first `seconds` of covered time and compares its commands with the robots' motion.
CommandEvidence examine_commands(const csv::DatasetSpec& spec, double seconds = 120.0);

}  // namespace kickscope::pipeline
