// Ball phases, kicks, wall and goal-frame collisions, the PRNG, and wheel slip of the robot model.
#include <gtest/gtest.h>

#include <cmath>

#include "kickscope/core/control/omni.h"
#include "kickscope/core/units.h"
#include "kickscope/sim/ball.h"
#include "kickscope/sim/random.h"
#include "kickscope/sim/robot_model.h"

namespace kickscope::sim {
namespace {

constexpr double kPhysicsDtS = 1.0 / 400.0;

TEST(sim_random, same_seed_same_stream_other_seed_differs) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
  }
}

TEST(sim_random, uniform_and_normal_moments) {
  Rng rng(7);
  constexpr int kN = 200000;
  double su = 0, sn = 0, sn2 = 0, sn4 = 0;
  int beyond3 = 0;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double n = rng.normal(1.0, 2.0);
    sn += n;
    sn2 += n * n;
    const double z = (n - 1.0) / 2.0;
    sn4 += z * z * z * z;
    if (std::abs(z) > 3.0) ++beyond3;
  }
  EXPECT_NEAR(su / kN, 0.5, 0.005);
  const double mean = sn / kN;
  EXPECT_NEAR(mean, 1.0, 0.02);
  EXPECT_NEAR(std::sqrt(sn2 / kN - mean * mean), 2.0, 0.02);
  EXPECT_NEAR(sn4 / kN, 3.0, 0.1);  // kurtosis of a normal
  // P(|z| > 3) = 0.0027: 540 of 200000, sd about 23.
  EXPECT_NEAR(beyond3, 540, 100);
}

TEST(sim_ball, slides_then_rolls_from_the_switch_fraction) {
  BallParams p;
  BallState b;
  kick_ball(b, Vec2(4.0, 0.0), 0.0);
  double prev = b.vel_mps.norm();
  double switch_speed = -1.0;
  for (int i = 0; i < 4000 && b.vel_mps.norm() > 0.0; ++i) {
    step_ball_motion(b, p, kPhysicsDtS);
    const double v = b.vel_mps.norm();
    if (v == 0.0) break;
    const double decel = (prev - v) / kPhysicsDtS;
    if (switch_speed < 0.0) {
      if (std::abs(decel - p.acc_roll_mps2) < 1e-9) {
        switch_speed = prev;
      } else {
        ASSERT_NEAR(decel, p.acc_slide_mps2, 1e-9) << "at " << v;
      }
    } else {
      ASSERT_NEAR(decel, p.acc_roll_mps2, 1e-9) << "at " << v;
    }
    prev = v;
  }
  // The first rolling step starts at or just below 0.7 * 4 m/s (one sliding step = 2.79 / 400 m/s).
  EXPECT_LE(switch_speed, 0.7 * 4.0);
  EXPECT_GT(switch_speed, 0.7 * 4.0 - p.acc_slide_mps2 * kPhysicsDtS);
  // Distance: sliding from 4 m/s to the switch speed, then rolling to rest.
  const double sw = switch_speed;
  const double expected = (16.0 - sw * sw) / (2 * p.acc_slide_mps2) + sw * sw / (2 * p.acc_roll_mps2);
  EXPECT_NEAR(b.pos_m.x(), expected, 0.005);
  EXPECT_EQ(b.vel_mps.norm(), 0.0);
}

TEST(sim_ball, switch_fraction_is_configurable) {
  BallParams p;
  p.k_switch = 0.5;
  BallState b;
  kick_ball(b, Vec2(0.0, 2.0), 0.0);
  while (!b.rolling) step_ball_motion(b, p, kPhysicsDtS);
  EXPECT_NEAR(b.vel_mps.norm(), 1.0, p.acc_slide_mps2 * kPhysicsDtS + 1e-9);
}

TEST(sim_ball, kick_speed_as_commanded_and_clamped) {
  RobotBody body;
  body.set_pose(Vec2(1.0, 1.0), kPi / 2);
  double vz = 1.0;
  Vec2 v = kick_velocity(body, 3.0, false, &vz);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 3.0, 1e-12);
  EXPECT_EQ(vz, 0.0);
  v = kick_velocity(body, 9.0, false, &vz);
  EXPECT_NEAR(v.norm(), kMaxKickSpeedMps, 1e-12);
  v = kick_velocity(body, 9.0, true, &vz);
  EXPECT_NEAR(std::hypot(v.norm(), vz), kMaxKickSpeedMps, 1e-12);
  EXPECT_NEAR(vz, v.norm(), 1e-12);
}

TEST(sim_ball, chip_flies_and_lands) {
  BallParams p;
  BallState b;
  kick_ball(b, Vec2(3.0, 0.0), 3.0);
  double max_z = 0.0;
  int steps = 0;
  while (b.airborne() && steps++ < 4000) {
    step_ball_motion(b, p, kPhysicsDtS);
    max_z = std::max(max_z, b.z_m);
  }
  EXPECT_NEAR(max_z, 9.0 / (2 * p.gravity_mps2), 0.01);
  // First touchdown after 2 vz / g = 0.61 s at 3 m/s: about 1.83 m, then shorter hops.
  EXPECT_GT(b.pos_m.x(), 1.8);
  EXPECT_FALSE(b.airborne());
}

/// True when the ball centre lies strictly inside any goal frame part (it must never).
bool inside_frame(const BallState& b, const std::vector<WallSegment>& walls) {
  for (const WallSegment& w : walls) {
    if (w.half_thickness_m == 0.0) continue;
    const Vec2 ab = w.b_m - w.a_m;
    const double t = std::clamp((b.pos_m - w.a_m).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    if ((b.pos_m - (w.a_m + t * ab)).norm() < w.half_thickness_m) return true;
  }
  return false;
}

TEST(sim_ball, walls_and_goal_frames_keep_the_ball_inside) {
  for (const FieldGeometry& field : {ssl_2024::division_b(), ssl_2024::division_a()}) {
    const auto walls = field_walls(field);
    const Rect area = field.wall_area();
    BallParams p;
    Rng rng(5);
    int bounces = 0;
    for (int shot = 0; shot < 200; ++shot) {
      BallState b;
      b.pos_m = Vec2(rng.uniform(-field.half_length(), field.half_length()),
                     rng.uniform(-field.half_width(), field.half_width()));
      const double a = rng.uniform(-kPi, kPi);
      kick_ball(b, 6.5 * Vec2(std::cos(a), std::sin(a)), 0.0);
      for (int i = 0; i < 2000; ++i) {
        step_ball_motion(b, p, kPhysicsDtS);
        if (collide_ball_with_walls(b, p, walls, field.goal_height_m)) ++bounces;
        ASSERT_TRUE(area.contains(b.pos_m, 1e-9)) << "shot " << shot << " step " << i;
        ASSERT_FALSE(inside_frame(b, walls)) << "shot " << shot << " step " << i;
      }
    }
    EXPECT_GT(bounces, 100);
  }
}

TEST(sim_ball, ball_into_the_goal_stops_at_the_back_wall) {
  const FieldGeometry field = ssl_2024::division_b();
  const auto walls = field_walls(field);
  BallParams p;
  BallState b;
  b.pos_m = Vec2(3.5, 0.2);
  kick_ball(b, Vec2(6.0, 0.0), 0.0);
  bool crossed = false;
  for (int i = 0; i < 4000; ++i) {
    step_ball_motion(b, p, kPhysicsDtS);
    collide_ball_with_walls(b, p, walls, field.goal_height_m);
    crossed = crossed || b.pos_m.x() > field.half_length() + p.radius_m;
    ASSERT_LE(b.pos_m.x(), field.half_length() + field.goal_depth_m - p.radius_m + 1e-9);
  }
  EXPECT_TRUE(crossed);
  // It bounced off the back wall and came to rest (it may roll back out in front of the goal).
  EXPECT_EQ(b.vel_mps.norm(), 0.0);
}

TEST(sim_ball, a_fast_ball_does_not_cross_a_goal_frame_in_one_long_step) {
  // A 8 m/s ball (a 6.5 m/s kick from a moving robot) at a goal's side wall from outside, at the match's 5 ms
  // step: 4 cm per step against a frame whose touching band is 6.3 cm wide. Depending on where the ball starts,
  // one step can end past the frame's middle line, and a single wall check then pushes it out on the inside.
  const FieldGeometry field = ssl_2024::division_b();
  const auto walls = field_walls(field);
  const BallParams p;
  const double dt = 1.0 / 200.0;
  const double wall_y = 0.5 * field.goal_width_m + 0.01;  // middle line of the +y side wall
  auto ends_inside_the_goal = [&](double max_step_m) {
    int inside = 0;
    for (int k = 0; k < 40; ++k) {
      BallState b;
      b.pos_m = Vec2(field.half_length() + 0.09, wall_y + 0.0315 + 0.001 * k);
      kick_ball(b, Vec2(0.0, -8.0), 0.0);
      for (int i = 0; i < 20; ++i) move_free_ball(b, p, walls, field.goal_height_m, dt, max_step_m);
      if (b.pos_m.y() < wall_y) ++inside;
    }
    return inside;
  };
  EXPECT_EQ(ends_inside_the_goal(0.02), 0);
  EXPECT_GT(ends_inside_the_goal(1.0), 0);  // one check per step: the ball crosses the frame
}

TEST(sim_ball, post_deflects_the_ball) {
  const FieldGeometry field = ssl_2024::division_b();
  const auto walls = field_walls(field);
  BallParams p;
  BallState b;
  b.pos_m = Vec2(3.5, 0.51);  // straight at the +y post
  kick_ball(b, Vec2(5.0, 0.0), 0.0);
  for (int i = 0; i < 400; ++i) {
    step_ball_motion(b, p, kPhysicsDtS);
    collide_ball_with_walls(b, p, walls, field.goal_height_m);
  }
  EXPECT_LT(b.pos_m.x(), field.half_length());  // bounced back into the field
  EXPECT_LT(b.vel_mps.x(), 0.0);
}

/// Drives a robot straight forward with wheel setpoints for a ramp of `accel` m/s^2 up to 2 m/s and returns
/// the largest difference between the encoder-based forward speed and the true one.
double odometry_error(double accel_mps2, bool* slipped) {
  const control::WheelGeometry g = control::default_ssl_robot();
  const control::OmniKinematics kin(g);
  RobotParams params;
  const DriveModel drive = make_drive(g, params);
  RobotBody body;
  Sensors sensors;
  Rng rng(1);
  double worst = 0.0;
  *slipped = false;
  for (int i = 0; i < 800; ++i) {
    const double t = i * kPhysicsDtS;
    const float v_ref = static_cast<float>(std::min(2.0, accel_mps2 * t));
    const control::WheelSpeeds set = kin.wheel_speeds({v_ref, 0.0f, 0.0f});
    step_robot(body, drive, set, kPhysicsDtS);
    for (bool s : body.slipping) *slipped = *slipped || s;
    const SensorReading r = sensors.read(body, params, g.num_wheels, kPhysicsDtS, rng);
    if (i < 10) continue;
    const control::BodyVelocity est = kin.body_velocity(r.wheel_speed_radps);
    worst = std::max(worst, std::abs(static_cast<double>(est.vx_mps) - body.vel_mps.x()));
  }
  return worst;
}

TEST(sim_robot, gentle_acceleration_grips_hard_acceleration_slips) {
  bool slipped = false;
  const double gentle = odometry_error(2.0, &slipped);
  EXPECT_FALSE(slipped);
  // Only encoder quantisation (2 pi / 4096 per 2.5 ms at r = 0.032 m: 0.02 m/s per wheel).
  EXPECT_LT(gentle, 0.03);
  const double hard = odometry_error(40.0, &slipped);
  EXPECT_TRUE(slipped);
  EXPECT_GT(hard, 0.3);
}

TEST(sim_robot, accelerometer_averages_over_the_reading_interval) {
  const control::WheelGeometry g = control::default_ssl_robot();
  const control::OmniKinematics kin(g);
  RobotParams params;
  params.accel_noise_mps2 = 0.0;
  const DriveModel drive = make_drive(g, params);
  RobotBody body;
  Sensors sensors;
  Rng rng(1);
  sensors.read(body, params, g.num_wheels, 2 * kPhysicsDtS, rng);
  for (int i = 0; i < 200; ++i) {
    const control::WheelSpeeds set = kin.wheel_speeds({static_cast<float>(1.0 * (i + 1) * kPhysicsDtS), 0.0f, 0.0f});
    const double v0 = body.vel_mps.x();
    step_robot(body, drive, set, kPhysicsDtS);
    step_robot(body, drive, set, kPhysicsDtS);
    const SensorReading r = sensors.read(body, params, g.num_wheels, 2 * kPhysicsDtS, rng);
    ASSERT_NEAR(r.accel_x_mps2, (body.vel_mps.x() - v0) / (2 * kPhysicsDtS), 1e-4) << i;
  }
}

TEST(sim_robot, traction_limits_the_acceleration) {
  const control::WheelGeometry g = control::default_ssl_robot();
  const control::OmniKinematics kin(g);
  RobotParams params;
  const DriveModel drive = make_drive(g, params);
  RobotBody body;
  const control::WheelSpeeds set = kin.wheel_speeds({3.0f, 0.0f, 0.0f});
  for (int i = 0; i < 40; ++i) step_robot(body, drive, set, kPhysicsDtS);
  // Kinetic friction on all wheels: a = sum(mu_k N |d_x|) / m with |d_x| = sin(59 deg), sin(135 deg).
  const double n = params.mass_kg * params.gravity_mps2 / 4;
  const double a_max =
      params.friction_kinetic * n * (2 * std::sin(deg_to_rad(59.0)) + 2 * std::sin(deg_to_rad(135.0))) / params.mass_kg;
  EXPECT_NEAR(body.vel_mps.x() / (40 * kPhysicsDtS), a_max, 0.05 * a_max);
}

}  // namespace
}  // namespace kickscope::sim

#include "kickscope/firmware/robot_controller.h"

namespace kickscope::sim {
namespace {

TEST(sim_robot, firmware_controller_tracks_a_command_on_the_simulated_body) {
  const firmware::ControllerConfig cfg = firmware::ControllerConfig::match();
  firmware::RobotController controller(cfg);
  RobotParams params;
  const DriveModel drive = make_drive(cfg.geometry, params);
  RobotBody body;
  Sensors sensors;
  Rng rng(3);
  firmware::MotionCommand cmd;
  cmd.vx_mps = 1.5f;
  cmd.vy_mps = -0.5f;
  cmd.omega_radps = 1.0f;
  firmware::ActuatorOutputs out;
  // 200 Hz control over a 400 Hz body, as in a match; local velocity compared after 1.5 s.
  for (int i = 0; i < 600; ++i) {
    if (i % 2 == 0) {
      const SensorReading r = sensors.read(body, params, cfg.geometry.num_wheels, 2 * kPhysicsDtS, rng);
      firmware::RobotSensors s;
      s.t_s = static_cast<float>(i * kPhysicsDtS);
      s.wheel_speed_radps = r.wheel_speed_radps;
      s.gyro_z_radps = r.gyro_z_radps;
      s.accel_x_mps2 = r.accel_x_mps2;
      s.accel_y_mps2 = r.accel_y_mps2;
      s.battery_v = 16.0f;
      s.link_ok = true;
      out = controller.tick(cmd, s, static_cast<float>(2 * kPhysicsDtS));
    }
    step_robot(body, drive, out.wheel_speed_radps, kPhysicsDtS);
  }
  const Vec2 v_local(body.cos_theta * body.vel_mps.x() + body.sin_theta * body.vel_mps.y(),
                     -body.sin_theta * body.vel_mps.x() + body.cos_theta * body.vel_mps.y());
  EXPECT_NEAR(v_local.x(), 1.5, 0.1);
  EXPECT_NEAR(v_local.y(), -0.5, 0.1);
  EXPECT_NEAR(body.omega_radps, 1.0, 0.1);
  for (bool s : body.slipping) EXPECT_FALSE(s);
}

}  // namespace
}  // namespace kickscope::sim
