// The colour-beacon pipeline of the thesis (docs/sources.md, sections 3.2.1-3.2.2): BGR -> HSV, in-range mask,
// optional morphology, external contours, the largest contour area above a minimum, its bounding-box centre,
// and the bearing of that centre from the camera model.
#pragma once

#include <opencv2/core.hpp>

#include "kickscope/vision/camera.h"
#include "kickscope/vision/color.h"

namespace kickscope::vision {

/// Inclusive HSV bounds (cv::inRange). When lower.h > upper.h the hue range wraps through 179/0 (red): hues
/// >= lower.h or <= upper.h are kept. Saturation and value bounds never wrap.
struct HsvRange {
  HsvColor lower;
  HsvColor upper;
};

/// Checks that saturation and value bounds are ordered. Error: "<what>: lower saturation 200 is above upper
/// 100" (and "value").
Status validate(const HsvRange& range, std::string_view what);

struct BlobOptions {
  /// The thesis's `max_area` start value: a contour is taken only when its area (cv::contourArea, the polygon
  /// area of the outline through the boundary pixel centres) is strictly above this. Pixels squared.
  double min_area_px = 0.0;
  /// Side of the square kernel of a morphological opening then closing of the mask; 0 or 1: none.
  int morphology_px = 0;
};

struct BlobDetection {
  bool found = false;
  double cx_px = 0.0;  ///< bounding-box centre x + w/2 (continuous pixel coordinates, camera.h)
  double cy_px = 0.0;  ///< y + h/2
  double area_px = 0.0;
  cv::Rect bbox;
  double bearing_rad = 0.0;  ///< pixel_bearing_rad of the centre
};

/// CV_8UC1 mask (255 = in range) of a CV_8UC3 BGR image.
cv::Mat hsv_mask(const cv::Mat& bgr, const HsvRange& range);

/// Runs the pipeline on one BGR image. The camera gives the bearing; its resolution need not match the image's
/// (the intrinsics are used as they are).
BlobDetection find_beacon(const cv::Mat& bgr, const HsvRange& range, const BlobOptions& options, const Camera& camera);

}  // namespace kickscope::vision
