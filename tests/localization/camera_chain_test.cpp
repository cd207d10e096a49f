// The whole local-vision chain: frames rendered from the robot's camera (vision/render.h), the KIKS
// wall detector turning each into a pseudo scan (vision/wall_scan.h), and the particle filter localising against
// the wall map from a belief 0.5 m and 30 degrees off while the robot turns on the spot.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "kickscope/core/units.h"
#include "kickscope/vision/particle_filter.h"
#include "kickscope/vision/render.h"
#include "kickscope/vision/wall_scan.h"

namespace kickscope::vision {
namespace {

struct ChainCase {
  FieldGeometry field;
  Pose2 truth;
  double offset_dir_rad;  ///< direction of the 0.5 m belief error
  int frames;             ///< 30 degree turns between frames
  double sigma_hit_fraction;
  double pos_tol_m;
};

class camera_chain_test : public ::testing::TestWithParam<int> {};

// One 70 degree frame at a time constrains the pose far less than the simulator's all-round scan, so the rays are
// tempered harder (ray_weight 0.2). On Division B the 0.10 m wall is a few pixels high at 4 m: ranges are up to
// 8 % off there (against < 1 % on the RoboCupJunior field's 0.22 m walls), hence the range-dependent sigma and the
// looser tolerance.
TEST_P(camera_chain_test, particle_filter_converges_on_rendered_wall_scans) {
  const std::vector<ChainCase> cases{
      {rcj_2024::soccer_field(), {Vec2(0.3, -0.2), 0.4}, 2.0, 24, 0.0, 0.02},
      {rcj_2024::soccer_field(), {Vec2(0.3, -0.2), 0.4}, -1.0, 24, 0.0, 0.02},
      {ssl_2024::division_b(), {Vec2(-1.5, 1.0), -0.8}, 0.5, 36, 0.02, 0.10},
      {ssl_2024::division_b(), {Vec2(-1.5, 1.0), -0.8}, -1.0, 36, 0.02, 0.10},
  };
  const ChainCase& c = cases[static_cast<size_t>(GetParam())];
  Scene scene;
  scene.field = c.field;
  scene.style = default_style(c.field);
  Camera camera = default_camera(640, 480);
  if (c.field.kind == FieldKind::kRoboCupJunior) camera.mount.height_m = 0.2;  // 0.22 m walls
  WallScanOptions options;
  options.column_step_px = 4;
  options.max_range_m = c.field.kind == FieldKind::kRoboCupJunior ? 3.0 : 4.5;
  const LightingNoise noise{4.0, 0.04, 3.0, 0.15, 7};

  const WallMap map = make_wall_map(c.field);
  ParticleFilterConfig config;
  config.ray_weight = 0.2;
  config.sigma_hit_fraction = c.sigma_hit_fraction;
  ParticleFilter pf(map, config);
  const Pose2 believed{c.truth.pos_m + 0.5 * Vec2(std::cos(c.offset_dir_rad), std::sin(c.offset_dir_rad)),
                       c.truth.theta_rad + kPi / 6.0};
  pf.init_around(believed, 0.4, 0.4);
  // Turns on the spot in 30 degree steps; odometry reports the turn exactly (the filter adds its noise).
  Pose2 pose = c.truth;
  const double step = kPi / 6.0;
  int rays_with_return = 0;
  for (int k = 0; k < c.frames; ++k) {
    if (k > 0) {
      pose.theta_rad += step;
      pf.predict({0.0, 0.0, step});
    }
    const PseudoScan scan =
        wall_scan(render_view(scene, camera, pose, noise, static_cast<uint64_t>(k)).bgr, camera, options, 0.1 * k);
    for (const ScanRay& r : scan.rays) rays_with_return += r.range_m > 0.0 ? 1 : 0;
    pf.update(scan);
  }
  EXPECT_GT(rays_with_return, c.frames * 40);
  const Pose2 est = pf.estimate();
  const double heading_err = std::abs(std::remainder(est.theta_rad - pose.theta_rad, 2.0 * kPi));
  EXPECT_LT((est.pos_m - pose.pos_m).norm(), c.pos_tol_m)
      << est.pos_m.transpose() << " truth " << pose.pos_m.transpose();
  EXPECT_LT(heading_err, deg_to_rad(3.0));
  std::printf("%s: after %d rendered frames the estimate is %.1f cm and %.2f deg off (belief started 50 cm, 30 deg)\n",
              std::string(to_string(c.field.kind)).c_str(), c.frames, 100.0 * (est.pos_m - pose.pos_m).norm(),
              rad_to_deg(heading_err));
}

INSTANTIATE_TEST_SUITE_P(fields, camera_chain_test, ::testing::Values(0, 1, 2, 3));

}  // namespace
}  // namespace kickscope::vision
