// Wall detection on a robot's camera image into a pseudo laser scan (KIKS 2024 TDP section 3.2, docs/sources.md):
// the SSL floor is green and the boundary wall black, so the floor/wall edge in each image column, projected
// onto the floor with the camera model, is the wall's distance along that column's bearing.
#pragma once

#include <opencv2/core.hpp>

#include "kickscope/vision/beacon.h"
#include "kickscope/vision/camera.h"
#include "kickscope/vision/pseudo_scan.h"

namespace kickscope::vision {

struct WallScanOptions {
  HsvRange floor{{35, 60, 40}, {85, 255, 255}};  ///< green carpet
  /// Field lines lie on the floor: a wall edge right above a line is still the floor/wall edge (far walls are
  /// only a pixel or less behind the touch line).
  HsvRange line{{0, 0, 215}, {179, 40, 255}};
  HsvRange wall{{0, 0, 0}, {179, 255, 70}};  ///< black wall (dark: any hue, low value)
  int column_step_px = 8;                    ///< image columns per ray
  /// The edge needs this many wall pixels at and above it and this many floor pixels below it in the column.
  int confirm_px = 2;
  double max_range_m = 6.0;
  /// Refine the edge to a fraction of a row from the pixel values across it (camera pixels average the light
  /// over their area, so the pixel the edge runs through is a mix of wall and floor).
  bool subpixel = true;
};

/// One ray per group of `column_step_px` columns, left to right (bearings decreasing). In each column the
/// lowest wall pixel directly above floor (or line) pixels gives the edge row v (the boundary between the two pixel
/// rows); pixel_to_floor of (column centre, v) is the wall's foot in the robot frame. The ray takes the column of
/// median range among the group's columns with an edge (at least half of them must have one), and its
/// bearing/range from the robot's centre; otherwise range 0 with the bearing of the group's centre column on
/// the principal row. Anything dark standing on the floor (robot bodies) returns like the wall.
PseudoScan wall_scan(const cv::Mat& bgr, const Camera& camera, const WallScanOptions& options = {}, double t_s = 0.0);

}  // namespace kickscope::vision
