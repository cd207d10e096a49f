// The camera-view renderer: field polygons in camera space, clipped against the view frustum and filled with
// OpenCV; a label image beside the colour image gives each target's visible pixels.
#include "kickscope/vision/render.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace kickscope::vision {

namespace {

constexpr int kShift = 4;  // fillPoly sub-pixel bits
constexpr double kScale = 1 << kShift;
constexpr double kMarginPx = 64.0;  // clip margin around the image
constexpr uint8_t kBallLabel = 255;
constexpr int kRobotSegments = 24;
constexpr int kBallSegments = 48;
constexpr double kBandM = 0.02;  // team-colour band round the top of a robot

struct Plane {
  Vec3 n;
  double d;
};

using Poly = std::vector<Vec3>;

Poly clip(const Poly& in, const Plane& p) {
  Poly out;
  if (in.empty()) return out;
  out.reserve(in.size() + 2);
  for (size_t i = 0; i < in.size(); ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % in.size()];
    const double da = p.n.dot(a) + p.d;
    const double db = p.n.dot(b) + p.d;
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (b - a) * (da / (da - db)));
  }
  return out;
}

cv::Scalar scalar(const Bgr& c) {
  return cv::Scalar(c.b, c.g, c.r);
}

/// Fills field-frame polygons into the colour and label images (either may be null).
class Painter {
 public:
  Painter(const Camera& camera, const Pose2& pose, cv::Mat* image, cv::Mat* labels)
      : camera_(camera), pose_(pose), image_(image), labels_(labels) {
    const CameraIntrinsics& k = camera.intrinsics;
    const double w = k.width_px;
    const double h = k.height_px;
    planes_ = {Plane{Vec3(0, 0, 1), -camera.near_m}, Plane{Vec3(k.fx_px, 0, k.cx_px + kMarginPx), 0.0},
               Plane{Vec3(-k.fx_px, 0, w + kMarginPx - k.cx_px), 0.0},
               Plane{Vec3(0, k.fy_px, k.cy_px + kMarginPx), 0.0},
               Plane{Vec3(0, -k.fy_px, h + kMarginPx - k.cy_px), 0.0}};
  }

  /// Projected outline (continuous pixel coordinates) of a field-frame polygon after clipping; empty if hidden.
  std::vector<Vec2> outline(const Poly& field_pts) const {
    Poly cam;
    cam.reserve(field_pts.size());
    for (const Vec3& p : field_pts) {
      const Vec2 r = field_to_robot(pose_, p.head<2>());
      cam.push_back(robot_to_camera(camera_, Vec3(r.x(), r.y(), p.z())));
    }
    for (const Plane& pl : planes_) cam = clip(cam, pl);
    std::vector<Vec2> px;
    if (cam.size() < 3) return px;
    const CameraIntrinsics& k = camera_.intrinsics;
    for (const Vec3& c : cam) px.emplace_back(k.cx_px + k.fx_px * c.x() / c.z(), k.cy_px + k.fy_px * c.y() / c.z());
    return px;
  }

  void fill(const Poly& field_pts, const Bgr& color, uint8_t label) const {
    const std::vector<Vec2> px = outline(field_pts);
    if (px.empty()) return;
    std::vector<cv::Point> pts;
    pts.reserve(px.size());
    // fillPoly puts integer coordinates at pixel centres; ours are at +0.5.
    for (const Vec2& p : px) {
      pts.emplace_back(static_cast<int>(std::lround((p.x() - 0.5) * kScale)),
                       static_cast<int>(std::lround((p.y() - 0.5) * kScale)));
    }
    const std::vector<std::vector<cv::Point>> polys{pts};
    if (image_ != nullptr) cv::fillPoly(*image_, polys, scalar(color), cv::LINE_8, kShift);
    if (labels_ != nullptr) cv::fillPoly(*labels_, polys, cv::Scalar(label), cv::LINE_8, kShift);
  }

  Vec3 eye_field() const {
    const Vec2 e = robot_to_field(pose_, Vec2(camera_.mount.forward_m, 0.0));
    return Vec3(e.x(), e.y(), camera_.mount.height_m);
  }

 private:
  const Camera& camera_;
  Pose2 pose_;
  cv::Mat* image_;
  cv::Mat* labels_;
  std::array<Plane, 5> planes_;
};

Poly floor_rect(double x0, double y0, double x1, double y1) {
  return {Vec3(x0, y0, 0), Vec3(x1, y0, 0), Vec3(x1, y1, 0), Vec3(x0, y1, 0)};
}

/// Field lines as thin floor rectangles inside the playing area's outer edges (field.h: length and width are
/// measured between the outer edges of the lines).
void draw_lines(const Painter& painter, const FieldGeometry& f, const Bgr& c) {
  const double hl = f.half_length();
  const double hw = f.half_width();
  const double lw = f.line_width_m;
  painter.fill(floor_rect(-hl, hw - lw, hl, hw), c, 0);
  painter.fill(floor_rect(-hl, -hw, hl, -hw + lw), c, 0);
  painter.fill(floor_rect(hl - lw, -hw, hl, hw), c, 0);
  painter.fill(floor_rect(-hl, -hw, -hl + lw, hw), c, 0);
  painter.fill(floor_rect(-0.5 * lw, -hw, 0.5 * lw, hw), c, 0);
  for (int side : {-1, 1}) {
    const Rect d = f.defense_area(side);
    const double front = side > 0 ? d.min_m.x() : d.max_m.x();
    painter.fill(floor_rect(front - 0.5 * lw, d.min_m.y(), front + 0.5 * lw, d.max_m.y()), c, 0);
    painter.fill(floor_rect(d.min_m.x(), d.max_m.y() - lw, d.max_m.x(), d.max_m.y()), c, 0);
    painter.fill(floor_rect(d.min_m.x(), d.min_m.y(), d.max_m.x(), d.min_m.y() + lw), c, 0);
  }
  const double r1 = f.center_circle_radius_m;
  const double r0 = std::max(0.0, r1 - lw);
  constexpr int kArcSegments = 64;
  for (int i = 0; i < kArcSegments; ++i) {
    const double a0 = 2.0 * std::numbers::pi * i / kArcSegments;
    const double a1 = 2.0 * std::numbers::pi * (i + 1) / kArcSegments;
    painter.fill({Vec3(r0 * std::cos(a0), r0 * std::sin(a0), 0), Vec3(r1 * std::cos(a0), r1 * std::sin(a0), 0),
                  Vec3(r1 * std::cos(a1), r1 * std::sin(a1), 0), Vec3(r0 * std::cos(a1), r0 * std::sin(a1), 0)},
                 c, 0);
  }
}

/// A convex solid: faces with outward normals, drawn when they face the eye.
struct Face {
  Poly pts;
  Vec3 normal;
  Bgr color;
  uint8_t label = 0;
};

void draw_faces(const Painter& painter, const std::vector<Face>& faces) {
  const Vec3 eye = painter.eye_field();
  for (const Face& f : faces) {
    if (f.normal.dot(eye - f.pts.front()) > 0.0) painter.fill(f.pts, f.color, f.label);
  }
}

std::vector<Face> box_faces(double x0, double x1, double y0, double y1, double h, const Bgr& c) {
  auto v = [&](double x, double y, double z) { return Vec3(x, y, z); };
  return {Face{{v(x0, y0, 0), v(x0, y1, 0), v(x0, y1, h), v(x0, y0, h)}, Vec3(-1, 0, 0), c},
          Face{{v(x1, y0, 0), v(x1, y1, 0), v(x1, y1, h), v(x1, y0, h)}, Vec3(1, 0, 0), c},
          Face{{v(x0, y0, 0), v(x1, y0, 0), v(x1, y0, h), v(x0, y0, h)}, Vec3(0, -1, 0), c},
          Face{{v(x0, y1, 0), v(x1, y1, 0), v(x1, y1, h), v(x0, y1, h)}, Vec3(0, 1, 0), c},
          Face{{v(x0, y0, h), v(x1, y0, h), v(x1, y1, h), v(x0, y1, h)}, Vec3(0, 0, 1), c}};
}

std::vector<Face> robot_faces(const SceneRobot& r) {
  std::vector<Face> faces;
  const double zb = std::max(0.0, r.height_m - kBandM);
  Poly cap;
  Poly disc;
  for (int i = 0; i < kRobotSegments; ++i) {
    const double a0 = r.orientation_rad + 2.0 * std::numbers::pi * i / kRobotSegments;
    const double a1 = r.orientation_rad + 2.0 * std::numbers::pi * (i + 1) / kRobotSegments;
    const Vec2 p0 = r.pos_m + r.radius_m * Vec2(std::cos(a0), std::sin(a0));
    const Vec2 p1 = r.pos_m + r.radius_m * Vec2(std::cos(a1), std::sin(a1));
    const double am = 0.5 * (a0 + a1);
    const Vec3 n(std::cos(am), std::sin(am), 0.0);
    faces.push_back(
        Face{{Vec3(p0.x(), p0.y(), 0), Vec3(p1.x(), p1.y(), 0), Vec3(p1.x(), p1.y(), zb), Vec3(p0.x(), p0.y(), zb)},
             n,
             r.body});
    faces.push_back(Face{{Vec3(p0.x(), p0.y(), zb), Vec3(p1.x(), p1.y(), zb), Vec3(p1.x(), p1.y(), r.height_m),
                          Vec3(p0.x(), p0.y(), r.height_m)},
                         n,
                         r.top});
    cap.emplace_back(p0.x(), p0.y(), r.height_m);
    const Vec2 q = r.pos_m + 0.5 * r.radius_m * Vec2(std::cos(a0), std::sin(a0));
    disc.emplace_back(q.x(), q.y(), r.height_m);
  }
  faces.push_back(Face{cap, Vec3(0, 0, 1), r.body});
  faces.push_back(Face{disc, Vec3(0, 0, 1), r.top});
  return faces;
}

/// The ball's outline is the circle where rays from the eye touch the sphere; shading: three nested copies of
/// it shrunk towards a highlight above the centre, each lighter.
struct BallShape {
  std::vector<Poly> rings;  ///< outline first
  std::vector<Bgr> colors;
};

std::optional<BallShape> ball_shape(const SceneBall& ball, const Vec3& eye) {
  const double r = ball.radius_m;
  const Vec3 c(ball.pos_m.x(), ball.pos_m.y(), ball.z_m + r);
  const Vec3 to_eye = eye - c;
  const double d = to_eye.norm();
  if (d <= r * 1.001) return std::nullopt;
  const Vec3 u = to_eye / d;
  const Vec3 centre = c + u * (r * r / d);
  const double rho = r * std::sqrt(1.0 - (r * r) / (d * d));
  Vec3 up = Vec3::UnitZ() - u * u.z();
  if (up.norm() < 1e-9) up = Vec3::UnitX();
  up.normalize();
  const Vec3 side = u.cross(up);
  const Vec3 highlight = centre + 0.4 * rho * up;
  BallShape shape;
  for (int k = 0; k < 4; ++k) {
    const double s = 1.0 - 0.22 * k;
    Poly ring;
    for (int i = 0; i < kBallSegments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kBallSegments;
      const Vec3 p = centre + rho * (std::cos(a) * up + std::sin(a) * side);
      ring.push_back(highlight + (p - highlight) * s);
    }
    shape.rings.push_back(std::move(ring));
    auto lift = [k](uint8_t v) { return static_cast<uint8_t>(std::min(255, v + 25 * k)); };
    shape.colors.push_back(Bgr{lift(ball.color.b), lift(ball.color.g), ball.color.r});
  }
  return shape;
}

/// Inner face of the boundary wall nearest to p: 0 = +x, 1 = -x, 2 = +y, 3 = -y.
int nearest_wall(const Rect& w, const Vec2& p) {
  const std::array<double, 4> d{std::abs(w.max_m.x() - p.x()), std::abs(p.x() - w.min_m.x()),
                                std::abs(w.max_m.y() - p.y()), std::abs(p.y() - w.min_m.y())};
  return static_cast<int>(std::min_element(d.begin(), d.end()) - d.begin());
}

/// The four corners of a beacon, slightly in front of the wall face.
Poly beacon_corners(const Scene& scene, const Beacon& b) {
  const Rect w = scene.field.wall_area();
  const Vec3 c = beacon_center(scene, b);
  const int face = nearest_wall(w, b.pos_m);
  const Vec3 along = face < 2 ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
  const Vec3 hw = 0.5 * b.width_m * along;
  const Vec3 hh(0, 0, 0.5 * b.height_m);
  return {c - hw - hh, c + hw - hh, c + hw + hh, c - hw + hh};
}

uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

void apply_noise(cv::Mat& image, const LightingNoise& n, uint64_t frame_index) {
  cv::RNG rng(mix(n.seed ^ mix(frame_index)));
  const double gain = 1.0 + rng.gaussian(1.0) * n.contrast_sigma;
  const double offset = rng.gaussian(1.0) * n.brightness_sigma;
  cv::Mat f;
  image.convertTo(f, CV_32FC3, gain, 128.0 * (1.0 - gain) + offset);
  if (n.vignetting > 0.0) {
    const double cx = 0.5 * f.cols;
    const double cy = 0.5 * f.rows;
    const double r2max = cx * cx + cy * cy;
    for (int y = 0; y < f.rows; ++y) {
      auto* row = f.ptr<cv::Vec3f>(y);
      for (int x = 0; x < f.cols; ++x) {
        const double dx = x + 0.5 - cx;
        const double dy = y + 0.5 - cy;
        row[x] *= static_cast<float>(1.0 - n.vignetting * (dx * dx + dy * dy) / r2max);
      }
    }
  }
  if (n.pixel_sigma > 0.0) {
    cv::Mat noise(f.size(), CV_32FC3);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, n.pixel_sigma);
    f += noise;
  }
  f.convertTo(image, CV_8UC3);
}

}  // namespace

SceneStyle default_style(const FieldGeometry& field) {
  SceneStyle s;
  if (field.kind == FieldKind::kRoboCupJunior) {
    s.wall_height_m = 0.22;
    s.goal_pos = Bgr{0, 220, 240};
    s.goal_neg = Bgr{220, 90, 0};
  }
  return s;
}

Vec3 beacon_center(const Scene& scene, const Beacon& b) {
  const Rect w = scene.field.wall_area();
  constexpr double kOffM = 0.001;  // in front of the wall face
  const double z = b.center_z_m ? *b.center_z_m : std::max(0.5 * scene.style.wall_height_m, 0.5 * b.height_m);
  const double x = std::clamp(b.pos_m.x(), w.min_m.x(), w.max_m.x());
  const double y = std::clamp(b.pos_m.y(), w.min_m.y(), w.max_m.y());
  switch (nearest_wall(w, b.pos_m)) {
    case 0:
      return Vec3(w.max_m.x() - kOffM, y, z);
    case 1:
      return Vec3(w.min_m.x() + kOffM, y, z);
    case 2:
      return Vec3(x, w.max_m.y() - kOffM, z);
    default:
      return Vec3(x, w.min_m.y() + kOffM, z);
  }
}

RenderedFrame render_view(const Scene& scene, const Camera& camera, const Pose2& pose, const LightingNoise& noise,
                          uint64_t frame_index) {
  const SceneStyle& st = scene.style;
  const FieldGeometry& f = scene.field;
  // Everything is drawn with a camera of `ss` times the resolution; pixel (i, j) of the image covers the samples
  // [ss i, ss (i + 1)) x [ss j, ss (j + 1)) (the continuous coordinates of camera.h scale exactly).
  const int ss = std::max(1, st.supersample);
  Camera big = camera;
  big.intrinsics.width_px *= ss;
  big.intrinsics.height_px *= ss;
  big.intrinsics.fx_px *= ss;
  big.intrinsics.fy_px *= ss;
  big.intrinsics.cx_px *= ss;
  big.intrinsics.cy_px *= ss;
  const CameraIntrinsics& k = big.intrinsics;
  RenderedFrame out;
  cv::Mat image(k.height_px, k.width_px, CV_8UC3, scalar(st.background));
  cv::Mat labels(k.height_px, k.width_px, CV_8UC1, cv::Scalar(0));
  const Painter painter(big, pose, &image, &labels);

  const Rect w = f.wall_area();
  painter.fill(floor_rect(w.min_m.x(), w.min_m.y(), w.max_m.x(), w.max_m.y()), st.floor, 0);
  draw_lines(painter, f, st.line);
  // From inside the walls no face of the boundary hides another, nor anything inside (the area is convex).
  const double h = st.wall_height_m;
  const double x0 = w.min_m.x(), x1 = w.max_m.x(), y0 = w.min_m.y(), y1 = w.max_m.y();
  painter.fill({Vec3(x1, y0, 0), Vec3(x1, y1, 0), Vec3(x1, y1, h), Vec3(x1, y0, h)}, st.wall, 0);
  painter.fill({Vec3(x0, y0, 0), Vec3(x0, y1, 0), Vec3(x0, y1, h), Vec3(x0, y0, h)}, st.wall, 0);
  painter.fill({Vec3(x0, y1, 0), Vec3(x1, y1, 0), Vec3(x1, y1, h), Vec3(x0, y1, h)}, st.wall, 0);
  painter.fill({Vec3(x0, y0, 0), Vec3(x1, y0, 0), Vec3(x1, y0, h), Vec3(x0, y0, h)}, st.wall, 0);
  for (size_t i = 0; i < scene.beacons.size(); ++i) {
    painter.fill(beacon_corners(scene, scene.beacons[i]), to_bgr(scene.beacons[i].color),
                 static_cast<uint8_t>(1 + std::min<size_t>(i, 253)));
  }

  // Solids far to near.
  const Vec3 eye = painter.eye_field();
  std::vector<std::pair<double, std::function<void()>>> solids;
  for (int side : {-1, 1}) {
    const GoalMouth g = f.goal(side);
    const double gx = g.center_m.x();
    const double hw = 0.5 * f.goal_width_m;
    const double t = st.goal_wall_thickness_m;
    const double back0 = gx + side * f.goal_depth_m;
    const double back1 = back0 + side * t;
    const Bgr c = side > 0 ? st.goal_pos : st.goal_neg;
    const std::array<std::vector<Face>, 3> boxes{
        box_faces(std::min(back0, back1), std::max(back0, back1), -hw - t, hw + t, f.goal_height_m, c),
        box_faces(std::min(gx, back0), std::max(gx, back0), hw, hw + t, f.goal_height_m, c),
        box_faces(std::min(gx, back0), std::max(gx, back0), -hw - t, -hw, f.goal_height_m, c)};
    for (const auto& faces : boxes) {
      Vec3 centre = Vec3::Zero();
      for (const Face& fc : faces) centre += fc.pts.front();
      centre /= static_cast<double>(faces.size());
      solids.emplace_back((centre - eye).norm(), [&painter, faces] { draw_faces(painter, faces); });
    }
  }
  for (const SceneRobot& r : scene.robots) {
    const double dist = (Vec3(r.pos_m.x(), r.pos_m.y(), 0.5 * r.height_m) - eye).norm();
    solids.emplace_back(dist, [&painter, faces = robot_faces(r)] { draw_faces(painter, faces); });
  }
  std::optional<BallShape> ball;
  if (scene.ball) ball = ball_shape(*scene.ball, eye);
  if (ball) {
    const Vec3 c(scene.ball->pos_m.x(), scene.ball->pos_m.y(), scene.ball->z_m + scene.ball->radius_m);
    solids.emplace_back((c - eye).norm(), [&painter, &ball] {
      for (size_t i = 0; i < ball->rings.size(); ++i) painter.fill(ball->rings[i], ball->colors[i], kBallLabel);
    });
  }
  std::stable_sort(solids.begin(), solids.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& s : solids) s.second();

  // Truth: projected centres, visibility from the label image against each target drawn alone.
  cv::Mat alone(k.height_px, k.width_px, CV_8UC1);
  const Painter solo(big, pose, nullptr, &alone);
  const int samples = ss * ss;
  auto view_of = [&](const Poly& outline, const Vec3& centre, uint8_t label) {
    TargetView v;
    const auto c = project_field_point(camera, pose, centre);
    v.in_front = c.has_value();
    if (c) v.center_px = *c;
    v.fully_in_image = v.in_front;
    for (const Vec3& p : outline) {
      const auto q = project_field_point(camera, pose, p);
      if (!q || !in_image(camera, *q)) v.fully_in_image = false;
    }
    alone.setTo(0);
    solo.fill(outline, Bgr{}, 1);
    v.unoccluded_px = (cv::countNonZero(alone) + samples / 2) / samples;
    v.visible_px = (cv::countNonZero(labels == label) + samples / 2) / samples;
    return v;
  };
  for (size_t i = 0; i < scene.beacons.size(); ++i) {
    out.beacons.push_back(view_of(beacon_corners(scene, scene.beacons[i]), beacon_center(scene, scene.beacons[i]),
                                  static_cast<uint8_t>(1 + std::min<size_t>(i, 253))));
  }
  if (scene.ball) {
    const Vec3 c(scene.ball->pos_m.x(), scene.ball->pos_m.y(), scene.ball->z_m + scene.ball->radius_m);
    out.ball = ball ? view_of(ball->rings.front(), c, kBallLabel) : TargetView{};
  }
  if (ss > 1) {
    cv::resize(image, out.bgr, cv::Size(camera.intrinsics.width_px, camera.intrinsics.height_px), 0.0, 0.0,
               cv::INTER_AREA);
  } else {
    out.bgr = image;
  }
  apply_noise(out.bgr, noise, frame_index);
  return out;
}

}  // namespace kickscope::vision
