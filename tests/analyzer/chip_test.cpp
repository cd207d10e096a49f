// A chip seen as SSL-Vision sees it (no height: along the camera's ray, away from the camera) is its kicker's
// chipped kick.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "kickscope/analyzer/match_analyzer.h"
#include "kickscope/core/field.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {
namespace {

constexpr double kCamHeightM = 4.0;
const Vec2 kCam0(-2.5, 0.0);  // Division B's camera over the -x half, 4 m up

/// Where the camera sees a ball at `pos` and height `z` (its ray through the ball meets the ground).
Vec2 seen_on_ground(const Vec2& pos, double z) {
  return kCam0 + (pos - kCam0) * (kCamHeightM / (kCamHeightM - z));
}

/// Yellow 0 at (-2.6, 2.7) facing +x chips the ball from its front at 2.5 m/s along x, rising at `vz_mps`,
/// `launch_s` after the start; camera 0 sees it 2.7 m to the side of it: a chip that rises at 3 m/s is seen
/// leaving 40 degrees off the heading (the 0.6 rad cone of a flat kick).
MatchResult chip_seen_by_one_camera(double vz_mps, double launch_s, std::optional<Vec2> blue_at = std::nullopt) {
  MatchAnalyzer a{AnalysisConfig{}};
  GeometryPacket g;
  g.field = ssl_2024::division_b();
  CameraCalibration c;
  c.camera_id = 0;
  c.derived_camera_world_t_m = Vec3(kCam0.x(), kCam0.y(), kCamHeightM);
  g.calibrations.push_back(c);
  a.add_geometry(g);
  RefereeMessage m;
  m.packet_t_s = 1000.0;
  m.command = Command::kForceStart;
  m.command_counter = 1;
  a.add_referee(m);
  const Vec2 robot(-2.6, 2.7);
  const Vec2 p0 = robot + Vec2(0.09 + 0.0215, 0.0);
  for (int i = 0; i < 60; ++i) {
    const double t = i / 60.0;
    const double tau = t - launch_s;
    Vec2 ball = p0;
    double z = 0.0;
    if (tau > 0.0) {
      ball = p0 + Vec2(2.5, 0.0) * tau;
      z = std::max(0.0, vz_mps * tau - 0.5 * 9.81 * tau * tau);
    }
    DetectionFrame f;
    f.camera_id = 0;
    f.frame_number = static_cast<uint32_t>(i);
    f.t_capture_s = 1000.0 + t;
    f.t_sent_s = f.t_capture_s + 0.005;
    BallDetection b;
    b.confidence = 0.9;
    // +-1 mm of deterministic jitter: a measured path is never exact.
    b.pos_m = seen_on_ground(ball, z) + Vec2(0.001 * ((i % 3) - 1), 0.001 * ((i % 2) * 2 - 1));
    f.balls.push_back(b);
    RobotDetection r;
    r.team = TeamColor::kYellow;
    r.id = 0;
    r.confidence = 0.95;
    r.pos_m = robot;
    r.orientation_rad = 0.0;
    r.height_m = 0.15;
    f.robots.push_back(r);
    if (blue_at) {
      r.team = TeamColor::kBlue;
      r.pos_m = *blue_at;
      r.orientation_rad = kPi;
      f.robots.push_back(r);
    }
    a.add_detection(f);
  }
  return a.finish();
}

TEST(chip, a_chip_seen_off_the_heading_is_its_kickers_chipped_kick) {
  const MatchResult r = chip_seen_by_one_camera(3.0, 0.5 + 0.007);
  ASSERT_EQ(r.kicks.size(), 1u);
  const Kick& k = r.kicks.front();
  EXPECT_EQ(k.team, TeamColor::kYellow);
  EXPECT_EQ(k.robot_id, 0u);
  EXPECT_TRUE(k.chipped);
  EXPECT_NEAR(k.t_s, 1000.507, 0.02);
  // The fitted chip: along the heading at 2.5 m/s, rising at 3 m/s (not the 40-degree ground path).
  EXPECT_NEAR(std::atan2(k.dir.y(), k.dir.x()), 0.0, 0.05);
  EXPECT_NEAR(k.speed_mps, 2.5, 0.2);
  EXPECT_NEAR(k.chip_vz_mps, 3.0, 0.3);
}

TEST(chip, a_flat_kick_along_the_heading_is_no_chip) {
  const MatchResult r = chip_seen_by_one_camera(0.0, 0.5 + 0.007);
  ASSERT_EQ(r.kicks.size(), 1u);
  EXPECT_EQ(r.kicks.front().robot_id, 0u);
  EXPECT_FALSE(r.kicks.front().chipped);
  EXPECT_EQ(r.kicks.front().chip_vz_mps, 0.0);
}

TEST(chip, a_chip_past_a_second_robot_at_the_ball_is_its_kickers_chip) {
  // A blue robot beside the kicker's front, 0.12 m from where the ball leaves (a chipped clear under pressure):
  // the chip flies over it and is seen beside it; the fit still takes it for yellow 0's chip.
  const MatchResult r = chip_seen_by_one_camera(3.0, 0.5 + 0.007, Vec2(-2.6 + 0.1115 + 0.05, 2.7 - 0.11));
  ASSERT_EQ(r.kicks.size(), 1u);
  EXPECT_EQ(r.kicks.front().team, TeamColor::kYellow);
  EXPECT_EQ(r.kicks.front().robot_id, 0u);
  EXPECT_TRUE(r.kicks.front().chipped);
  EXPECT_NEAR(r.kicks.front().chip_vz_mps, 3.0, 0.3);
}

TEST(chip, no_chip_is_fitted_steeper_than_a_chip_kicker_lifts_the_ball) {
  // Rising at 5 m/s against 2.5 m/s along the heading (63 degrees): no chip kicker lifts a ball that steeply,
  // so what one camera sees is taken for no chip (a ball turned off the heading on the ground fits such a
  // chip); the motion off the heading is then no kick of yellow 0 along its heading either.
  const MatchResult r = chip_seen_by_one_camera(5.0, 0.5 + 0.007);
  for (const Kick& k : r.kicks) EXPECT_FALSE(k.chipped);
}

}  // namespace
}  // namespace kickscope::analysis
