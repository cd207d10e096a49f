// Floor/wall edge per image column, projected to the floor: the KIKS pseudo laser scan (KIKS 2024 TDP 3.2).
#include "kickscope/vision/wall_scan.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace kickscope::vision {

namespace {

int value(const cv::Mat& bgr, int y, int x) {
  const cv::Vec3b& p = bgr.at<cv::Vec3b>(y, x);
  return std::max({p[0], p[1], p[2]});
}

/// The edge inside the two rows b-1, b around the classified boundary b: a pixel's value (HSV V, linear in
/// the mix of black wall and floor or line) gives the floor fraction f of it between the pure references one row
/// above and below the pair, and the edge lies f(b-1) + f(b) rows above b+1. The classified b is kept when the
/// references are not clearly apart or not available.
double subpixel_edge(const cv::Mat& bgr, int x, int b) {
  if (b - 2 < 0 || b + 1 >= bgr.rows) return b;
  const double v_wall = value(bgr, b - 2, x);
  const double v_floor = value(bgr, b + 1, x);
  if (v_floor - v_wall < 30.0) return b;
  auto fraction = [&](int y) { return std::clamp((value(bgr, y, x) - v_wall) / (v_floor - v_wall), 0.0, 1.0); };
  return b + 1.0 - fraction(b - 1) - fraction(b);
}

}  // namespace

PseudoScan wall_scan(const cv::Mat& bgr, const Camera& camera, const WallScanOptions& options, double t_s) {
  const cv::Mat floor = hsv_mask(bgr, options.floor) | hsv_mask(bgr, options.line);
  const cv::Mat wall = hsv_mask(bgr, options.wall);
  const int rows = bgr.rows;
  const int cols = bgr.cols;
  const int step = std::max(1, options.column_step_px);
  const int confirm = std::max(1, options.confirm_px);

  // Edge row per column (v of the boundary between the last wall row and the first floor row), or -1.
  std::vector<double> edge(static_cast<size_t>(cols), -1.0);
  for (int x = 0; x < cols; ++x) {
    for (int y = rows - 1 - confirm; y >= confirm - 1; --y) {
      bool ok = true;
      for (int k = 0; k < confirm && ok; ++k) {
        ok = wall.at<uint8_t>(y - k, x) != 0 && floor.at<uint8_t>(y + 1 + k, x) != 0;
      }
      if (ok) {
        const int b = y + 1;
        edge[static_cast<size_t>(x)] = options.subpixel ? subpixel_edge(bgr, x, b) : b;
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
      const double v = edge[static_cast<size_t>(x)];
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
