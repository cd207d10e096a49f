// Simulated SSL-Vision: where the cameras see a ball on the ground and in the air.
#include "kickscope/sim/vision.h"

#include <gtest/gtest.h>

#include <vector>

#include "kickscope/core/field.h"

namespace kickscope::sim {
namespace {

/// Vision without noise, missed detections or false balls: the detections are the geometry alone.
VisionNoise exact() {
  VisionNoise n;
  n.position_sigma_m = 0.0;
  n.orientation_sigma_rad = 0.0;
  n.miss_rate = 0.0;
  n.false_ball_rate = 0.0;
  return n;
}

std::vector<Vec2> seen_by_each(std::vector<Camera>& cams, const BallState& ball) {
  std::vector<Vec2> seen;
  Rng rng(1);
  for (Camera& c : cams) {
    const DetectionFrame f = detect(c, 0.0, 0.005, ball, {}, exact(), rng);
    seen.push_back(f.balls.empty() ? Vec2(1e9, 1e9) : f.balls.front().pos_m);
  }
  return seen;
}

TEST(sim_vision, a_ball_on_the_ground_is_seen_where_it_is) {
  std::vector<Camera> cams = make_cameras(ssl_2024::division_b(), 0.4);
  ASSERT_EQ(cams.size(), 2u);
  BallState ball;
  ball.pos_m = Vec2(0.1, 0.5);  // in the overlap of both halves' cameras
  for (const Vec2& p : seen_by_each(cams, ball)) EXPECT_LT((p - ball.pos_m).norm(), 1e-12);
}

TEST(sim_vision, a_chip_is_seen_on_each_cameras_ray_through_it_away_from_the_camera) {
  std::vector<Camera> cams = make_cameras(ssl_2024::division_b(), 0.4);
  ASSERT_EQ(cams.size(), 2u);
  // Division B's cameras hang 4 m above (-2.5, 0) and (2.5, 0) (the halves of the 10 x 7 m wall area).
  for (const Camera& c : cams) ASSERT_NEAR(c.calibration.derived_camera_world_t_m->z(), 4.0, 1e-12);
  BallState ball;
  ball.pos_m = Vec2(0.0, 0.5);
  ball.z_m = 0.15;  // low enough for both views to stay inside the 0.4 m overlap
  const std::vector<Vec2> seen = seen_by_each(cams, ball);
  for (size_t i = 0; i < cams.size(); ++i) {
    const Vec3 c3 = *cams[i].calibration.derived_camera_world_t_m;
    const Vec2 cam(c3.x(), c3.y());
    // cam + (ball - cam) H / (H - z): 4 / 3.85 of the way from the camera.
    const Vec2 expected = cam + (ball.pos_m - cam) * (4.0 / 3.85);
    EXPECT_LT((seen[i] - expected).norm(), 1e-9) << "camera " << i;
    EXPECT_LT((seen_on_ground(cams[i], ball.pos_m, ball.z_m) - expected).norm(), 1e-12);
    EXPECT_GT((seen[i] - cam).norm(), (ball.pos_m - cam).norm() + 0.09);
  }
  // Two views of one ball, 2 x 2.5 x 0.15 / 3.85 = 0.19 m apart along x, the same y.
  EXPECT_NEAR(seen[0].x() - seen[1].x(), 2.0 * 2.5 * 0.15 / 3.85, 1e-9);
  EXPECT_NEAR(seen[0].y(), seen[1].y(), 1e-9);
}

TEST(sim_vision, a_camera_sees_a_chip_only_where_its_projection_falls_in_its_view) {
  std::vector<Camera> cams = make_cameras(ssl_2024::division_b(), 0.4);
  BallState ball;
  // Inside camera 1's view (x > -0.2) but high enough that camera 1 projects it beyond that view's far edge
  // (2.5 - 2.6 x 4 / 3.7 = -0.31), while camera 0 sees it at -2.5 + 2.4 x 4 / 3.7 = 0.09, in its own view.
  ball.pos_m = Vec2(-0.1, 0.0);
  ball.z_m = 0.3;
  ASSERT_TRUE(cams[1].view_m.contains(ball.pos_m));
  const std::vector<Vec2> seen = seen_by_each(cams, ball);
  EXPECT_NEAR(seen[0].x(), -2.5 + 2.4 * 4.0 / 3.7, 1e-9);
  EXPECT_EQ(seen[1].x(), 1e9);  // not seen by camera 1
}

}  // namespace
}  // namespace kickscope::sim
