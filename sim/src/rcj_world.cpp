// RoboCupJunior physics: omni-wheel robots on first-order motors, dribbler, kicker, ball and wall contacts.
#include "kickscope/sim/rcj_world.h"

#include <algorithm>
#include <cmath>

#include "kickscope/core/units.h"

namespace kickscope::sim {

namespace {

constexpr double kTouchMarginM = 0.002;

Vec2 rotate(const Vec2& v, double c, double s) {
  return Vec2(c * v.x() - s * v.y(), s * v.x() + c * v.y());
}

/// Closest point of the robot hull (circle of `radius` cut flat at local x = `front`) to the local point p:
/// the outward normal and the signed distance (negative inside).
double hull_distance(const Vec2& p, double radius, double front, Vec2* normal) {
  const double half_flat = std::sqrt(std::max(0.0, radius * radius - front * front));
  if (p.x() >= front && std::abs(p.y()) <= half_flat) {
    *normal = Vec2(1.0, 0.0);
    return p.x() - front;
  }
  const double n = p.norm();
  if (n < 1e-9) {
    *normal = Vec2(1.0, 0.0);
    return -radius;
  }
  if (n < radius && p.x() < front) {
    *normal = p / n;
    return n - radius;
  }
  Vec2 q = p * (radius / n);
  if (q.x() > front) q = Vec2(front, p.y() >= 0.0 ? half_flat : -half_flat);
  const Vec2 d = p - q;
  const double dist = d.norm();
  *normal = dist > 1e-9 ? Vec2(d / dist) : Vec2(p / n);
  return dist;
}

}  // namespace

double rcj_wheel_angle_rad(int wheel) {
  return deg_to_rad(45.0 + 90.0 * wheel);
}

BallParams rcj_ball_params() {
  BallParams b;
  b.radius_m = 0.021;  // 42 mm (RoboCupJunior ball_specification.adoc)
  b.wall_restitution = 0.5;
  b.robot_restitution = 0.4;
  return b;
}

std::vector<WallSegment> rcj_field_walls(const FieldGeometry& field) {
  // sim::field_walls builds the boundary from FieldGeometry::wall_area() (0.12 m beyond the lines here) and
  // 0.02 m goal walls from the goal width and depth: exactly the RoboCupJunior layout.
  return field_walls(field);
}

Vec3 rcj_body_velocity(const std::array<double, rcj::kMotorCount>& w, double wheel_base_radius_m) {
  // With the wheels at 45 + 90 k degrees, sum d_i d_i^T = 2 I and sum d_i = 0, so the least-squares inverse
  // is v = (1/2) sum d_i w_i and omega = (1 / (4 R)) sum w_i.
  Vec2 v = Vec2::Zero();
  double sum = 0.0;
  for (int i = 0; i < rcj::kMotorCount; ++i) {
    const double a = rcj_wheel_angle_rad(i);
    v += 0.5 * w[static_cast<size_t>(i)] * Vec2(-std::sin(a), std::cos(a));
    sum += w[static_cast<size_t>(i)];
  }
  return Vec3(v.x(), v.y(), sum / (rcj::kMotorCount * wheel_base_radius_m));
}

std::array<double, rcj::kMotorCount> rcj_wheel_speeds(const Vec3& local_vel, double wheel_base_radius_m) {
  std::array<double, rcj::kMotorCount> w{};
  for (int i = 0; i < rcj::kMotorCount; ++i) {
    const double a = rcj_wheel_angle_rad(i);
    w[static_cast<size_t>(i)] =
        -std::sin(a) * local_vel.x() + std::cos(a) * local_vel.y() + wheel_base_radius_m * local_vel.z();
  }
  return w;
}

RcjWorld::RcjWorld(const FieldGeometry& field, const RcjRobotParams& robot, const BallParams& ball)
    : field_(field), robot_(robot), ball_params_(ball), walls_(rcj_field_walls(field)) {}

bool RcjWorld::ball_in_mouth(size_t i) const {
  if (holder_ && *holder_ == i) return true;
  const RcjRobot& r = robots_[i];
  const double c = std::cos(r.theta_rad);
  const double s = std::sin(r.theta_rad);
  const Vec2 rel = ball_.pos_m - r.pos_m;
  const Vec2 local(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
  const double front = robot_.geometry.radius_m - robot_.mouth_depth_m;
  return local.x() >= front && local.x() <= front + ball_params_.radius_m + 0.006 &&
         std::abs(local.y()) <= 0.5 * robot_.mouth_width_m - 0.5 * ball_params_.radius_m;
}

void RcjWorld::place_robot(size_t i, const Vec2& pos_m, double theta_rad) {
  RcjRobot& r = robots_[i];
  r.pos_m = pos_m;
  r.theta_rad = wrap_angle(theta_rad);
  r.vel_mps.setZero();
  r.omega_radps = 0.0;
  r.wheel_speed_mps.fill(0.0);
  r.ball_contact = false;
  if (holder_ && *holder_ == i) holder_.reset();
}

void RcjWorld::place_ball(const Vec2& pos_m) {
  ball_ = BallState{};
  ball_.pos_m = pos_m;
  holder_.reset();
}

RcjStepEvents RcjWorld::step(double t_s, double dt_s) {
  RcjStepEvents events;
  step_robots(dt_s);
  resolve_robot_contacts();
  step_ball(t_s, dt_s, events);
  return events;
}

void RcjWorld::step_robots(double dt_s) {
  const rcj::RobotGeometry& g = robot_.geometry;
  const double alpha = 1.0 - std::exp(-dt_s / robot_.motor_time_constant_s);
  for (RcjRobot& r : robots_) {
    for (size_t i = 0; i < rcj::kMotorCount; ++i) {
      const double duty = std::clamp(static_cast<double>(r.command.motor_duty[i]), -1.0, 1.0);
      const double target = duty * g.max_wheel_speed_mps;
      r.wheel_speed_mps[i] += alpha * (target - r.wheel_speed_mps[i]);
    }
    const Vec3 local = rcj_body_velocity(r.wheel_speed_mps, g.wheel_base_radius_m);
    // Integrate over the step at the mid-step heading (second order in dt for a turning robot).
    const double mid = r.theta_rad + 0.5 * local.z() * dt_s;
    r.vel_mps = rotate(Vec2(local.x(), local.y()), std::cos(mid), std::sin(mid));
    r.omega_radps = local.z();
    r.pos_m += r.vel_mps * dt_s;
    r.theta_rad = wrap_angle(r.theta_rad + r.omega_radps * dt_s);
  }
}

void RcjWorld::resolve_robot_contacts() {
  const double rr = robot_.geometry.radius_m;
  const Rect inner = field_.wall_area();
  for (RcjRobot& r : robots_) r.on_wall = false;
  // Two passes settle chains (a robot pushed into a wall by another).
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < robots_.size(); ++i) {
      RcjRobot& a = robots_[i];
      for (size_t j = i + 1; j < robots_.size(); ++j) {
        RcjRobot& b = robots_[j];
        separate_discs(a.pos_m, b.pos_m, rr);
      }
    }
    for (RcjRobot& a : robots_) {
      for (int axis = 0; axis < 2; ++axis) {
        const double lo = inner.min_m[axis] + rr;
        const double hi = inner.max_m[axis] - rr;
        if (a.pos_m[axis] < lo) {
          a.pos_m[axis] = lo;
          a.vel_mps[axis] = std::max(0.0, a.vel_mps[axis]);
          a.on_wall = true;
        } else if (a.pos_m[axis] > hi) {
          a.pos_m[axis] = hi;
          a.vel_mps[axis] = std::min(0.0, a.vel_mps[axis]);
          a.on_wall = true;
        }
      }
      for (const WallSegment& w : walls_) {
        if (w.half_thickness_m == 0.0) continue;
        push_disc_out_of_wall(a.pos_m, a.vel_mps, rr, w);
      }
    }
  }
}

void RcjWorld::step_ball(double t_s, double dt_s, RcjStepEvents& events) {
  const double br = ball_params_.radius_m;
  const double rr = robot_.geometry.radius_m;
  const double front = rr - robot_.mouth_depth_m;
  if (holder_) {
    const RcjRobot& h = robots_[*holder_];
    if (h.command.dribbler_duty < robot_.dribbler_min_duty ||
        std::abs(h.omega_radps) > robot_.dribbler_lose_omega_radps) {
      holder_.reset();
      restart_slide(ball_);
    } else {
      const Vec2 heading(std::cos(h.theta_rad), std::sin(h.theta_rad));
      ball_.pos_m = h.pos_m + (front + br) * heading;
      const Vec2 arm = ball_.pos_m - h.pos_m;
      ball_.vel_mps = h.vel_mps + h.omega_radps * Vec2(-arm.y(), arm.x());
    }
  }
  if (!holder_) step_ball_motion(ball_, ball_params_, dt_s);

  for (size_t i = 0; i < robots_.size(); ++i) {
    RcjRobot& r = robots_[i];
    const bool holder = holder_ && *holder_ == i;
    const Vec2 rel = ball_.pos_m - r.pos_m;
    if (!holder && rel.squaredNorm() > (rr + br + 0.02) * (rr + br + 0.02)) {
      if (r.command.kick && t_s >= r.kicker_ready_s) r.kicker_ready_s = t_s + robot_.kicker_recharge_s;
      r.ball_contact = false;
      continue;
    }
    const double c = std::cos(r.theta_rad);
    const double s = std::sin(r.theta_rad);
    const Vec2 arm = rel;
    const Vec2 contact_vel = r.vel_mps + r.omega_radps * Vec2(-arm.y(), arm.x());
    const bool mouth = ball_in_mouth(i);
    if (r.command.kick && t_s >= r.kicker_ready_s) {
      r.kicker_ready_s = t_s + robot_.kicker_recharge_s;
      if (mouth) {
        const Vec2 heading(c, s);
        ball_.pos_m = r.pos_m + (front + br) * heading;
        kick_ball(ball_, r.vel_mps + robot_.kick_speed_mps * heading, 0.0);
        holder_.reset();
        r.ball_contact = true;
        events.touches.push_back({i, true, ball_.vel_mps});
        continue;
      }
    }
    if (holder) continue;
    if (!holder_ && mouth && r.command.dribbler_duty >= robot_.dribbler_min_duty &&
        std::abs(r.omega_radps) <= robot_.dribbler_lose_omega_radps &&
        (ball_.vel_mps - contact_vel).norm() < robot_.dribbler_capture_mps) {
      holder_ = i;
      if (!r.ball_contact) events.touches.push_back({i, false, ball_.vel_mps});
      r.ball_contact = true;
      continue;
    }
    const Vec2 local(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
    Vec2 n_local;
    const double dist = hull_distance(local, rr, front, &n_local);
    const bool contact = dist < br + kTouchMarginM;
    if (dist < br) {
      if (holder_) {
        if (robots_[*holder_].team == r.team) {
          r.ball_contact = contact;
          continue;
        }
        holder_.reset();  // an opponent knocks the ball out of the mouth
      }
      const Vec2 n = rotate(n_local, c, s);
      ball_.pos_m += (br - dist) * n;
      const double vn = (ball_.vel_mps - contact_vel).dot(n);
      if (vn < 0.0) {
        ball_.vel_mps -= (1.0 + ball_params_.robot_restitution) * vn * n;
        restart_slide(ball_);
      }
    }
    if (contact && !r.ball_contact) events.touches.push_back({i, false, ball_.vel_mps});
    r.ball_contact = contact;
  }
  collide_ball_with_walls(ball_, ball_params_, walls_, field_.goal_height_m);
}

}  // namespace kickscope::sim
