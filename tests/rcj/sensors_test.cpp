// The RoboCupJunior robot's simulated sensors on hand-made geometry: sonar cones, compass, camera, line modules.
#include <gtest/gtest.h>

#include <cmath>

#include "kickscope/core/units.h"
#include "kickscope/sim/rcj_sensors.h"

namespace kickscope::sim {
namespace {

constexpr double kCone = 0.2617994;  // 15 degrees

/// The nearest hit over a dense fan of rays across the cone (the reference for the exact computation).
std::optional<double> brute_force(const Vec2& o, double axis, const std::vector<SonarSegment>& faces,
                                  const std::vector<SonarCircle>& circles) {
  std::optional<double> best;
  for (int k = 0; k <= 1000; ++k) {
    const double a = axis - 0.5 * kCone + kCone * k / 1000.0;
    const Vec2 u(std::cos(a), std::sin(a));
    // March finely along the ray.
    for (double t = 0.0; t < (best ? *best : 3.0); t += 0.0005) {
      const Vec2 p = o + t * u;
      bool hit = false;
      for (const SonarCircle& c : circles) hit = hit || (p - c.center_m).norm() <= c.radius_m;
      for (const SonarSegment& s : faces) {
        const Vec2 e = s.b_m - s.a_m;
        const double q = std::clamp((p - s.a_m).dot(e) / e.squaredNorm(), 0.0, 1.0);
        hit = hit || (p - (s.a_m + q * e)).norm() < 0.0005;
      }
      if (hit) {
        if (!best || t < *best) best = t;
        break;
      }
    }
  }
  return best;
}

RcjWorld world_with(const std::vector<std::pair<Vec2, double>>& poses) {
  RcjWorld w(rcj_2024::soccer_field(), RcjRobotParams{}, rcj_ball_params());
  for (size_t i = 0; i < poses.size(); ++i) {
    RcjRobot r;
    r.id = static_cast<uint32_t>(i);
    w.robots().push_back(r);
    w.place_robot(i, poses[i].first, poses[i].second);
  }
  w.place_ball(Vec2(-1.0, -0.8));
  return w;
}

TEST(RcjSonar, WallsAtTheCentre) {
  const RcjWorld w = world_with({{Vec2::Zero(), 0.0}});
  const auto faces = rcj_sonar_faces(w.walls());
  const auto r = true_sonar_ranges(w, 0, faces);
  // From the mount circle (0.08 m). Straight ahead is the goal: its back wall's inner face at 1.095 + 0.074.
  ASSERT_TRUE(r[0]);
  EXPECT_NEAR(*r[0], 1.169 - 0.08, 1e-6);  // float geometry
  ASSERT_TRUE(r[3]);                       // left: wall at y = 0.91
  EXPECT_NEAR(*r[3], 0.91 - 0.08, 1e-6);
  ASSERT_TRUE(r[9]);
  EXPECT_NEAR(*r[9], 0.91 - 0.08, 1e-6);
  ASSERT_TRUE(r[6]);
  EXPECT_NEAR(*r[6], 1.169 - 0.08, 1e-6);
}

TEST(RcjSonar, BesideTheGoalSeesTheWall) {
  const RcjWorld w = world_with({{Vec2(0.5, 0.6), 0.0}});
  const auto faces = rcj_sonar_faces(w.walls());
  const auto r = true_sonar_ranges(w, 0, faces);
  ASSERT_TRUE(r[0]);
  EXPECT_NEAR(*r[0], 1.215 - 0.58, 1e-6);
  // Sonar 1 looks 30 degrees left: the side wall at y = 0.91 along its axis is 0.31 / sin 30 away, but the
  // cone's nearer edge (37.5 degrees) hits it sooner.
  ASSERT_TRUE(r[1]);
  const Vec2 mount = Vec2(0.5, 0.6) + 0.08 * Vec2(std::cos(deg_to_rad(30)), std::sin(deg_to_rad(30)));
  EXPECT_NEAR(*r[1], (0.91 - mount.y()) / std::sin(deg_to_rad(37.5)), 1e-6);
}

TEST(RcjSonar, SeesAnotherRobot) {
  const RcjWorld w = world_with({{Vec2::Zero(), 0.0}, {Vec2(0.5, 0.0), 0.0}});
  const auto r = true_sonar_ranges(w, 0, rcj_sonar_faces(w.walls()));
  ASSERT_TRUE(r[0]);
  EXPECT_NEAR(*r[0], 0.5 - 0.09 - 0.08, 1e-6);
}

TEST(RcjSonar, ConeMatchesARayFan) {
  const std::vector<SonarSegment> faces = {{Vec2(1.0, -1.0), Vec2(1.2, 1.0)}, {Vec2(0.4, 0.3), Vec2(0.9, 0.05)}};
  const std::vector<SonarCircle> circles = {{Vec2(0.5, 0.1), 0.09}, {Vec2(0.3, -0.2), 0.09}};
  for (double axis : {0.0, 0.1, 0.25, -0.3, -0.6}) {
    const auto exact = sonar_cone_range(Vec2::Zero(), axis, kCone, faces, circles, 3.0);
    const auto fan = brute_force(Vec2::Zero(), axis, faces, circles);
    ASSERT_EQ(exact.has_value(), fan.has_value()) << axis;
    if (exact) {
      EXPECT_NEAR(*exact, *fan, 0.002) << axis;
    }
  }
}

TEST(RcjSonar, OnlyInsideTheCone) {
  const std::vector<SonarSegment> none;
  // A robot whose edge is at 7 degrees off the axis is seen, one at 9 degrees is not (half cone 7.5 degrees).
  const double d = 1.0;
  const double r = 0.09;
  auto at = [&](double edge_deg) {
    const double centre = deg_to_rad(edge_deg) + std::asin(r / d);
    return std::vector<SonarCircle>{{d * Vec2(std::cos(centre), std::sin(centre)), r}};
  };
  EXPECT_TRUE(sonar_cone_range(Vec2::Zero(), 0.0, kCone, none, at(7.0), 3.0));
  EXPECT_FALSE(sonar_cone_range(Vec2::Zero(), 0.0, kCone, none, at(9.0), 3.0));
  // Beyond the maximum range: no echo.
  EXPECT_FALSE(sonar_cone_range(Vec2::Zero(), 0.0, kCone, {{Vec2(3.5, -1), Vec2(3.5, 1)}}, {}, 3.0));
}

TEST(RcjSonar, NoisyReadingsStayNearTheTruth) {
  RcjSensorNoise noise;
  noise.sonar_crosstalk_rate = 0.0;
  const RcjWorld w = world_with({{Vec2::Zero(), 0.0}});
  const auto faces = rcj_sonar_faces(w.walls());
  RcjSensorModel model(noise, 5);
  int lost = 0;
  for (int k = 0; k < 200; ++k) {
    const auto s = model.read(w, 0, faces, 0.05 * k, 0.05);
    if (s.sonar_range_m[3] <= 0.0f) {
      ++lost;
      continue;
    }
    EXPECT_NEAR(s.sonar_range_m[3], 0.83, 0.06);
  }
  EXPECT_GT(lost, 0);  // 2 % of 200 readings
  EXPECT_LT(lost, 15);
}

TEST(RcjSonar, CrosstalkTakesAnEarlierNeighbourEcho) {
  RcjSensorNoise noise;
  noise.sonar_crosstalk_rate = 1.0;
  noise.sonar_loss_rate = 0.0;
  noise.sonar_sigma_m = 0.0;
  noise.sonar_sigma_rel = 0.0;
  // Robot near the left wall facing +x: sonars 2, 3, 4 see the wall at about 0.1 m, 0 and 1 see farther.
  const RcjWorld w = world_with({{Vec2(0.0, 0.73), 0.0}});
  const auto faces = rcj_sonar_faces(w.walls());
  const auto truth = true_sonar_ranges(w, 0, faces);
  RcjSensorModel model(noise, 1);
  const auto s = model.read(w, 0, faces, 0.0, 0.01);
  // Sonar 1 takes the shortest of its neighbours' echoes (sonar 3's, two positions away).
  EXPECT_NEAR(s.sonar_range_m[1], *truth[3], 1e-6);
  EXPECT_LT(s.sonar_range_m[1], *truth[1] - 0.05);
}

TEST(RcjCompass, BiasGrowsWithMotorDuty) {
  RcjSensorNoise noise;
  noise.compass_sigma_rad = 0.0;
  Rng rng(1);
  EXPECT_NEAR(compass_reading(0.5, {0, 0, 0, 0}, noise, rng), 0.5, 1e-12);
  EXPECT_NEAR(compass_reading(0.5, {1, -1, 1, -1}, noise, rng), 0.5 + 4 * deg_to_rad(1.5), 1e-12);
  EXPECT_NEAR(compass_reading(0.5, {0.5f, 0, 0, 0}, noise, rng), 0.5 + 0.5 * deg_to_rad(1.5), 1e-7);
  // Wrapped to [-pi, pi).
  EXPECT_NEAR(compass_reading(kPi - 0.01, {1, 1, 1, 1}, noise, rng), -kPi - 0.01 + 4 * deg_to_rad(1.5), 1e-9);
}

TEST(RcjCamera, BallStraightAheadIsCentred) {
  const firmware::rcj::CameraModel cam;
  const double d = 0.5;
  const double br = 0.021;
  const double tilt = std::atan2(br - cam.height_m, d);  // the optical axis through the ball centre
  const auto blob = project_ball(cam, tilt, Vec2(d, 0.0), br);
  ASSERT_TRUE(blob);
  EXPECT_NEAR(blob->x_px, 160.0, 1e-9);
  EXPECT_NEAR(blob->y_px, 100.0, 1e-9);
  const double fy = 100.0 / std::tan(0.5 * cam.vfov_rad);
  const double depth = std::hypot(d, cam.height_m - br);
  EXPECT_NEAR(blob->height_px, 2 * br * fy / depth, 1e-9);
  EXPECT_NEAR(blob->height_px, 18.8, 0.1);  // fy = 230.0 px, depth 0.514 m
}

TEST(RcjCamera, LevelCameraSeesANearBallLowInTheImage) {
  const firmware::rcj::CameraModel cam;
  const auto blob = project_ball(cam, 0.0, Vec2(1.0, 0.0), 0.021);
  ASSERT_TRUE(blob);
  // 0.119 m below the axis at 1 m depth: fy * 0.119 below the centre.
  EXPECT_NEAR(blob->y_px, 100.0 + 100.0 / std::tan(0.5 * cam.vfov_rad) * 0.119, 1e-6);
  // A ball to the left appears left of the centre.
  const auto left = project_ball(cam, 0.0, Vec2(1.0, 0.2), 0.021);
  ASSERT_TRUE(left);
  EXPECT_LT(left->x_px, 160.0);
}

TEST(RcjCamera, OutsideTheFieldOfViewNotSeen) {
  const firmware::rcj::CameraModel cam;
  EXPECT_FALSE(project_ball(cam, 0.0, Vec2(0.0, 1.0), 0.021));   // 90 degrees left
  EXPECT_FALSE(project_ball(cam, 0.0, Vec2(-1.0, 0.0), 0.021));  // behind
  EXPECT_FALSE(project_ball(cam, 0.0, Vec2(1.0, 0.9), 0.021));   // 42 degrees left: hfov is +-37.5
  EXPECT_FALSE(project_ball(cam, 0.2, Vec2(0.3, 0.0), 0.021));   // tilted up, the near ball is below the image
}

TEST(RcjCamera, AnotherRobotOccludesTheBall) {
  RcjSensorNoise noise;
  noise.camera_miss_rate = 0.0;
  RcjWorld w = world_with({{Vec2(-0.5, 0.0), 0.0}, {Vec2(0.0, 0.0), 0.0}});
  w.place_ball(Vec2(0.5, 0.0));
  const auto faces = rcj_sonar_faces(w.walls());
  RcjSensorModel model(noise, 1);
  EXPECT_FALSE(model.read(w, 0, faces, 0.0, 0.01).ball_seen);
  w.place_robot(1, Vec2(0.0, 0.5), 0.0);
  EXPECT_TRUE(model.read(w, 0, faces, 0.01, 0.01).ball_seen);
}

TEST(RcjCamera, ServoFollowsAtItsRate) {
  RcjSensorNoise noise;
  RcjWorld w = world_with({{Vec2::Zero(), 0.0}});
  w.robots()[0].command.camera_tilt_cmd_rad = -0.5f;
  const auto faces = rcj_sonar_faces(w.walls());
  RcjSensorModel model(noise, 1);
  EXPECT_NEAR(model.read(w, 0, faces, 0.0, 0.01).camera_tilt_rad, -0.1047, 1e-4);
  for (int k = 1; k < 10; ++k) model.read(w, 0, faces, 0.01 * k, 0.01);
  EXPECT_NEAR(model.tilt_rad(), -0.5, 1e-9);
  // Commands beyond the servo's travel are clamped (-45 degrees).
  w.robots()[0].command.camera_tilt_cmd_rad = -2.0f;
  for (int k = 0; k < 50; ++k) model.read(w, 0, faces, 0.1 + 0.01 * k, 0.01);
  EXPECT_NEAR(model.tilt_rad(), -0.7853982, 1e-6);
}

TEST(RcjLines, OuterAndPenaltyLines) {
  const FieldGeometry f = rcj_2024::soccer_field();
  EXPECT_TRUE(on_white_line(f, Vec2(1.09, 0.5)));    // goal line (outer line)
  EXPECT_TRUE(on_white_line(f, Vec2(0.0, -0.785)));  // touch line
  EXPECT_FALSE(on_white_line(f, Vec2(0.0, 0.0)));
  EXPECT_FALSE(on_white_line(f, Vec2(0.0, 0.85)));   // outer area
  EXPECT_TRUE(on_white_line(f, Vec2(-0.85, 0.1)));   // penalty-area front at 1.095 - 0.25
  EXPECT_TRUE(on_white_line(f, Vec2(0.95, 0.395)));  // penalty-area side
  EXPECT_FALSE(on_white_line(f, Vec2(0.95, 0.2)));   // inside the penalty area
}

TEST(RcjLines, ModulesSeeTheLineUnderThem) {
  RcjSensorNoise noise;
  // Facing +y with the front module (0.063 m ahead) over the touch line at y = 0.78 .. 0.79.
  const RcjWorld w = world_with({{Vec2(0.0, 0.785 - 0.063), kPi / 2}});
  RcjSensorModel model(noise, 1);
  const auto s = model.read(w, 0, rcj_sonar_faces(w.walls()), 0.0, 0.01);
  EXPECT_TRUE(s.line[0]);
  EXPECT_FALSE(s.line[1]);
  EXPECT_FALSE(s.line[2]);
}

}  // namespace
}  // namespace kickscope::sim
