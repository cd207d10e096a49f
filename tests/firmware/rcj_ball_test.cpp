// Tests of the ball location from the tilted camera's blob and of the tilt servo command.
#include <cmath>

#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/ball.h"

namespace kickscope::firmware::rcj {
namespace {

constexpr float kBallRadius = 0.021f;

struct Blob {
  float x_px;
  float y_px;
  float height_px;
};

/// Pinhole projection of a ball centre at `local` (robot frame, on the floor) for a camera on the robot's axis at
/// height_m, pitched up by `tilt`: written independently of the firmware (camera axes forward, left, up).
Blob project(const CameraModel& cam, float tilt, const Vec2f& local) {
  const float px = local.x();
  const float py = local.y();
  const float pz = kBallRadius - cam.height_m;
  const float forward = px * std::cos(tilt) + pz * std::sin(tilt);
  const float up = -px * std::sin(tilt) + pz * std::cos(tilt);
  const float fx = 160.0f / std::tan(0.5f * cam.hfov_rad);
  const float fy = 100.0f / std::tan(0.5f * cam.vfov_rad);
  const float dist = std::sqrt(px * px + py * py + pz * pz);
  return {160.0f - fx * py / forward, 100.0f - fy * up / forward, fy * 2.0f * kBallRadius / dist};
}

TEST(rcj_ball_test, focal_lengths_of_the_pixy_model) {
  const CameraModel cam;
  EXPECT_NEAR(focal_x_px(cam), 160.0f / std::tan(0.6544985f), 1e-3f);  // 208.5 px
  EXPECT_NEAR(focal_y_px(cam), 100.0f / std::tan(0.4101524f), 1e-3f);  // 230.0 px
}

TEST(rcj_ball_test, ball_straight_ahead_at_known_distance_and_level_camera) {
  const CameraModel cam;
  // Tilt 0: the ball 0.8 m ahead appears atan(0.119 / 0.8) = 8.46 degrees below the centre row.
  const float y_px = 100.0f + focal_y_px(cam) * (cam.height_m - kBallRadius) / 0.8f;
  const BallObservation obs = ball_from_blob(cam, 0.0f, 160.0f, y_px, 12.0f, kBallRadius);
  ASSERT_TRUE(obs.valid);
  EXPECT_FALSE(obs.from_size);
  EXPECT_NEAR(obs.local_m.x(), 0.8f, 1e-4f);
  EXPECT_NEAR(obs.local_m.y(), 0.0f, 1e-6f);
  EXPECT_NEAR(obs.distance_m, 0.8f, 1e-4f);
}

TEST(rcj_ball_test, ball_to_the_side_with_the_camera_tilted_down) {
  const CameraModel cam;
  const float tilt = -0.3f;
  const Vec2f truth(0.45f, -0.12f);
  const Blob b = project(cam, tilt, truth);
  EXPECT_GT(b.x_px, 160.0f);  // right of the centre
  const BallObservation obs = ball_from_blob(cam, tilt, b.x_px, b.y_px, b.height_px, kBallRadius);
  ASSERT_TRUE(obs.valid);
  EXPECT_NEAR(obs.local_m.x(), truth.x(), 1e-4f);
  EXPECT_NEAR(obs.local_m.y(), truth.y(), 1e-4f);
}

TEST(rcj_ball_test, far_ball_near_the_horizon_uses_the_blob_height) {
  const CameraModel cam;
  // Tilted up 0.2 rad, a blob in the image centre looks above the ball plane: only its size tells the distance.
  const float height_px = focal_y_px(cam) * 2.0f * kBallRadius / 2.0f;  // 2 m along the ray
  const BallObservation obs = ball_from_blob(cam, 0.2f, 160.0f, 100.0f, height_px, kBallRadius);
  ASSERT_TRUE(obs.valid);
  EXPECT_TRUE(obs.from_size);
  EXPECT_NEAR(obs.local_m.x(), 2.0f * std::cos(0.2f), 1e-3f);
  EXPECT_NEAR(obs.local_m.y(), 0.0f, 1e-5f);
  EXPECT_FALSE(ball_from_blob(cam, 0.2f, 160.0f, 100.0f, 0.0f, kBallRadius).valid);
}

TEST(rcj_ball_test, into_field_coordinates_with_the_compass) {
  // Robot at (0.5, -0.2) facing the field's +y: a ball 0.8 m ahead is at (0.5, 0.6).
  const Vec2f b = ball_to_field(Vec2f(0.8f, 0.0f), Vec2f(0.5f, -0.2f), 1.5707963f);
  EXPECT_NEAR(b.x(), 0.5f, 1e-5f);
  EXPECT_NEAR(b.y(), 0.6f, 1e-5f);
  const Vec2f c = ball_to_field(Vec2f(0.0f, 0.3f), Vec2f(0.0f, 0.0f), 3.1415927f);  // left of a robot facing -x
  EXPECT_NEAR(c.x(), 0.0f, 1e-5f);
  EXPECT_NEAR(c.y(), -0.3f, 1e-5f);
}

TEST(rcj_ball_test, tilt_follows_the_ball_and_returns_to_search) {
  const CameraModel cam;
  const TiltConfig config;  // gain 0.5, search -0.35 rad at 1 rad/s
  // Ball 23 px below the centre: atan(23 / 230) = 0.0997 rad below; half of it corrected.
  EXPECT_NEAR(tilt_command(cam, config, -0.2f, true, 123.0f, 0.01f), -0.2f - 0.5f * std::atan(0.1f), 1e-4f);
  EXPECT_NEAR(tilt_command(cam, config, -0.2f, true, 100.0f, 0.01f), -0.2f, 1e-6f);
  EXPECT_GT(tilt_command(cam, config, -0.2f, true, 60.0f, 0.01f), -0.2f);
  EXPECT_NEAR(tilt_command(cam, config, 0.0f, false, 0.0f, 0.01f), -0.01f, 1e-6f);
  EXPECT_NEAR(tilt_command(cam, config, -0.345f, false, 0.0f, 0.01f), -0.35f, 1e-6f);
  // Limits of the mount.
  EXPECT_FLOAT_EQ(tilt_command(cam, config, cam.tilt_max_rad, true, 0.0f, 0.01f), cam.tilt_max_rad);
  EXPECT_FLOAT_EQ(tilt_command(cam, config, cam.tilt_min_rad, true, 200.0f, 0.01f), cam.tilt_min_rad);
}

}  // namespace
}  // namespace kickscope::firmware::rcj
