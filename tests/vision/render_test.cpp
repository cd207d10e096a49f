// The camera-view renderer: determinism and noise, projected sizes, clipping close to walls, target truth.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "kickscope/vision/beacon.h"
#include "kickscope/vision/render.h"

namespace kickscope::vision {
namespace {

Scene field_scene() {
  Scene s;
  s.field = ssl_2024::division_b();
  s.style = default_style(s.field);
  return s;
}

TEST(Render, SeededNoiseIsDeterministicPerFrame) {
  Scene s = field_scene();
  s.ball = SceneBall{Vec2(1.0, 0.0)};
  const Camera c = default_camera(160, 120);
  const Pose2 pose{Vec2(0.0, 0.0), 0.0};
  const LightingNoise noise{6.0, 0.05, 3.0, 0.2, 42};
  const cv::Mat a = render_view(s, c, pose, noise, 3).bgr;
  const cv::Mat b = render_view(s, c, pose, noise, 3).bgr;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, render_view(s, c, pose, noise, 4).bgr, cv::NORM_L1), 0.0);  // next frame
  LightingNoise other = noise;
  other.seed = 43;
  EXPECT_GT(cv::norm(a, render_view(s, c, pose, other, 3).bgr, cv::NORM_L1), 0.0);
  // Without noise the floor is exactly its colour; pixel noise of sigma 3 shows as about that spread.
  const cv::Mat clean = render_view(s, c, pose).bgr;
  const cv::Vec3b floor = clean.at<cv::Vec3b>(110, 20);
  EXPECT_EQ(floor, cv::Vec3b(s.style.floor.b, s.style.floor.g, s.style.floor.r));
  const cv::Mat noisy = render_view(s, c, pose, LightingNoise{0.0, 0.0, 3.0, 0.0, 1}).bgr;
  cv::Mat diff;
  cv::absdiff(noisy(cv::Rect(0, 100, 60, 20)), clean(cv::Rect(0, 100, 60, 20)), diff);
  const double mean_abs = cv::mean(diff)[1];
  EXPECT_NEAR(mean_abs, 3.0 * std::sqrt(2.0 / std::numbers::pi), 0.4);  // E|N(0, 3)| = 2.39
  // Vignetting: gain 1 - k (r / r_corner)^2 at the pixel centre, r_corner^2 = 80^2 + 60^2.
  const cv::Mat vig = render_view(s, c, pose, LightingNoise{0.0, 0.0, 0.0, 0.5, 1}).bgr;
  auto gain = [](double x, double y) { return 1.0 - 0.5 * ((x - 80.0) * (x - 80.0) + (y - 60.0) * (y - 60.0)) / 1e4; };
  EXPECT_NEAR(vig.at<cv::Vec3b>(119, 0)[1], clean.at<cv::Vec3b>(119, 0)[1] * gain(0.5, 119.5), 1.0);
  EXPECT_NEAR(vig.at<cv::Vec3b>(100, 80)[1], clean.at<cv::Vec3b>(100, 80)[1] * gain(80.5, 100.5), 1.0);
}

TEST(Render, BallAppearsAtItsProjectionWithItsSize) {
  Scene s = field_scene();
  const Camera c = default_camera(640, 480);
  const Pose2 pose{Vec2(-1.0, 0.5), 0.2};
  const HsvRange orange{{5, 120, 80}, {22, 255, 255}};
  for (double d : {0.5, 1.0, 2.0}) {
    s.ball = SceneBall{pose.pos_m + d * Vec2(std::cos(0.3), std::sin(0.3))};
    const RenderedFrame f = render_view(s, c, pose);
    ASSERT_TRUE(f.ball && f.ball->visible());
    const BlobDetection b = find_beacon(f.bgr, orange, {}, c);
    ASSERT_TRUE(b.found);
    EXPECT_LT((Vec2(b.cx_px, b.cy_px) - f.ball->center_px).norm(), 1.0) << d;
    // Apparent diameter about 2 f r / distance from the camera.
    const double dist = std::hypot(d, c.mount.height_m - s.ball->radius_m);
    EXPECT_NEAR(b.bbox.width, 2.0 * c.intrinsics.fx_px * s.ball->radius_m / dist, 1.5) << d;
  }
}

TEST(Render, CloseToWallsAndInTheCorner) {
  const Scene s = field_scene();
  const Camera c = default_camera(320, 240);
  const Rect w = s.field.wall_area();
  const cv::Vec3b floor(s.style.floor.b, s.style.floor.g, s.style.floor.r);
  const cv::Vec3b wall(s.style.wall.b, s.style.wall.g, s.style.wall.r);
  const cv::Vec3b background(s.style.background.b, s.style.background.g, s.style.background.r);
  // 0.5 m from a wall (or the corner) and facing it: floor at the bottom, the wall across the principal point
  // (the optical axis meets it 0.05 m, in the corner 0.015 m, above the floor).
  for (const Pose2& pose :
       {Pose2{Vec2(w.max_m.x() - 0.5, 0.0), 0.0}, Pose2{w.max_m - Vec2(0.5, 0.5), std::numbers::pi / 4},
        Pose2{Vec2(0.0, w.min_m.y() + 0.5), -std::numbers::pi / 2}}) {
    const cv::Mat img = render_view(s, c, pose).bgr;
    EXPECT_EQ(img.at<cv::Vec3b>(239, 160), floor) << pose.pos_m.transpose();
    EXPECT_EQ(img.at<cv::Vec3b>(120, 160), wall) << pose.pos_m.transpose();
    EXPECT_EQ(img.at<cv::Vec3b>(0, 160), background) << pose.pos_m.transpose();
  }
  // 2 cm from the 0.10 m wall, the 0.14 m camera looks over it; turned round, it sees the field.
  const Pose2 at_wall{Vec2(w.max_m.x() - 0.02, 0.3), 0.0};
  const cv::Mat over = render_view(s, c, at_wall).bgr;
  EXPECT_EQ(over.at<cv::Vec3b>(239, 160), background);
  EXPECT_EQ(cv::countNonZero(hsv_mask(over, HsvRange{{35, 60, 40}, {85, 255, 255}})), 0);
  const cv::Mat back = render_view(s, c, Pose2{at_wall.pos_m, std::numbers::pi}).bgr;
  EXPECT_EQ(back.at<cv::Vec3b>(239, 160), floor);
}

TEST(Render, NearerRobotsHideFartherOnes) {
  Scene s = field_scene();
  SceneRobot far{Vec2(2.0, 0.0), 0.0};
  far.top = Bgr{220, 90, 0};  // blue
  s.robots.push_back(far);
  s.robots.push_back(SceneRobot{Vec2(1.0, 0.0), 0.0});  // yellow, in front
  const Camera c = default_camera(320, 240);
  const cv::Mat img = render_view(s, c, Pose2{}).bgr;
  const cv::Mat blue = hsv_mask(img, HsvRange{{105, 150, 80}, {125, 255, 255}});
  const cv::Mat yellow = hsv_mask(img, HsvRange{{22, 150, 80}, {35, 255, 255}});
  EXPECT_EQ(cv::countNonZero(blue), 0);  // the far robot's band is hidden behind the near one's body
  EXPECT_GT(cv::countNonZero(yellow), 50);
  std::swap(s.robots[0], s.robots[1]);  // input order does not matter
  EXPECT_EQ(cv::norm(img, render_view(s, c, Pose2{}).bgr, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace kickscope::vision
