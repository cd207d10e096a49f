// The vision pipeline over image files (the `vision` command): the colour-beacon detection (HSV mask, largest
// contour, bearing) or the wall pseudo laser scan per frame, one record per frame as text, JSON or CSV, and the
// found targets as a ball tracking CSV that the importers read (docs/vision.md).
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "kickscope/core/result.h"
#include "kickscope/vision/beacon.h"
#include "kickscope/vision/camera.h"
#include "kickscope/vision/wall_scan.h"

namespace kickscope::evaluation {

enum class FrameFormat : uint8_t {
  kText,  ///< "FILE: found cx=... cy=... area=... bearing_deg=..." / "FILE: not found"; scan: "FILE: deg/m ..."
  kJson,  ///< one JSON object per frame
  kCsv,   ///< a header, then one row per frame (scan: per ray)
};

struct VisionFramesSpec {
  std::vector<std::string> files;  ///< PNG or JPEG images, in frame order
  bool scan = false;               ///< the wall scan instead of the beacon detection
  vision::HsvRange range;          ///< beacon colour
  vision::BlobOptions blob;
  vision::WallScanOptions scan_options;
  /// The camera: horizontal field of view and tilt in degrees, height above the floor; the image size is each
  /// file's own.
  double hfov_deg = vision::kDefaultHfovDeg;
  double tilt_deg = vision::kDefaultTiltDeg;
  double cam_height_m = vision::kDefaultCameraHeightM;
  FrameFormat format = FrameFormat::kText;
  /// Non-empty (beacon mode): the found targets as "timestamp,position_x,position_y,file,bearing_deg" (s, mm).
  std::string out_csv;
  /// Non-empty: frames.csv of the `camera` command, giving each frame's time and robot pose so that out_csv is in
  /// the field frame (by file name); else the robot frame and frame index / fps as the time.
  std::string poses_path;
  double fps = 60.0;
  double target_height_m = 0.0215;  ///< height of the target's centre above the floor (placing it for out_csv)
};

/// What run_vision_frames did.
struct VisionFramesRun {
  /// The run stopped: the poses file could not be read (`unreadable_input`) or out_csv could not be written.
  std::optional<Error> error;
  bool unreadable_input = false;
  /// Some frame was unreadable or had no pose; the others were processed.
  bool frame_problems = false;
};

/// Runs the pipeline over every file, writing the records to `out` and one line per problem to `err` ("FILE: what
/// was wrong"; a target above the horizon is reported but is no problem).
VisionFramesRun run_vision_frames(const VisionFramesSpec& spec, std::ostream& out, std::ostream& err);

}  // namespace kickscope::evaluation
