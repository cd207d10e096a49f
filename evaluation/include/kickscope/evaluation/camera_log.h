// What one robot's own camera sees over a log (the `camera` command): the scene at the robot and ball positions
// of the log's vision frames, rendered by vision/render.h as numbered PNGs plus frames.csv with the true target
// pixels, for testing the vision pipeline against known answers (docs/vision.md).
#pragma once

#include <compare>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/core/result.h"
#include "kickscope/core/world.h"
#include "kickscope/vision/camera.h"
#include "kickscope/vision/render.h"

namespace kickscope::evaluation {

/// A robot of the log: team colour and id.
struct RobotKey {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  auto operator<=>(const RobotKey&) const = default;
};

/// "yellow:ID" or "blue:ID" (ID: one to three digits); nothing for anything else.
std::optional<RobotKey> parse_robot(std::string_view text);

/// "x,y,w,h,colour": position and size in metres, then a colour as vision::parse_colour takes it. Errors:
/// "--beacon: expected x,y,w,h,colour (metres, then a colour), got '<text>'", "--beacon: width and height must be
/// positive, got '<text>'" and parse_colour's.
Result<vision::Beacon> parse_beacon(std::string_view text);

struct CameraLogSpec {
  std::string log_path;
  RobotKey robot;                       ///< whose camera
  std::string out_dir;                  ///< created; frame_NNNNNN.png and frames.csv
  int every = 6;                        ///< render every Nth reference-camera frame in which the robot is seen
  std::optional<FieldGeometry> field;   ///< instead of the log's geometry packet
  std::vector<vision::Beacon> beacons;  ///< on the walls
  vision::Camera camera;
  vision::LightingNoise noise;
  int max_frames = 0;          ///< stop after this many frames (0: no limit)
  double from_s = 0.0;         ///< start this long after the log's first detection frame
  std::optional<double> to_s;  ///< stop this long after the log's first detection frame
};

/// What render_camera_log did.
struct CameraLogRun {
  /// The run stopped: the log could not be opened (`unreadable_log`) or an output file could not be written.
  std::optional<Error> error;
  bool unreadable_log = false;
  /// Undecodable records ("path:offset: message") and a read error of the log; the frames cover the rest.
  std::vector<std::string> problems;
  bool have_field = false;  ///< a field was given or the log had a geometry packet
  int64_t ticks = 0;        ///< frames of the reference camera (the first in the log) in the time window
  int64_t seen = 0;         ///< of those, frames in which the robot was seen
  int64_t written = 0;      ///< frames rendered and written
  std::optional<uint32_t> reference_camera;
};

/// Renders the robot's view at every `every`-th reference-camera frame in which it is seen (the scene merges the
/// latest detections of every camera; objects not seen for 0.1 s are left out) and writes the PNGs and
/// frames.csv (frame, t_s, file, robot pose, ball position, then visible/u/v of the ball and of each beacon).
CameraLogRun render_camera_log(const CameraLogSpec& spec);

}  // namespace kickscope::evaluation
