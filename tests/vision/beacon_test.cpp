// The thesis's HSV beacon pipeline on rendered camera frames (against the renderer's true projected centre)
// and on small synthetic images: red hue wrap-around, minimum area, morphology, argument checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/imgproc.hpp>

#include "kickscope/core/units.h"
#include "kickscope/vision/beacon.h"
#include "kickscope/vision/render.h"

namespace kickscope::vision {
namespace {

/// The violet LED beacon bounds of the indoor-navigation thesis (equation 3.5; docs/sources.md).
const HsvRange kViolet{{144, 60, 70}, {150, 255, 255}};

Scene beacon_scene() {
  Scene s;
  s.field = ssl_2024::division_b();
  s.style = default_style(s.field);
  Beacon b;
  b.pos_m = Vec2(5.0, 1.2);  // snapped onto the +x wall (x = 5.2 in Division B), beside the goal
  b.width_m = 0.12;
  b.height_m = 0.06;
  b.color = HsvColor{147, 220, 230};
  s.beacons.push_back(b);
  // Robots and a ball elsewhere, so the mask has other colours to reject.
  s.robots.push_back(SceneRobot{Vec2(2.0, -1.5), 0.3});
  s.ball = SceneBall{Vec2(1.0, -0.8)};
  return s;
}

double bearing_to(const Pose2& pose, const Vec2& p) {
  const Vec2 r = field_to_robot(pose, p);
  return std::atan2(r.y(), r.x());
}

TEST(Beacon, FoundInRenderedFramesNearTheTrueCentre) {
  const Scene scene = beacon_scene();
  const Camera camera = default_camera(320, 240);
  const Vec3 target = beacon_center(scene, scene.beacons[0]);
  LightingNoise noise{8.0, 0.08, 4.0, 0.3, 7};
  double max_err_px = 0.0, sum_err_px = 0.0, max_bearing_err_deg = 0.0;
  int frames = 0;
  uint64_t frame_index = 0;
  for (const Vec2& p : {Vec2(0.0, 0.0), Vec2(2.5, 1.0), Vec2(-1.0, -1.5), Vec2(3.0, -2.0), Vec2(1.0, 2.5),
                        Vec2(3.8, 0.3), Vec2(-3.0, 2.0)}) {
    for (double offset : {-0.45, -0.2, 0.0, 0.25, 0.5}) {
      Pose2 pose{p, 0.0};
      pose.theta_rad = bearing_to(pose, target.head<2>()) + offset;
      const RenderedFrame f = render_view(scene, camera, pose, noise, frame_index++);
      ASSERT_EQ(f.beacons.size(), 1u);
      if (!f.beacons[0].visible()) continue;
      const BlobDetection d = find_beacon(f.bgr, kViolet, {}, camera);
      ASSERT_TRUE(d.found) << "pose " << p.transpose() << " offset " << offset;
      const double err = (Vec2(d.cx_px, d.cy_px) - f.beacons[0].center_px).norm();
      EXPECT_LT(err, 1.5) << "pose " << p.transpose() << " offset " << offset;
      const double true_bearing = bearing_to(pose, target.head<2>());
      max_bearing_err_deg = std::max(max_bearing_err_deg, rad_to_deg(std::abs(d.bearing_rad - true_bearing)));
      max_err_px = std::max(max_err_px, err);
      sum_err_px += err;
      ++frames;
    }
  }
  EXPECT_GE(frames, 25);
  EXPECT_LT(max_bearing_err_deg, 0.4);
  std::printf(
      "beacon centre error over %d rendered frames (320x240, noise): mean %.3f px, max %.3f px; "
      "max bearing error %.3f deg\n",
      frames, sum_err_px / frames, max_err_px, max_bearing_err_deg);
}

TEST(Beacon, HeavyLightingDrift) {
  const Scene scene = beacon_scene();
  const Camera camera = default_camera(320, 240);
  const Vec3 target = beacon_center(scene, scene.beacons[0]);
  // Brightness drift sigma 40 grey levels, contrast 0.1, pixel noise 8, vignetting 0.3; a grid of poses over
  // the field, each looking at the beacon and 0.4 rad either side of it.
  const LightingNoise noise{40.0, 0.1, 8.0, 0.3, 9};
  int visible = 0, found = 0;
  double max_err = 0.0;
  uint64_t frame_index = 0;
  for (double x = -3.5; x <= 3.5; x += 1.75) {
    for (double y = -2.5; y <= 2.5; y += 1.25) {
      for (double offset : {-0.4, 0.0, 0.4}) {
        Pose2 pose{Vec2(x, y), 0.0};
        pose.theta_rad = bearing_to(pose, target.head<2>()) + offset;
        const RenderedFrame f = render_view(scene, camera, pose, noise, frame_index++);
        if (!f.beacons[0].visible()) continue;
        ++visible;
        const BlobDetection d = find_beacon(f.bgr, kViolet, {}, camera);
        if (!d.found) continue;
        ++found;
        max_err = std::max(max_err, (Vec2(d.cx_px, d.cy_px) - f.beacons[0].center_px).norm());
      }
    }
  }
  EXPECT_GE(visible, 40);
  EXPECT_GE(found * 100, visible * 95);
  EXPECT_LT(max_err, 1.5);
  std::printf("heavy lighting drift: beacon found in %d of %d frames where it is visible, max error %.2f px\n", found,
              visible, max_err);
}

TEST(Beacon, RejectsFramesWithoutIt) {
  Scene scene = beacon_scene();
  const Camera camera = default_camera(320, 240);
  const Vec3 target = beacon_center(scene, scene.beacons[0]);
  const LightingNoise noise{8.0, 0.08, 4.0, 0.3, 11};
  uint64_t frame_index = 0;
  // (From (3, -2) the goal's back wall hides the beacon: the first test covers that pose.)
  for (const Vec2& p : {Vec2(0.0, 0.0), Vec2(2.5, 1.0), Vec2(-1.0, -1.5), Vec2(3.0, 2.0)}) {
    Pose2 pose{p, 0.0};
    const double towards = bearing_to(pose, target.head<2>());
    // Behind the camera and beside the field of view (35 degrees half angle plus the beacon's size).
    for (double offset : {std::numbers::pi, 1.3, -1.3, 2.2}) {
      pose.theta_rad = towards + offset;
      const RenderedFrame f = render_view(scene, camera, pose, noise, frame_index++);
      EXPECT_FALSE(f.beacons[0].visible());
      EXPECT_FALSE(find_beacon(f.bgr, kViolet, {}, camera).found) << p.transpose() << " " << offset;
    }
    // In view but another colour.
    pose.theta_rad = towards;
    Scene blue = scene;
    blue.beacons[0].color = HsvColor{115, 230, 220};
    const RenderedFrame f = render_view(blue, camera, pose, noise, frame_index++);
    EXPECT_TRUE(f.beacons[0].visible()) << p.transpose() << " px " << f.beacons[0].visible_px << "/"
                                        << f.beacons[0].unoccluded_px << " in image " << f.beacons[0].fully_in_image;
    EXPECT_FALSE(find_beacon(f.bgr, kViolet, {}, camera).found) << p.transpose();
    EXPECT_TRUE(find_beacon(f.bgr, HsvRange{{110, 100, 70}, {120, 255, 255}}, {}, camera).found);
  }
}

TEST(Beacon, OccludedByARobotIsNotVisible) {
  Scene scene = beacon_scene();
  const Camera camera = default_camera(320, 240);
  const Vec3 target = beacon_center(scene, scene.beacons[0]);
  Pose2 pose{Vec2(2.0, 0.5), 0.0};
  pose.theta_rad = bearing_to(pose, target.head<2>());
  scene.robots.push_back(SceneRobot{pose.pos_m + 0.5 * (target.head<2>() - pose.pos_m).normalized(), 0.0});
  const RenderedFrame f = render_view(scene, camera, pose);
  EXPECT_TRUE(f.beacons[0].in_front);
  EXPECT_TRUE(f.beacons[0].fully_in_image);
  EXPECT_EQ(f.beacons[0].visible_px, 0);
  EXPECT_GT(f.beacons[0].unoccluded_px, 20);
  EXPECT_FALSE(find_beacon(f.bgr, kViolet, {}, camera).found);
}

cv::Mat canvas() {
  return cv::Mat(120, 160, CV_8UC3, cv::Scalar(40, 140, 40));
}

void paint(cv::Mat& img, const cv::Rect& r, const HsvColor& c) {
  const Bgr b = to_bgr(c);
  cv::rectangle(img, r, cv::Scalar(b.b, b.g, b.r), cv::FILLED);
}

TEST(Beacon, RedHueWrapsAround) {
  cv::Mat img = canvas();
  paint(img, cv::Rect(10, 10, 30, 20), HsvColor{176, 220, 220});  // hue just below 180
  paint(img, cv::Rect(80, 50, 40, 30), HsvColor{3, 220, 220});    // just above 0
  const Camera camera = default_camera(160, 120);
  const BlobDetection wrap = find_beacon(img, HsvRange{{170, 100, 100}, {8, 255, 255}}, {}, camera);
  ASSERT_TRUE(wrap.found);
  EXPECT_DOUBLE_EQ(wrap.cx_px, 100.0);  // 80 + 40/2: the larger blob
  EXPECT_DOUBLE_EQ(wrap.cy_px, 65.0);
  EXPECT_DOUBLE_EQ(wrap.area_px, 39.0 * 29.0);  // contour through the boundary pixel centres
  const cv::Mat mask = hsv_mask(img, HsvRange{{170, 100, 100}, {8, 255, 255}});
  EXPECT_EQ(cv::countNonZero(mask), 30 * 20 + 40 * 30);
  // Without the wrap only one side of 0 is kept.
  const BlobDetection high = find_beacon(img, HsvRange{{170, 100, 100}, {179, 255, 255}}, {}, camera);
  ASSERT_TRUE(high.found);
  EXPECT_DOUBLE_EQ(high.cx_px, 25.0);
  EXPECT_DOUBLE_EQ(high.cy_px, 20.0);
  EXPECT_EQ(cv::countNonZero(hsv_mask(img, HsvRange{{170, 100, 100}, {179, 255, 255}})), 30 * 20);
  // Bearing of the centre column: left of the image centre is positive.
  EXPECT_GT(high.bearing_rad, 0.0);
  EXPECT_LT(wrap.bearing_rad, 0.0);
}

TEST(Beacon, MinimumAreaIsExclusive) {
  cv::Mat img = canvas();
  paint(img, cv::Rect(20, 20, 5, 5), HsvColor{147, 220, 230});  // contour area 4 x 4 = 16
  const Camera camera = default_camera(160, 120);
  EXPECT_TRUE(find_beacon(img, kViolet, BlobOptions{15.9, 0}, camera).found);
  EXPECT_FALSE(find_beacon(img, kViolet, BlobOptions{16.0, 0}, camera).found);
  // A single pixel has no area at all: never found, even with no minimum.
  cv::Mat dot = canvas();
  paint(dot, cv::Rect(50, 50, 1, 1), HsvColor{147, 220, 230});
  EXPECT_FALSE(find_beacon(dot, kViolet, {}, camera).found);
}

TEST(Beacon, MorphologyRemovesSpeckleAndKeepsTheBlob) {
  cv::Mat img = canvas();
  paint(img, cv::Rect(100, 30, 12, 8), HsvColor{147, 220, 230});
  // A checkerboard of beacon-coloured pixels: one 8-connected component, larger than the beacon.
  for (int y = 70; y < 110; ++y) {
    for (int x = 10; x < 70; ++x) {
      if ((x + y) % 2 == 0) paint(img, cv::Rect(x, y, 1, 1), HsvColor{147, 220, 230});
    }
  }
  const Camera camera = default_camera(160, 120);
  const BlobDetection plain = find_beacon(img, kViolet, {}, camera);
  ASSERT_TRUE(plain.found);
  EXPECT_GT(plain.area_px, 1000.0);
  EXPECT_NEAR(plain.cx_px, 40.0, 1.0);
  // A 3 x 3 opening leaves nothing of the checkerboard and all of the 12 x 8 beacon.
  const BlobDetection opened = find_beacon(img, kViolet, BlobOptions{0.0, 3}, camera);
  ASSERT_TRUE(opened.found);
  EXPECT_DOUBLE_EQ(opened.cx_px, 106.0);
  EXPECT_DOUBLE_EQ(opened.cy_px, 34.0);
  EXPECT_DOUBLE_EQ(opened.area_px, 11.0 * 7.0);
}

TEST(Beacon, RangeAndColourArguments) {
  EXPECT_EQ(parse_hsv("144,60,70", "--hsv").value(), (HsvColor{144, 60, 70}));
  EXPECT_EQ(parse_hsv("144,60", "--hsv").error().message, "--hsv: expected H,S,V (three integers), got '144,60'");
  EXPECT_EQ(parse_hsv("a,1,2", "--hsv").error().message, "--hsv: expected H,S,V (three integers), got 'a,1,2'");
  EXPECT_EQ(parse_hsv("1,2,3,4", "--hsv").error().message, "--hsv: expected H,S,V (three integers), got '1,2,3,4'");
  EXPECT_EQ(parse_hsv("180,0,0", "--hsv").error().message, "--hsv: hue must be in 0..179, got 180");
  EXPECT_EQ(parse_hsv("0,256,0", "--hsv").error().message, "--hsv: saturation must be in 0..255, got 256");
  EXPECT_EQ(parse_hsv("0,0,-1", "--hsv").error().message, "--hsv: value must be in 0..255, got -1");
  EXPECT_EQ(validate(HsvRange{{0, 200, 0}, {10, 100, 255}}, "--hsv").error().message,
            "--hsv: lower saturation 200 is above upper 100");
  EXPECT_EQ(validate(HsvRange{{0, 0, 90}, {10, 255, 80}}, "--hsv").error().message,
            "--hsv: lower value 90 is above upper 80");
  EXPECT_TRUE(validate(HsvRange{{170, 0, 0}, {5, 255, 255}}, "--hsv").ok());
  EXPECT_EQ(parse_colour("violet", "--beacon").value(), (HsvColor{147, 220, 230}));
  EXPECT_EQ(parse_colour("10:20:30", "--beacon").value(), (HsvColor{10, 20, 30}));
  EXPECT_EQ(parse_colour("pink", "--beacon").error().message,
            "--beacon: unknown colour 'pink' (red, orange, yellow, green, cyan, blue, violet, magenta or H:S:V)");
  // Renderer and pipeline share OpenCV's conversion: a named colour survives the round trip.
  const HsvColor back = to_hsv(to_bgr(HsvColor{147, 220, 230}));
  EXPECT_NEAR(back.h, 147, 1);
  EXPECT_NEAR(back.s, 220, 2);
  EXPECT_NEAR(back.v, 230, 1);
}

}  // namespace
}  // namespace kickscope::vision
