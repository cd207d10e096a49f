// Tracking: noise reduction, false candidates, bridged gaps, camera overlap, kicks after a missed frame,
// robot orientation unwrapping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <Eigen/Dense>

#include "kickscope/analyzer/tracking.h"
#include "kickscope/core/units.h"

namespace kickscope::analysis {
namespace {

/// A ball rolling at 2 m/s along x from (-3, 0.5), with per-detection noise.
struct RollingBall {
  Vec2 at(double t) const { return Vec2(-3.0 + 2.0 * t, 0.5); }
};

/// The filter as 4x4 matrices (KalmanCv before it was split per axis): what KalmanCv must give bit for bit.
struct KalmanCv4 {
  Eigen::Vector4d x = Eigen::Vector4d::Zero();
  Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  double t_s = 0.0, r = 0.0, q = 0.0;

  KalmanCv4(double t, const Vec2& pos, double meas_noise_m, double accel_noise_mps2)
      : t_s(t), r(meas_noise_m * meas_noise_m), q(accel_noise_mps2 * accel_noise_mps2) {
    x << pos.x(), pos.y(), 0.0, 0.0;
    p(0, 0) = p(1, 1) = r;
    p(2, 2) = p(3, 3) = 4.0;
  }
  void predict(double t) {
    const double dt = t - t_s;
    if (dt <= 0.0) return;
    const double q11 = q * dt * dt * dt / 3.0;
    const double q12 = q * dt * dt / 2.0;
    const double q22 = q * dt;
    x(0) += dt * x(2);
    x(1) += dt * x(3);
    Eigen::Matrix4d a = p;
    for (int j = 0; j < 4; ++j) {
      a(0, j) = p(0, j) + dt * p(2, j);
      a(1, j) = p(1, j) + dt * p(3, j);
    }
    for (int i = 0; i < 4; ++i) {
      p(i, 0) = a(i, 0) + dt * a(i, 2);
      p(i, 1) = a(i, 1) + dt * a(i, 3);
      p(i, 2) = a(i, 2);
      p(i, 3) = a(i, 3);
    }
    p(0, 0) += q11;
    p(1, 1) += q11;
    p(0, 2) += q12;
    p(2, 0) += q12;
    p(1, 3) += q12;
    p(3, 1) += q12;
    p(2, 2) += q22;
    p(3, 3) += q22;
    t_s = t;
  }
  double nis(const Vec2& pos) const {
    const Vec2 innovation = pos - x.head<2>();
    const Eigen::Matrix2d s = p.topLeftCorner<2, 2>() + Eigen::Matrix2d::Identity() * r;
    return innovation.dot(s.ldlt().solve(innovation));
  }
  void update(const Vec2& pos) {
    const Vec2 innovation = pos - x.head<2>();
    const Eigen::Matrix2d s = p.topLeftCorner<2, 2>() + Eigen::Matrix2d::Identity() * r;
    const Eigen::Matrix<double, 4, 2> k = p.leftCols<2>() * s.inverse();
    x += k * innovation;
    const Eigen::Matrix4d old = p;
    for (int j = 0; j < 4; ++j) {
      for (int i = 0; i < 4; ++i) {
        const double m0 = (i == 0 ? 1.0 : 0.0) - k(i, 0);
        const double m1 = (i == 1 ? 1.0 : 0.0) - k(i, 1);
        const double two = m0 * old(0, j) + m1 * old(1, j);
        p(i, j) = i < 2 ? two : two + old(i, j);
      }
    }
    p = 0.5 * (p + p.transpose());
  }
  void inflate_velocity(double sigma) {
    p(2, 2) += sigma * sigma;
    p(3, 3) += sigma * sigma;
  }
  double pos_sigma_m() const { return std::sqrt(0.5 * (p(0, 0) + p(1, 1))); }
};

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(tracking_test, the_per_axis_kalman_filter_gives_the_4x4_filters_values_bit_for_bit) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-6.0, 6.0);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> step(0.0, 0.05);
  std::uniform_int_distribution<int> action(0, 9);
  int compared = 0;
  for (int run = 0; run < 200; ++run) {
    double t = 100.0 + run;
    const Vec2 start(pos(rng), pos(rng));
    const double meas = run % 2 == 0 ? 0.004 : 0.01;
    const double accel = run % 3 == 0 ? 20.0 : 4.0;
    KalmanCv kf(t, start, meas, accel);
    KalmanCv4 ref(t, start, meas, accel);
    Vec2 truth = start;
    const Vec2 vel(noise(rng) * 100.0, noise(rng) * 100.0);
    for (int i = 0; i < 400; ++i) {
      const int a = action(rng);
      if (a == 0)
        t -= 0.01;  // an out-of-order camera
      else
        t += step(rng);
      truth += vel * 0.016;
      const Vec2 z = truth + Vec2(noise(rng), noise(rng));
      kf.predict(t);
      ref.predict(t);
      if (a == 1) {
        kf.inflate_velocity(3.0);
        ref.inflate_velocity(3.0);
      }
      ASSERT_TRUE(same_bits(kf.nis(z), ref.nis(z))) << run << " " << i;
      if (a != 2) {
        kf.update(z);
        ref.update(z);
      }
      ASSERT_TRUE(same_bits(kf.pos_m().x(), ref.x(0)) && same_bits(kf.pos_m().y(), ref.x(1))) << run << " " << i;
      ASSERT_TRUE(same_bits(kf.vel_mps().x(), ref.x(2)) && same_bits(kf.vel_mps().y(), ref.x(3))) << run << " " << i;
      ASSERT_TRUE(same_bits(kf.pos_sigma_m(), ref.pos_sigma_m())) << run << " " << i;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 200 * 400);
}

TEST(tracking_test, kalman_filter_reduces_noise) {
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  RollingBall ball;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.005);
  double raw_sq = 0, est_sq = 0, vel_sq = 0;
  int n = 0;
  for (int i = 0; i < 600; ++i) {
    const double t = i / 60.0;
    BallDetection d;
    d.confidence = 0.9;
    d.pos_m = ball.at(t) + Vec2(noise(rng), noise(rng));
    auto e = tracker.add_frame(t, {d});
    if (!e || i < 30) continue;
    raw_sq += (d.pos_m - ball.at(t)).squaredNorm();
    est_sq += (e->pos_m - ball.at(t)).squaredNorm();
    vel_sq += (e->vel_mps - Vec2(2.0, 0.0)).squaredNorm();
    ++n;
  }
  ASSERT_GT(n, 500);
  EXPECT_LT(std::sqrt(est_sq / n), 0.85 * std::sqrt(raw_sq / n));
  // Differencing raw detections gives sqrt(2) * 5 mm * 60 Hz = 0.42 m/s per axis, 0.6 m/s in the plane.
  EXPECT_LT(std::sqrt(vel_sq / n), 0.2);
}

TEST(tracking_test, false_candidates_never_become_the_ball) {
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  RollingBall ball;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int estimates = 0;
  for (int i = 0; i < 180; ++i) {
    const double t = i / 60.0;
    BallDetection real;
    real.confidence = 0.9;
    real.pos_m = ball.at(t);
    BallDetection fake;
    fake.confidence = 0.9;
    fake.pos_m = Vec2(4.0 * u(rng), 3.0 * u(rng));  // a new spot every frame (reflections, socks)
    auto e =
        tracker.add_frame(t, i % 2 ? std::vector<BallDetection>{fake, real} : std::vector<BallDetection>{real, fake});
    if (!e) continue;
    ++estimates;
    EXPECT_LT((e->pos_m - ball.at(t)).norm(), 0.05) << "at frame " << i;
  }
  EXPECT_GT(estimates, 170);
  EXPECT_GE(tracker.rejected(), 175u);
}

TEST(tracking_test, low_confidence_candidates_are_ignored) {
  TrackingConfig cfg;
  cfg.ball_min_confidence = 0.5;
  BallTracker tracker(cfg);
  for (int i = 0; i < 10; ++i) {
    BallDetection d;
    d.confidence = 0.2;
    d.pos_m = Vec2(1.0, 1.0);
    EXPECT_FALSE(tracker.add_frame(i / 60.0, {d}));
  }
  EXPECT_EQ(tracker.track_count(), 0u);
}

TEST(tracking_test, gap_is_bridged_by_the_same_track) {
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  RollingBall ball;
  std::optional<BallEstimate> after_gap;
  for (int i = 0; i < 120; ++i) {
    const double t = i / 60.0;
    if (i >= 40 && i < 70) {
      EXPECT_FALSE(tracker.add_frame(t, {}));  // 0.5 s hidden behind a robot
      continue;
    }
    BallDetection d;
    d.confidence = 0.9;
    d.pos_m = ball.at(t);
    auto e = tracker.add_frame(t, {d});
    if (i == 70) after_gap = e;
  }
  // Picked up again at the first detection after the gap (no new confirmation needed), one track only.
  ASSERT_TRUE(after_gap);
  EXPECT_LT((after_gap->pos_m - ball.at(70 / 60.0)).norm(), 0.05);
  EXPECT_EQ(tracker.track_count(), 1u);
}

TEST(tracking_test, overlapping_cameras_update_one_track) {
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  RollingBall ball;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (int i = 0; i < 120; ++i) {
    const double t = i / 60.0;
    for (int cam = 0; cam < 2; ++cam) {
      BallDetection d;
      d.confidence = 0.9;
      // Camera 1 is calibrated 2 cm off and captures 2 ms later.
      d.pos_m = ball.at(t) + Vec2(noise(rng) + (cam == 1 ? 0.02 : 0.0), noise(rng));
      auto e = tracker.add_frame(t + cam * 0.002, {d});
      if (i > 20) {
        ASSERT_TRUE(e);
        EXPECT_LT((e->pos_m - ball.at(t)).norm(), 0.03);
      }
    }
  }
  EXPECT_EQ(tracker.track_count(), 1u);
}

TEST(tracking_test, a_kick_after_a_missed_frame_stays_on_the_ball) {
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  // A robot at the origin facing +x with the ball at its front; kicked at 6 m/s along +x at t = 0.5 s, the
  // first frame after the kick missed: the next detection lies 0.2 m beyond the prediction (ball_gate_m 0.15).
  const std::vector<RobotEstimate> robots{
      RobotEstimate{TeamColor::kBlue, 1, 0.0, Vec2::Zero(), Vec2::Zero(), 0.0, true}};
  const auto at = [](double t) { return Vec2(0.1 + (t > 0.5 ? 6.0 * (t - 0.5) : 0.0), 0.0); };
  for (int i = 0; i <= 30; ++i) {
    BallDetection d;
    d.confidence = 0.9;
    d.pos_m = at(i / 60.0);
    tracker.add_frame(i / 60.0, {d}, robots);
  }
  for (int i = 32; i < 40; ++i) {
    const double t = i / 60.0;
    BallDetection d;
    d.confidence = 0.9;
    d.pos_m = at(t);
    const auto e = tracker.add_frame(t, {d}, robots);
    ASSERT_TRUE(e) << "frame " << i;
    EXPECT_EQ(e->measured_m, d.pos_m);
  }
  EXPECT_EQ(tracker.track_count(), 1u);
}

TEST(tracking_test, a_second_cameras_view_of_the_ball_is_moved_back_by_its_calibration_offset) {
  // As at 1406.8-1407.1 s of the RobôCIn recording: the ball at rest; camera A every 14 ms; camera B, whose
  // calibration puts the ball 2.3 cm further in +x, sees it 2 ms after A in every fourth frame and alone, 9 ms
  // before A's next frame, in every fourth. Each lone view of B read as motion is 2.3 cm in 5 or 9 ms (2.6-4.6 m/s).
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Vec2 ball(-0.134, -4.305), offset(0.023, 0.0);
  const auto seen = [&](double t, const Vec2& shift) {
    BallDetection d;
    d.confidence = 0.9;
    d.pos_m = ball + shift + Vec2(noise(rng), noise(rng));
    return tracker.add_frame(t, {d});
  };
  std::vector<BallEstimate> out;
  for (int i = 0; i < 80; ++i) {
    const double t = 0.014 * i;
    std::vector<std::optional<BallEstimate>> e;
    if (i % 4 == 2) e.push_back(seen(t - 0.009, offset));
    e.push_back(seen(t, Vec2::Zero()));
    if (i % 4 == 0) e.push_back(seen(t + 0.002, offset));
    for (const auto& x : e) {
      if (x && i >= 16) out.push_back(*x);
    }
  }
  ASSERT_GT(out.size(), 70u);
  double worst_step_mps = 0.0, worst_vel_mps = 0.0;
  for (size_t k = 1; k < out.size(); ++k) {
    worst_vel_mps = std::max(worst_vel_mps, out[k].vel_mps.norm());
    const double dt = out[k].t_s - out[k - 1].t_s;
    if (dt >= 0.008) worst_step_mps = std::max(worst_step_mps, (out[k].measured_m - out[k - 1].measured_m).norm() / dt);
  }
  EXPECT_LT(worst_step_mps, 1.5);  // 2 mm of noise over 8 ms and more
  EXPECT_LT(worst_vel_mps, 0.2);
  EXPECT_EQ(tracker.track_count(), 1u);
}

TEST(tracking_test, without_robots_a_kick_after_a_missed_frame_stays_on_the_ball) {
  // As above, from a source with the ball only: no robot is known, so one may stand anywhere on the ball's path.
  TrackingConfig cfg;
  BallTracker tracker(cfg);
  const auto at = [](double t) { return Vec2(0.1 + (t > 0.5 ? 6.0 * (t - 0.5) : 0.0), 0.0); };
  for (int i = 0; i < 40; ++i) {
    if (i == 31) continue;
    const double t = i / 60.0;
    BallDetection d;
    d.confidence = 0.9;
    d.pos_m = at(t);
    const auto e = tracker.add_frame(t, {d});
    if (i < 32) continue;
    ASSERT_TRUE(e) << "frame " << i;
    EXPECT_EQ(e->measured_m, d.pos_m);
  }
  EXPECT_EQ(tracker.track_count(), 1u);
}

TEST(tracking_test, robots_are_tracked_by_id_with_unwrapped_orientation) {
  TrackingConfig cfg;
  RobotTracker tracker(cfg);
  double angle = 0.0;
  for (int i = 0; i < 120; ++i) {
    const double t = i / 60.0;
    angle += 0.1;  // 6 rad/s: wraps around several times
    RobotDetection r;
    r.team = TeamColor::kBlue;
    r.id = 3;
    r.confidence = 0.9;
    r.pos_m = Vec2(1.0 * t, 0.0);
    r.orientation_rad = wrap_angle(angle);
    RobotDetection no_id = r;
    no_id.id.reset();
    tracker.add_frame(t, {r, no_id});
  }
  const auto robots = tracker.robots_at(119 / 60.0);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_EQ(robots[0].id, 3u);
  EXPECT_NEAR(robots[0].orientation_rad, angle, 1e-9);
  EXPECT_NEAR(robots[0].vel_mps.x(), 1.0, 0.1);
  EXPECT_TRUE(tracker.robots_at(119 / 60.0 + 2.0).empty());  // timed out
}

TEST(tracking_test, a_second_cameras_view_of_a_robot_is_the_same_moment_not_a_move) {
  // Camera A every 14 ms; camera B, whose calibration puts the robot 4.7 cm further in -x, sees it 2 ms before A
  // in every third frame and alone in every seventh (as at the RobôCIn recording's field edge). The robot drives
  // at 0.3 m/s along y.
  TrackingConfig cfg;
  RobotTracker tracker(cfg);
  const Vec2 offset(-0.047, 0.0);
  const auto robot_at = [](double t, const Vec2& shift) {
    RobotDetection r;
    r.team = TeamColor::kYellow;
    r.id = 1;
    r.confidence = 0.9;
    r.pos_m = Vec2(0.0, -4.4 + 0.3 * t) + shift;
    r.orientation_rad = 1.8;
    return r;
  };
  double worst_vx = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.014 * i;
    const bool b_alone = i % 7 == 3;
    if (b_alone || i % 3 == 0) tracker.add_frame(t - 0.002, {robot_at(t - 0.002, offset)});
    if (!b_alone) tracker.add_frame(t, {robot_at(t, Vec2::Zero())});
    const auto robots = tracker.robots_at(t);
    ASSERT_EQ(robots.size(), 1u);
    if (i >= 10) {
      worst_vx = std::max(worst_vx, std::abs(robots[0].vel_mps.x()));
      EXPECT_NEAR(robots[0].vel_mps.y(), 0.3, 0.1) << i;
    }
  }
  // Each view alone would read as 4.7 cm in 2 ms (23 m/s) or in 12 ms (4 m/s).
  EXPECT_LT(worst_vx, 0.1);

  // Two views of one instant that agree within noise: their mean.
  RobotTracker two(cfg);
  RobotDetection a = robot_at(0.0, Vec2::Zero()), b = robot_at(0.0, Vec2(0.01, 0.0));
  two.add_frame(0.0, {a});
  two.add_frame(0.001, {b});
  const auto robots = two.robots_at(0.001);
  ASSERT_EQ(robots.size(), 1u);
  EXPECT_NEAR(robots[0].pos_m.x(), 0.005, 1e-3);
}

}  // namespace
}  // namespace kickscope::analysis
