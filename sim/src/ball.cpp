// Two-phase ball motion, chip flight and wall/goal-frame collisions.
#include "kickscope/sim/ball.h"

#include <algorithm>
#include <cmath>

namespace kickscope::sim {

void restart_slide(BallState& ball) {
  ball.phase_start_speed_mps = ball.vel_mps.norm();
  ball.rolling = false;
}

void kick_ball(BallState& ball, const Vec2& vel_mps, double vz_mps) {
  ball.vel_mps = vel_mps;
  ball.vz_mps = vz_mps;
  restart_slide(ball);
}

void step_ball_motion(BallState& ball, const BallParams& params, double dt_s) {
  if (ball.airborne()) {
    // Ballistic flight without air drag; on touching the floor the ball bounces with fixed losses.
    ball.pos_m += ball.vel_mps * dt_s;
    ball.vz_mps -= params.gravity_mps2 * dt_s;
    ball.z_m += ball.vz_mps * dt_s;
    if (ball.z_m <= 0.0) {
      ball.z_m = 0.0;
      const double vz = -ball.vz_mps * params.chip_damping_z;
      ball.vel_mps *= params.chip_damping_xy;
      // A bounce lower than 1 cm ends the flight.
      ball.vz_mps = vz * vz / (2.0 * params.gravity_mps2) > 0.01 ? vz : 0.0;
      restart_slide(ball);
    }
    return;
  }
  const double speed = ball.vel_mps.norm();
  if (speed <= params.stop_speed_mps) {
    ball.vel_mps.setZero();
    ball.rolling = true;
    return;
  }
  if (!ball.rolling && speed <= params.k_switch * ball.phase_start_speed_mps) ball.rolling = true;
  const double decel = ball.rolling ? params.acc_roll_mps2 : params.acc_slide_mps2;
  const double new_speed = std::max(0.0, speed - decel * dt_s);
  // Position from the average of the speeds at the two ends of the step (exact for constant deceleration).
  const Vec2 dir = ball.vel_mps / speed;
  ball.pos_m += dir * (0.5 * (speed + new_speed) * dt_s);
  ball.vel_mps = dir * new_speed;
}

void push_disc_out_of_wall(Vec2& pos_m, Vec2& vel_mps, double radius_m, const WallSegment& w) {
  const Vec2 ab = w.b_m - w.a_m;
  const double t = std::clamp((pos_m - w.a_m).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  const Vec2 diff = pos_m - (w.a_m + t * ab);
  const double dist = diff.norm();
  const double reach = radius_m + w.half_thickness_m;
  if (dist >= reach || dist < 1e-9) return;
  const Vec2 n = diff / dist;
  pos_m += (reach - dist) * n;
  const double vn = vel_mps.dot(n);
  if (vn < 0.0) vel_mps -= vn * n;
}

std::vector<WallSegment> field_walls(const FieldGeometry& field) {
  std::vector<WallSegment> walls;
  const Rect w = field.wall_area();
  walls.push_back({Vec2(w.min_m.x(), w.min_m.y()), Vec2(w.max_m.x(), w.min_m.y()), 0.0});
  walls.push_back({Vec2(w.max_m.x(), w.min_m.y()), Vec2(w.max_m.x(), w.max_m.y()), 0.0});
  walls.push_back({Vec2(w.max_m.x(), w.max_m.y()), Vec2(w.min_m.x(), w.max_m.y()), 0.0});
  walls.push_back({Vec2(w.min_m.x(), w.max_m.y()), Vec2(w.min_m.x(), w.min_m.y()), 0.0});
  constexpr double kFrame = 0.02;  // goal wall thickness, SSL rules
  const double hw = 0.5 * field.goal_width_m;
  for (int side : {-1, 1}) {
    const double x0 = side * field.half_length();
    const double x1 = side * (field.half_length() + field.goal_depth_m + 0.5 * kFrame);
    const double ys = hw + 0.5 * kFrame;
    walls.push_back({Vec2(x0, ys), Vec2(x1, ys), 0.5 * kFrame});
    walls.push_back({Vec2(x0, -ys), Vec2(x1, -ys), 0.5 * kFrame});
    walls.push_back({Vec2(x1, -ys), Vec2(x1, ys), 0.5 * kFrame});
  }
  return walls;
}

bool collide_ball_with_walls(BallState& ball, const BallParams& params, const std::vector<WallSegment>& walls,
                             double goal_height_m) {
  bool bounced = false;
  for (size_t i = 0; i < walls.size(); ++i) {
    const WallSegment& s = walls[i];
    const bool boundary = s.half_thickness_m == 0.0;
    if (!boundary && ball.z_m > goal_height_m) continue;
    Vec2 n;
    double depth = 0.0;
    if (boundary) {
      // Boundary walls are infinite half-planes facing the field (segments listed counter-clockwise).
      const Vec2 d = (s.b_m - s.a_m).normalized();
      n = Vec2(-d.y(), d.x());
      depth = params.radius_m - (ball.pos_m - s.a_m).dot(n);
    } else {
      const Vec2 ab = s.b_m - s.a_m;
      const double t = std::clamp((ball.pos_m - s.a_m).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      const Vec2 closest = s.a_m + t * ab;
      const Vec2 diff = ball.pos_m - closest;
      const double dist = diff.norm();
      const double reach = params.radius_m + s.half_thickness_m;
      if (dist >= reach) continue;
      n = dist > 1e-9 ? Vec2(diff / dist) : Vec2(-ab.y(), ab.x()).normalized();
      depth = reach - dist;
    }
    if (depth <= 0.0) continue;
    ball.pos_m += n * depth;
    const double vn = ball.vel_mps.dot(n);
    if (vn < 0.0) {
      ball.vel_mps -= (1.0 + params.wall_restitution) * vn * n;
      restart_slide(ball);
      bounced = true;
    }
  }
  return bounced;
}

void move_free_ball(BallState& ball, const BallParams& params, const std::vector<WallSegment>& walls,
                    double goal_height_m, double dt_s, double max_step_m) {
  const double travel_m = ball.vel_mps.norm() * dt_s;
  const int substeps = travel_m > max_step_m ? static_cast<int>(std::ceil(travel_m / max_step_m)) : 1;
  const double sub_dt = dt_s / substeps;
  for (int k = 0; k < substeps; ++k) {
    step_ball_motion(ball, params, sub_dt);
    collide_ball_with_walls(ball, params, walls, goal_height_m);
  }
}

}  // namespace kickscope::sim
