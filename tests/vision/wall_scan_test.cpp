// The KIKS wall scan on rendered frames of known poses against ray-cast distances to the boundary wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "kickscope/core/units.h"
#include "kickscope/vision/render.h"
#include "kickscope/vision/wall_scan.h"

namespace kickscope::vision {
namespace {

/// Distance from p along the field-frame angle a to the inner face of the boundary wall (the area is convex
/// and p inside it), and the hit point.
std::pair<double, Vec2> cast_to_wall(const Rect& w, const Vec2& p, double a) {
  const Vec2 d(std::cos(a), std::sin(a));
  double t = std::numeric_limits<double>::infinity();
  if (d.x() > 1e-12) t = std::min(t, (w.max_m.x() - p.x()) / d.x());
  if (d.x() < -1e-12) t = std::min(t, (w.min_m.x() - p.x()) / d.x());
  if (d.y() > 1e-12) t = std::min(t, (w.max_m.y() - p.y()) / d.y());
  if (d.y() < -1e-12) t = std::min(t, (w.min_m.y() - p.y()) / d.y());
  return {t, p + t * d};
}

struct ScanCase {
  Pose2 pose;
  double forward_m;
  FieldGeometry field;
};

struct ScanStats {
  double mean_rel = 0.0;
  double max_rel = 0.0;
};

ScanStats check_scans(bool subpixel) {
  const FieldGeometry b = ssl_2024::division_b();
  const FieldGeometry rcj = rcj_2024::soccer_field();
  const std::vector<ScanCase> cases{
      {{Vec2(0.0, 0.0), 1.5}, 0.0, b},   {{Vec2(2.5, 1.0), 0.4}, 0.0, b},      {{Vec2(-3.0, -1.5), -2.2}, 0.06, b},
      {{Vec2(3.5, -2.0), -1.0}, 0.0, b}, {{Vec2(-1.0, 2.0), 2.8}, 0.06, b},    {{Vec2(4.0, 0.5), 0.9}, 0.0, b},
      {{Vec2(0.0, 0.0), 0.0}, 0.0, rcj}, {{Vec2(0.4, -0.3), -1.9}, 0.03, rcj}, {{Vec2(-0.5, 0.5), 2.5}, 0.0, rcj},
  };
  const LightingNoise noise{4.0, 0.04, 3.0, 0.15, 3};
  WallScanOptions options;
  options.max_range_m = 4.5;
  options.subpixel = subpixel;
  int rays_checked = 0, rays_expected = 0, misses = 0;
  double max_rel = 0.0, sum_rel = 0.0, max_abs_m = 0.0;
  uint64_t frame = 0;
  for (const ScanCase& c : cases) {
    Scene scene;
    scene.field = c.field;
    scene.style = default_style(c.field);
    Camera camera = default_camera(640, 480);
    camera.mount.forward_m = c.forward_m;
    if (c.field.kind == FieldKind::kRoboCupJunior) camera.mount.height_m = 0.2;  // taller robots, 0.22 m walls
    const RenderedFrame f = render_view(scene, camera, c.pose, noise, frame++);
    const PseudoScan scan = wall_scan(f.bgr, camera, options, 1.5);
    EXPECT_EQ(scan.rays.size(), 80u);
    EXPECT_EQ(scan.t_s, 1.5);
    EXPECT_EQ(scan.max_range_m, 4.5);
    const Rect w = c.field.wall_area();
    const double goal_half = 0.5 * c.field.goal_width_m + 0.02 + 0.05;
    for (const ScanRay& r : scan.rays) {
      const auto [truth_m, hit] = cast_to_wall(w, c.pose.pos_m, c.pose.theta_rad + r.bearing_rad);
      const bool behind_goal = std::abs(std::abs(hit.x()) - w.max_m.x()) < 1e-9 && std::abs(hit.y()) < goal_half;
      if (behind_goal) continue;
      if (truth_m < 0.9 * options.max_range_m) ++rays_expected;
      if (r.range_m <= 0.0) {
        ++misses;
        continue;
      }
      const double err = std::abs(r.range_m - truth_m);
      EXPECT_LT(err, std::max(0.03, 0.05 * truth_m))
          << "pose " << c.pose.pos_m.transpose() << " theta " << c.pose.theta_rad << " bearing " << r.bearing_rad
          << " scan " << r.range_m << " truth " << truth_m;
      max_rel = std::max(max_rel, err / truth_m);
      max_abs_m = std::max(max_abs_m, err);
      sum_rel += err / truth_m;
      ++rays_checked;
    }
  }
  EXPECT_GE(rays_checked, rays_expected * 9 / 10);
  std::printf(
      "wall scan%s over %zu rendered frames (640x480, noise): %d rays with a return, %d expected within "
      "0.9 max range, %d without return; range error mean %.2f %%, max %.2f %% (max %.3f m)\n",
      subpixel ? " (sub-pixel edge)" : " (whole-pixel edge)", cases.size(), rays_checked, rays_expected, misses,
      100.0 * sum_rel / rays_checked, 100.0 * max_rel, max_abs_m);
  return ScanStats{sum_rel / rays_checked, max_rel};
}

TEST(WallScan, RangesMatchTheRayCastWall) {
  const ScanStats whole = check_scans(false);
  const ScanStats sub = check_scans(true);
  // The sub-pixel edge helps most where one row is many centimetres of floor.
  EXPECT_LT(sub.mean_rel, whole.mean_rel);
  EXPECT_LT(sub.max_rel, whole.max_rel);
}

TEST(WallScan, ARobotInFrontReturnsItsDistanceAndBlankImagesNothing) {
  Scene scene;
  scene.field = ssl_2024::division_b();
  scene.style = default_style(scene.field);
  scene.robots.push_back(SceneRobot{Vec2(1.0, 0.0), 0.0});
  const Camera camera = default_camera(320, 240);
  const Pose2 pose{Vec2(0.0, 0.0), 0.0};
  const PseudoScan scan = wall_scan(render_view(scene, camera, pose).bgr, camera);
  // The ray straight ahead hits the robot's near side (0.91 m), not the wall 4.8 m away.
  const auto ahead = std::min_element(scan.rays.begin(), scan.rays.end(), [](const ScanRay& a, const ScanRay& b) {
    return std::abs(a.bearing_rad) < std::abs(b.bearing_rad);
  });
  EXPECT_NEAR(ahead->range_m, 0.91, 0.03);
  // An image of floor only (looking down from high above): no ray returns.
  Camera down = camera;
  down.mount.height_m = 1.0;
  down.mount.tilt_rad = deg_to_rad(80.0);
  const PseudoScan none = wall_scan(render_view(scene, down, Pose2{Vec2(-2.0, 0.0), 3.1}).bgr, down);
  ASSERT_EQ(none.rays.size(), 40u);
  for (const ScanRay& r : none.rays) EXPECT_EQ(r.range_m, 0.0);
}

}  // namespace
}  // namespace kickscope::vision
