// The robot camera model: intrinsics from the field of view, frame changes and projection round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "kickscope/core/units.h"
#include "kickscope/vision/camera.h"

namespace kickscope::vision {
namespace {

constexpr double kDeg = deg_to_rad(1.0);

TEST(Camera, IntrinsicsFromFieldOfView) {
  const CameraIntrinsics k = intrinsics_from_hfov(640, 480, 90.0 * kDeg);
  EXPECT_NEAR(k.fx_px, 320.0, 1e-9);
  EXPECT_DOUBLE_EQ(k.fx_px, k.fy_px);
  EXPECT_DOUBLE_EQ(k.cx_px, 320.0);
  EXPECT_DOUBLE_EQ(k.cy_px, 240.0);
  Camera c;
  c.intrinsics = k;
  // The left and right image edges on the principal row are at +-hfov/2.
  EXPECT_NEAR(pixel_bearing_rad(c, Vec2(0.0, 240.0)), 45.0 * kDeg, 1e-12);
  EXPECT_NEAR(pixel_bearing_rad(c, Vec2(640.0, 240.0)), -45.0 * kDeg, 1e-12);
  EXPECT_NEAR(pixel_bearing_rad(c, Vec2(320.0, 100.0)), 0.0, 1e-12);
}

TEST(Camera, FieldRobotFramesRoundTrip) {
  const Pose2 pose{Vec2(1.2, -0.7), 2.1};
  const Vec2 p(-0.3, 2.4);
  const Vec2 r = field_to_robot(pose, p);
  EXPECT_NEAR((robot_to_field(pose, r) - p).norm(), 0.0, 1e-12);
  // A point straight ahead of a robot facing +y.
  const Vec2 ahead = field_to_robot(Pose2{Vec2(0, 0), std::numbers::pi / 2}, Vec2(0.0, 2.0));
  EXPECT_NEAR(ahead.x(), 2.0, 1e-12);
  EXPECT_NEAR(ahead.y(), 0.0, 1e-12);
}

TEST(Camera, FloorPointPixelRoundTripWithTiltAndOffset) {
  Camera c = default_camera(640, 480);
  c.mount.forward_m = 0.05;
  c.mount.tilt_rad = 17.0 * kDeg;
  for (double x : {0.4, 0.9, 2.0, 4.5}) {
    for (double y : {-1.0, -0.2, 0.0, 0.6}) {
      const auto px = project_robot_point(c, Vec3(x, y, 0.0));
      ASSERT_TRUE(px.has_value());
      const auto back = pixel_to_floor(c, *px);
      ASSERT_TRUE(back.has_value());
      EXPECT_NEAR(back->x(), x, 1e-9) << x << "," << y;
      EXPECT_NEAR(back->y(), y, 1e-9) << x << "," << y;
      // The bearing about the camera's vertical axis is the point's direction from the optical centre.
      EXPECT_NEAR(pixel_bearing_rad(c, *px), std::atan2(y, x - 0.05), 1e-9);
    }
  }
  // A plane above the floor (the ball's centre).
  const auto px = project_robot_point(c, Vec3(1.5, 0.3, 0.0215));
  ASSERT_TRUE(px.has_value());
  const auto back = pixel_to_floor(c, *px, 0.0215);
  ASSERT_TRUE(back.has_value());
  EXPECT_NEAR((*back - Vec2(1.5, 0.3)).norm(), 0.0, 1e-9);
}

TEST(Camera, PixelAboveTheHorizonHasNoFloorPoint) {
  const Camera c = default_camera(640, 480);  // tilted 10 degrees down: horizon 80.6 px above the centre
  const double horizon_v = 240.0 - c.intrinsics.fy_px * std::tan(c.mount.tilt_rad);
  EXPECT_FALSE(pixel_to_floor(c, Vec2(320.0, horizon_v - 1.0)).has_value());
  EXPECT_FALSE(pixel_to_floor(c, Vec2(100.0, 0.0)).has_value());
  const auto near_horizon = pixel_to_floor(c, Vec2(320.0, horizon_v + 1.0));
  ASSERT_TRUE(near_horizon.has_value());
  EXPECT_GT(near_horizon->x(), 20.0);
  // A point above the camera is never "on the floor" either way round.
  EXPECT_FALSE(pixel_to_floor(c, Vec2(320.0, 470.0), 0.5).has_value());
}

TEST(Camera, PointsBehindTheCameraDoNotProject) {
  const Camera c = default_camera(320, 240);
  EXPECT_FALSE(project_robot_point(c, Vec3(-1.0, 0.0, 0.1)).has_value());
  EXPECT_FALSE(project_robot_point(c, Vec3(0.0, 0.5, 0.14)).has_value());
  const Pose2 pose{Vec2(1.0, 1.0), std::numbers::pi};
  EXPECT_FALSE(project_field_point(c, pose, Vec3(3.0, 1.0, 0.0)).has_value());
  const auto ahead = project_field_point(c, pose, Vec3(-1.0, 1.0, 0.14 - 2.0 * std::tan(c.mount.tilt_rad)));
  ASSERT_TRUE(ahead.has_value());
  EXPECT_NEAR(ahead->x(), 160.0, 1e-9);
  EXPECT_NEAR(ahead->y(), 120.0, 1e-9);
}

}  // namespace
}  // namespace kickscope::vision
