// Tracking data from CSV files (timestamped ball and robot positions) converted to detection frames, with a
// small column mapping; defaults read the RobôCIn exports (kickEventN_raw_ball.csv / _raw_robots.csv).
#pragma once

#include <string>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/core/world.h"

namespace kickscope::csv {

/// Header names of the columns used; an empty name means "not in the file".
struct CsvColumns {
  std::string time = "timestamp";
  std::string x = "position_x";
  std::string y = "position_y";
  std::string team = "team";               ///< robots
  std::string id = "robot_id";             ///< robots
  std::string orientation = "position_w";  ///< robots, radians; optional
  std::string confidence;                  ///< optional, 0..1 (default 1)
  std::string camera;                      ///< optional camera id (default 0)
};

struct CsvOptions {
  CsvColumns ball;
  CsvColumns robots;
  double length_to_m = 0.001;                  ///< the files' length unit in metres (RobôCIn: millimetres)
  double time_to_s = 1.0;                      ///< the files' time unit in seconds
  std::string yellow_label = "robots_yellow";  ///< value of the team column for yellow robots
  std::string blue_label = "robots_blue";
};

/// Reads a ball file (one row per detection) and, unless `robots_path` is empty, a robot file (one row per
/// robot and time), and merges rows with the same time and camera into detection frames, in time order.
/// Errors: "path:line: message" (a missing column names line 1).
Result<std::vector<DetectionFrame>> read_tracking_csv(const std::string& ball_path, const std::string& robots_path,
                                                      const CsvOptions& options = {});

}  // namespace kickscope::csv
