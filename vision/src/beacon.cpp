// The indoor-navigation thesis's HSV beacon tracker (section 3.2; docs/sources.md) with OpenCV imgproc.
#include "kickscope/vision/beacon.h"

#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

namespace kickscope::vision {

Status validate(const HsvRange& range, std::string_view what) {
  const std::string w(what);
  if (range.lower.s > range.upper.s) {
    return Error{w + ": lower saturation " + std::to_string(range.lower.s) + " is above upper " +
                 std::to_string(range.upper.s)};
  }
  if (range.lower.v > range.upper.v) {
    return Error{w + ": lower value " + std::to_string(range.lower.v) + " is above upper " +
                 std::to_string(range.upper.v)};
  }
  return Ok{};
}

cv::Mat hsv_mask(const cv::Mat& bgr, const HsvRange& range) {
  CV_Assert(bgr.type() == CV_8UC3);
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const HsvColor& lo = range.lower;
  const HsvColor& hi = range.upper;
  cv::Mat mask;
  if (lo.h <= hi.h) {
    cv::inRange(hsv, cv::Scalar(lo.h, lo.s, lo.v), cv::Scalar(hi.h, hi.s, hi.v), mask);
  } else {
    cv::Mat upper_part;
    cv::inRange(hsv, cv::Scalar(lo.h, lo.s, lo.v), cv::Scalar(179, hi.s, hi.v), upper_part);
    cv::inRange(hsv, cv::Scalar(0, lo.s, lo.v), cv::Scalar(hi.h, hi.s, hi.v), mask);
    mask |= upper_part;
  }
  return mask;
}

BlobDetection find_beacon(const cv::Mat& bgr, const HsvRange& range, const BlobOptions& options, const Camera& camera) {
  cv::Mat mask = hsv_mask(bgr, range);
  if (options.morphology_px > 1) {
    const cv::Mat kernel =
        cv::getStructuringElement(cv::MORPH_RECT, cv::Size(options.morphology_px, options.morphology_px));
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, kernel);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
  }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  // As in the thesis (section 3.2.2): max_area starts at the minimum; a contour wins when its area is strictly larger.
  double max_area = options.min_area_px;
  const std::vector<cv::Point>* largest = nullptr;
  for (const auto& c : contours) {
    const double area = cv::contourArea(c);
    if (area > max_area) {
      max_area = area;
      largest = &c;
    }
  }
  BlobDetection d;
  if (largest == nullptr) return d;
  d.found = true;
  d.area_px = max_area;
  d.bbox = cv::boundingRect(*largest);
  d.cx_px = d.bbox.x + 0.5 * d.bbox.width;
  d.cy_px = d.bbox.y + 0.5 * d.bbox.height;
  d.bearing_rad = pixel_bearing_rad(camera, Vec2(d.cx_px, d.cy_px));
  return d;
}

}  // namespace kickscope::vision
