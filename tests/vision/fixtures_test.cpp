// The image fixtures in data/vision/ are renders of fixed scenes: this test re-renders them and compares, so the
// fixtures stay what the renderer draws (KICKSCOPE_WRITE_VISION_FIXTURES=1 rewrites them and truth.csv).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "kickscope/reports/image_io.h"
#include "kickscope/vision/render.h"

namespace kickscope::vision {
namespace {

struct Fixture {
  std::string file;
  Pose2 pose;
  std::optional<HsvColor> beacon;  ///< at (5.2, 1.2), 0.12 x 0.06 m
  int width_px;
  int height_px;
  bool extras;  ///< a robot and the ball in view
};

/// Robot at (2.5, 1.0) looking at the beacon on the +x wall of a Division B field: bearing atan2(0.2, 2.7).
const std::vector<Fixture>& fixtures() {
  static const std::vector<Fixture> f{
      {"beacon_violet.png", {Vec2(2.5, 1.0), 0.1}, HsvColor{147, 220, 230}, 160, 120, true},
      {"beacon_violet.jpg", {Vec2(2.5, 1.0), 0.1}, HsvColor{147, 220, 230}, 160, 120, true},
      {"no_beacon.png", {Vec2(2.5, 1.0), 1.3}, HsvColor{147, 220, 230}, 160, 120, true},
      {"red_beacon.png", {Vec2(2.5, 1.0), -0.15}, HsvColor{178, 230, 230}, 160, 120, true},
      {"wall.png", {Vec2(0.0, 2.0), 1.5}, std::nullopt, 320, 240, false},
  };
  return f;
}

RenderedFrame render_fixture(const Fixture& fx) {
  Scene scene;
  scene.field = ssl_2024::division_b();
  scene.style = default_style(scene.field);
  if (fx.beacon) {
    Beacon b;
    b.pos_m = Vec2(5.2, 1.2);
    b.width_m = 0.12;
    b.height_m = 0.06;
    b.color = *fx.beacon;
    scene.beacons.push_back(b);
  }
  if (fx.extras) {
    scene.robots.push_back(SceneRobot{Vec2(3.4, 0.1), 0.5});
    scene.ball = SceneBall{Vec2(3.2, 1.3)};
  }
  return render_view(scene, default_camera(fx.width_px, fx.height_px), fx.pose, LightingNoise{6.0, 0.05, 3.0, 0.2, 5});
}

std::string data_path(const std::string& file) {
  return std::string(KICKSCOPE_DATA_DIR) + "/vision/" + file;
}

TEST(VisionFixtures, AreWhatTheRendererDraws) {
  const bool write = std::getenv("KICKSCOPE_WRITE_VISION_FIXTURES") != nullptr;
  std::ofstream truth;
  if (write) {
    truth.open(data_path("truth.csv"));
    truth << "file,robot_x_m,robot_y_m,robot_theta_rad,beacon_visible,beacon_u_px,beacon_v_px\n";
  }
  for (const Fixture& fx : fixtures()) {
    const RenderedFrame f = render_fixture(fx);
    const bool jpeg = fx.file.ends_with(".jpg");
    if (write) {
      if (jpeg) {
        ASSERT_TRUE(reports::write_jpeg(data_path(fx.file), f.bgr, 90));
      } else {
        ASSERT_TRUE(reports::write_png(data_path(fx.file), f.bgr));
      }
      truth << fx.file << "," << fx.pose.pos_m.x() << "," << fx.pose.pos_m.y() << "," << fx.pose.theta_rad << ",";
      if (f.beacons.empty()) {
        truth << ",,\n";
      } else {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%d,%.2f,%.2f\n", f.beacons[0].visible() ? 1 : 0, f.beacons[0].center_px.x(),
                      f.beacons[0].center_px.y());
        truth << buf;
      }
      continue;
    }
    const auto read = reports::read_image(data_path(fx.file));
    ASSERT_TRUE(read) << read.error().message;
    const cv::Mat& stored = *read;
    ASSERT_EQ(stored.size(), f.bgr.size());
    // PNG is lossless (differences only from libm rounding at polygon edges); JPEG at quality 90 is not.
    const double mean_diff = cv::norm(stored, f.bgr, cv::NORM_L1) / static_cast<double>(stored.total() * 3);
    EXPECT_LT(mean_diff, jpeg ? 3.0 : 0.05) << fx.file;
  }
}

}  // namespace
}  // namespace kickscope::vision
