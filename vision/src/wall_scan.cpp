// Floor/wall edge per image column, projected to the floor: the KIKS pseudo laser scan (seeds/002 3.2).
#include "kickscope/vision/wall_scan.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace kickscope::vision {

PseudoScan wall_scan(const cv::Mat& bgr, const Camera& camera, const WallScanOptions& options, double t_s) {
  const cv::Mat floor = hsv_mask(bgr, options.floor) | hsv_mask(bgr, options.line);
  const cv::Mat wall = hsv_mask(bgr, options.wall);
  const int rows = bgr.rows;
  const int cols = bgr.cols;
  const int step = std::max(1, options.column_step_px);
  const int confirm = std::max(1, options.confirm_px);

  // Edge row per column (v of the boundary), or -1.
  std::vector<int> edge(static_cast<size_t>(cols), -1);
  for (int x = 0; x < cols; ++x) {
    for (int y = rows - 1 - confirm; y >= confirm - 1; --y) {
      bool ok = true;
      for (int k = 0; k < confirm && ok; ++k) {
        ok = wall.at<uint8_t>(y - k, x) != 0 && floor.at<uint8_t>(y + 1 + k, x) != 0;
      }
      if (ok) {
        edge[static_cast<size_t>(x)] = y + 1;
        break;
      }
    }
  }

  PseudoScan scan;
  scan.t_s = t_s;
  scan.max_range_m = options.max_range_m;
  struct Hit {
    double range_m;
    double bearing_rad;
  };
  std::vector<Hit> hits;
  for (int x0 = 0; x0 < cols; x0 += step) {
    const int x1 = std::min(cols, x0 + step);
    hits.clear();
    for (int x = x0; x < x1; ++x) {
      const int v = edge[static_cast<size_t>(x)];
      if (v < 0) continue;
      const auto p = pixel_to_floor(camera, Vec2(x + 0.5, v));
      if (!p) continue;
      hits.push_back(Hit{p->norm(), std::atan2(p->y(), p->x())});
    }
    ScanRay ray;
    if (2 * hits.size() >= static_cast<size_t>(x1 - x0)) {
      auto mid = hits.begin() + static_cast<std::ptrdiff_t>(hits.size() / 2);
      std::nth_element(hits.begin(), mid, hits.end(), [](const Hit& a, const Hit& b) { return a.range_m < b.range_m; });
      ray.bearing_rad = mid->bearing_rad;
      ray.range_m = mid->range_m <= options.max_range_m ? mid->range_m : 0.0;
    } else {
      ray.bearing_rad = pixel_bearing_rad(camera, Vec2(0.5 * (x0 + x1), camera.intrinsics.cy_px));
    }
    scan.rays.push_back(ray);
  }
  return scan;
}

}  // namespace kickscope::vision
