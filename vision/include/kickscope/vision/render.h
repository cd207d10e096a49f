// What a robot's own camera sees: a perspective render (OpenCV drawing, no assets) of the field, its walls and
// goals, the ball, other robots and coloured beacons on the wall, with seeded lighting noise, plus the truth
// about where each target appears in the image.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "kickscope/core/field.h"
#include "kickscope/vision/camera.h"
#include "kickscope/vision/color.h"

namespace kickscope::vision {

/// A robot other than the observer: a dark cylinder with a band of its team colour round the top and a cap.
struct SceneRobot {
  Vec2 pos_m = Vec2::Zero();
  double orientation_rad = 0.0;
  double radius_m = 0.09;
  double height_m = 0.15;
  Bgr body{30, 30, 30};
  Bgr top{0, 220, 240};  ///< yellow
};

struct SceneBall {
  Vec2 pos_m = Vec2::Zero();
  double z_m = 0.0;  ///< height of the ball's lowest point above the floor
  double radius_m = 0.0215;
  Bgr color{0, 110, 255};  ///< orange (hue 13)
};

/// A coloured rectangle on the inner face of the boundary wall nearest to `pos_m` (field frame; snapped onto that
/// face), `width_m` along the wall and `height_m` tall, its centre `center_z_m` above the floor (default: the
/// middle of the wall, or half the beacon height when it is taller than the wall).
struct Beacon {
  Vec2 pos_m = Vec2::Zero();
  double width_m = 0.1;
  double height_m = 0.06;
  std::optional<double> center_z_m;
  HsvColor color{147, 220, 230};
};

/// Colours and wall height. SSL: black boundary wall 0.10 m, light grey goal walls; RoboCupJunior: matte black
/// walls 0.22 m, yellow goal at +x and blue at -x (sim-field-control.md section 5).
struct SceneStyle {
  double wall_height_m = 0.10;
  Bgr floor{40, 140, 40};
  Bgr line{240, 240, 240};
  Bgr wall{20, 20, 20};
  Bgr goal_pos{175, 175, 175};  ///< goal at +x
  Bgr goal_neg{175, 175, 175};  ///< goal at -x
  Bgr background{150, 140, 130};
  double goal_wall_thickness_m = 0.02;
  /// Each image pixel is the mean of supersample x supersample rendered samples (a camera integrates light over
  /// the pixel's area; cv::fillPoly alone fills every pixel a polygon touches, growing each edge by half a pixel).
  int supersample = 3;
};

SceneStyle default_style(const FieldGeometry& field);

/// Everything a frame shows; no simulator types, so logs, the simulator or a test can fill it.
struct Scene {
  FieldGeometry field;
  SceneStyle style;
  std::vector<SceneRobot> robots;  ///< not the observer
  std::optional<SceneBall> ball;
  std::vector<Beacon> beacons;
};

/// Lighting noise per frame, all seeded from (seed, frame index): global contrast gain ~ N(1, contrast_sigma),
/// brightness offset ~ N(0, brightness_sigma) grey levels, per-pixel gaussian noise of pixel_sigma grey levels,
/// and vignetting (gain 1 - vignetting * (r / r_corner)^2).
struct LightingNoise {
  double brightness_sigma = 0.0;
  double contrast_sigma = 0.0;
  double pixel_sigma = 0.0;
  double vignetting = 0.0;
  uint64_t seed = 1;
};

/// Where a target (beacon or ball) appears. `center_px`: projection of its 3D centre (continuous pixel
/// coordinates, camera.h), valid when `in_front`. `unoccluded_px`: pixels it covers drawn alone; `visible_px`:
/// those not hidden by nearer objects in the frame.
struct TargetView {
  bool in_front = false;
  bool fully_in_image = false;
  Vec2 center_px = Vec2::Zero();
  int unoccluded_px = 0;
  int visible_px = 0;
  /// In front, entirely inside the image and at least 90 % unoccluded: what a detector should find.
  bool visible() const {
    return in_front && fully_in_image && unoccluded_px > 0 && visible_px * 10 >= unoccluded_px * 9;
  }
};

struct RenderedFrame {
  cv::Mat bgr;  ///< CV_8UC3, camera resolution
  std::vector<TargetView> beacons;
  std::optional<TargetView> ball;
};

/// Renders the view of `camera` on a robot at `pose` (at `style.supersample` times the resolution, then
/// averaged down with cv::INTER_AREA, then the noise). Floor, lines and walls first, then the solids (goal walls,
/// robots, ball) far to near (painter's algorithm); polygons are clipped against the near plane and the image
/// border (with a margin) in camera space before projection. Deterministic for equal inputs.
RenderedFrame render_view(const Scene& scene, const Camera& camera, const Pose2& pose, const LightingNoise& noise = {},
                          uint64_t frame_index = 0);

/// Centre of a beacon in the field frame (x, y on the wall face, z above the floor), as render_view draws it.
Vec3 beacon_center(const Scene& scene, const Beacon& beacon);

}  // namespace kickscope::vision
