// The RoboCupJunior robot's main loop: every seed algorithm wired into one control tick (see brain.h).
#include "kickscope/firmware/rcj/brain.h"

#include <algorithm>
#include <cmath>

namespace kickscope::firmware::rcj {

namespace {

control::WheelGeometry rcj_wheels(const RobotGeometry& g) {
  control::WheelGeometry w;
  w.num_wheels = kMotorCount;
  // Real motor order of robot_io.h: FL +45, RL +135, RR +225, FR +315 degrees.
  w.angle_rad = {control::deg_to_rad_f(45.0f), control::deg_to_rad_f(135.0f), control::deg_to_rad_f(225.0f),
                 control::deg_to_rad_f(315.0f)};
  w.wheel_radius_m = g.wheel_radius_m;
  w.robot_radius_m = g.wheel_base_radius_m;
  return w;
}

BallPathConfig ball_path_config(const BrainConfig& config) {
  BallPathConfig c = config.ball_path;
  c.half_length_m = 0.5f * config.field_length_m;
  c.half_width_m = 0.5f * config.field_width_m;
  return c;
}

float angle_of(const Vec2f& v) {
  return std::atan2(v.y(), v.x());
}

}  // namespace

FieldModel field_model(const BrainConfig& config) {
  FieldModel f;
  f.half_length_m = 0.5f * config.field_length_m;
  f.half_width_m = 0.5f * config.field_width_m;
  f.goal_half_width_m = 0.5f * config.goal_width_m;
  f.goal_line_x_m = f.half_length_m - config.goal_line_from_wall_m;
  f.goal_back_x_m = f.goal_line_x_m + config.goal_depth_m;
  return f;
}

Brain::Brain(const BrainConfig& config)
    : config_(config),
      field_(field_model(config)),
      ball_path_(ball_path_config(config)),
      localizer_(field_, config.geometry, config.localizer),
      map_(field_, config.map),
      drive_(config.drive),
      line_(config.line),
      roles_(config.initial_role, config.roles),
      kinematics_(rcj_wheels(config.geometry)),
      decoder_(team_layout(0)) {
  estimate_.role = config.initial_role;
  localizer_.reset_unknown();
}

void Brain::reset(float x_m, float y_m, float heading_rad) {
  localizer_.reset(x_m, y_m);
  fixed_x_ = true;
  fixed_y_ = true;
  map_.clear();
  path_.clear();
  drive_.reset();
  line_.reset();
  duties_ = {};
  estimate_.pos_valid = true;
  estimate_.x_m = x_m;
  estimate_.y_m = y_m;
  estimate_.heading_rad = heading_rad;
}

void Brain::read_radio(const Sensors& sensors, const GameState& game) {
  if (decoder_address_ != game.teammate_address) {
    decoder_ = wire::LegacyDecoder(team_layout(game.teammate_address));
    decoder_address_ = game.teammate_address;
  }
  const size_t n = std::min(sensors.radio_rx_len, sensors.radio_rx.size());
  for (size_t i = 0; i < n; ++i) {
    if (decoder_.push(sensors.radio_rx[i]) != wire::DecodeEvent::kFrame) continue;
    const wire::LegacyFrame& f = decoder_.frame();
    TeamMessage msg;
    if (f.address == game.teammate_address && parse_team_message(f.values, &msg)) {
      mate_ = msg;
      have_mate_ = true;
      mate_t_s_ = t_s_;
    }
  }
}

void Brain::update_ball(const Sensors& sensors, const Vec2f& pos, float heading) {
  if (sensors.ball_seen) {
    const BallObservation obs = ball_from_blob(config_.geometry.camera, sensors.camera_tilt_rad, sensors.ball_x_px,
                                               sensors.ball_y_px, sensors.ball_height_px, config_.ball_radius_m);
    if (obs.valid) {
      const Vec2f b = ball_to_field(obs.local_m, pos, heading);
      // Consecutive sightings are smoothed (half of each new reading), a fresh one is taken as it is.
      const bool recent = own_ball_ && t_s_ - ball_seen_t_s_ < 0.1f;
      ball_m_ = recent ? Vec2f(ball_m_ + 0.5f * (b - ball_m_)) : b;
      ball_seen_t_s_ = t_s_;
      own_ball_ = true;
      ever_seen_ball_ = true;
    }
  }
  const bool own_fresh = t_s_ - ball_seen_t_s_ <= config_.ball_memory_s;
  const bool mate_fresh = have_mate_ && t_s_ - mate_t_s_ <= config_.roles.teammate_timeout_s && mate_.ball_valid;
  if (!own_fresh) own_ball_ = false;
  if (!own_fresh && mate_fresh) {
    ball_m_ = {mate_.ball_x_m, mate_.ball_y_m};
    ever_seen_ball_ = true;
  }
  estimate_.ball_valid = own_fresh || mate_fresh;
  estimate_.ball_x_m = ball_m_.x();
  estimate_.ball_y_m = ball_m_.y();
}

Brain::Motion Brain::approach_ball(const GameState& game, const Vec2f& pos) {
  Motion m;
  const Vec2f goal(static_cast<float>(game.attack_sign) * field_.goal_line_x_m, 0.0f);
  const Vec2f ball = ball_m_;
  if (path_.empty() || (ball - path_ball_m_).norm() > 0.05f) {
    plan_ball_path(pos, ball, goal, ball_path_, &path_);
    path_ball_m_ = ball;
  }
  if (!path_.advance(pos)) {
    // Path done: push on through the ball towards the goal.
    plan_ball_path(pos, ball, goal, ball_path_, &path_);
    path_ball_m_ = ball;
    path_.advance(pos);
  }
  m.target_m = path_.empty() ? ball : path_.top();
  // Face the ball so the camera keeps it; behind the ball that is also facing the goal.
  m.heading_rad = angle_of(ball - pos);
  // Near the ball contact is allowed (and the ball itself is not in the map): no avoidance there.
  m.avoid = (ball - pos).norm() > ball_path_.circle_radius_m + 0.1f;
  return m;
}

Brain::Motion Brain::attack(const Sensors& sensors, const GameState& game, const Vec2f& pos, float heading) {
  Motion m;
  const Vec2f goal(static_cast<float>(game.attack_sign) * field_.goal_line_x_m, 0.0f);
  if (sensors.ball_in_mouth) {
    path_.clear();
    m.target_m = goal;
    m.heading_rad = angle_of(goal - pos);
    m.avoid = false;
    return m;
  }
  if (estimate_.ball_valid) {
    search_dir_ = 0.0f;
    return approach_ball(game, pos);
  }
  // Ball unknown: turn on the spot towards where it was last seen, drifting back towards the middle.
  path_.clear();
  m.target_m = {0.0f, 0.0f};
  if (search_dir_ == 0.0f) {
    // Chosen once per search (a bearing recomputed every tick would dither): towards the last sighting.
    const Vec2f last = ball_m_ - pos;
    const float bearing =
        ever_seen_ball_ && last.norm() > 0.05f ? control::wrap_angle_f(angle_of(last) - heading) : 1.0f;
    search_dir_ = bearing >= 0.0f ? 1.0f : -1.0f;
  }
  m.heading_rad = heading + search_dir_;
  m.spin = true;
  return m;
}

Brain::Motion Brain::defend(const Sensors& sensors, const GameState& game, const Vec2f& pos, float heading) {
  const float sign = static_cast<float>(game.attack_sign);
  const float own_goal_x = -sign * field_.goal_line_x_m;
  const float guard_y_limit = field_.goal_half_width_m - 0.05f;
  Vec2f guard(own_goal_x + sign * config_.guard_distance_m, 0.0f);
  if (estimate_.ball_valid) guard.y() = std::clamp(0.5f * ball_m_.y(), -guard_y_limit, guard_y_limit);
  if (sensors.ball_in_mouth || (estimate_.ball_valid && (ball_m_ - guard).norm() < config_.clear_radius_m &&
                                sign * (ball_m_.x() - pos.x()) > -0.05f)) {
    return attack(sensors, game, pos, heading);  // clear the ball out of our half
  }
  path_.clear();
  Motion m;
  m.target_m = guard;
  m.heading_rad = estimate_.ball_valid ? angle_of(ball_m_ - pos) : (sign > 0.0f ? 0.0f : control::kPiF);
  m.stop_at = true;
  return m;
}

Actuators Brain::step(const Sensors& sensors, const GameState& game, float dt_s) {
  const float dt = std::clamp(dt_s, 0.0f, 0.1f);
  t_s_ += dt;
  const float heading = sensors.compass_rad;
  Actuators out;

  const Vec2f pos = localize(sensors, game, heading, dt);
  map_obstacles(sensors, pos, heading);

  // 3. Teammate, ball, camera servo, role.
  read_radio(sensors, game);
  update_ball(sensors, pos, heading);
  out.camera_tilt_cmd_rad = tilt_command(config_.geometry.camera, config_.tilt, sensors.camera_tilt_rad,
                                         sensors.ball_seen, sensors.ball_y_px, dt);
  const float ball_distance = (ball_m_ - pos).norm();
  estimate_.role = roles_.update(t_s_, estimate_.ball_valid && own_ball_, ball_distance, game.robot_address, have_mate_,
                                 mate_t_s_, mate_, game.teammate_address);

  behave(sensors, game, pos, heading, dt, out);
  out.motor_duty = duties_;

  // 5. Tell the teammate.
  TeamMessage msg;
  msg.pos_valid = estimate_.pos_valid;
  msg.x_m = pos.x();
  msg.y_m = pos.y();
  msg.ball_valid = estimate_.ball_valid && own_ball_;
  msg.ball_x_m = ball_m_.x();
  msg.ball_y_m = ball_m_.y();
  msg.ball_distance_m = ball_distance;
  msg.role = estimate_.role;
  msg.ball_in_mouth = sensors.ball_in_mouth;
  out.radio_tx_len = encode_team_message(game.robot_address, msg, out.radio_tx);
  return out;
}

// 1. Dead reckoning from the duties commanded last tick (wheel speed = duty * max wheel speed), then sonars.
Vec2f Brain::localize(const Sensors& sensors, const GameState& game, float heading, float dt) {
  {
    control::WheelSpeeds w{};
    for (size_t i = 0; i < kMotorCount; ++i) {
      w[i] = duties_[i] * config_.geometry.max_wheel_speed_mps / config_.geometry.wheel_radius_m;
    }
    const control::BodyVelocity v = kinematics_.body_velocity(w);
    localizer_.predict(control::local_to_global(Vec2f(v.vx_mps, v.vy_mps), heading) * dt);
  }
  // Before the first fix the robot may be anywhere; after it, held robots (not playing) do not move.
  localizer_.update(sensors.sonar_range_m, heading, dt, game.playing || !estimate_.pos_valid);
  localizer_.clamp_to_field(config_.geometry.radius_m);
  fixed_x_ = fixed_x_ || localizer_.x().accepted() > 0;
  fixed_y_ = fixed_y_ || localizer_.y().accepted() > 0;
  const Vec2f pos = localizer_.position();
  estimate_.pos_valid = fixed_x_ && fixed_y_;
  estimate_.x_m = pos.x();
  estimate_.y_m = pos.y();
  estimate_.heading_rad = heading;
  return pos;
}

// 2. Obstacle map from every sonar cone (only once the position is known).
void Brain::map_obstacles(const Sensors& sensors, const Vec2f& pos, float heading) {
  if (!estimate_.pos_valid) return;
  for (int i = 0; i < kSonarCount; ++i) {
    const float a = heading + kSonarSpacingRad * static_cast<float>(i);
    const Vec2f sensor = pos + config_.geometry.sonar_mount_radius_m * Vec2f(std::cos(a), std::sin(a));
    map_.update_from_sonar(sensor, a, config_.geometry.sonar_cone_rad, sensors.sonar_range_m[static_cast<size_t>(i)]);
  }
}

// 4. Behaviour: the role's motion, or away from the outer line; the duties, kick and dribbler into `out`.
void Brain::behave(const Sensors& sensors, const GameState& game, const Vec2f& pos, float heading, float dt,
                   Actuators& out) {
  if (!game.playing) {
    drive_.reset();
    path_.clear();
    line_.reset();
    duties_ = {};
    return;
  }
  const Motion m =
      estimate_.role == Role::kAttacker ? attack(sensors, game, pos, heading) : defend(sensors, game, pos, heading);
  float drive_rad = 0.0f;
  float power = 0.0f;
  bool escaping = false;
  if (estimate_.pos_valid) {
    // Only the outer line matters (penalty-area and centre lines are crossed freely): back into the field.
    float escape_field = 0.0f;
    const bool near = outer_line_escape(pos, field_.goal_line_x_m, field_.half_width_m - config_.outer_area_m,
                                        config_.geometry.radius_m + 0.05f, &escape_field);
    const bool seen = sensors.line[0] || sensors.line[1] || sensors.line[2];
    escaping = line_.update_towards(seen && near, escape_field - heading, dt);
  } else {
    escaping = line_.update(sensors.line, dt);
  }
  if (escaping) {
    drive_rad = heading + line_.escape_body_rad();
    power = line_.power();
  } else {
    const Vec2f next = m.avoid && !m.spin ? around_obstacles(m, pos) : m.target_m;
    const Vec2f to_next = next - pos;
    const float dist = (m.target_m - pos).norm();
    drive_rad = angle_of(to_next);
    if (m.spin) {
      power = std::min(0.3f, dist);
    } else if (m.stop_at) {
      power = dist < 0.02f ? 0.0f : std::min(config_.max_power, 0.15f + 1.5f * dist);
    } else {
      power = config_.max_power;
    }
    if (!m.avoid || m.spin) avoid_side_ = AvoidSide::kStraight;
    if (to_next.norm() < 1e-4f) power = 0.0f;
  }
  duties_ = drive_.update(drive_rad, power, m.heading_rad, heading, dt,
                          sensors.ball_in_mouth ? config_.dribble_max_turn : 1.0f);
  out.kick = should_kick(sensors.ball_in_mouth, pos, heading, game.attack_sign, field_.goal_line_x_m,
                         field_.goal_half_width_m, config_.kick);
  out.dribbler_duty = dribbler_duty(sensors.ball_in_mouth);
}

/// The next point towards the motion's target around the mapped obstacles and the teammate.
Vec2f Brain::around_obstacles(const Motion& m, const Vec2f& pos) {
  size_t n = map_.collect(pos, 0.6f, 2, obstacles_);
  // The teammate is an obstacle the map may not have yet: its outline from its message.
  if (have_mate_ && mate_.pos_valid && t_s_ - mate_t_s_ <= config_.roles.teammate_timeout_s) {
    const Vec2f mate(mate_.x_m, mate_.y_m);
    for (int k = 0; k < 8 && n < obstacles_.size(); ++k) {
      const float a = 0.25f * control::kPiF * static_cast<float>(k);
      obstacles_[n++] = mate + config_.geometry.radius_m * Vec2f(std::cos(a), std::sin(a));
    }
  }
  const auto pts = std::span<const Vec2f>(obstacles_.data(), n);
  Vec2f target = m.target_m;
  // Waypoints on an obstacle cannot be reached: head for the next one (the final point is kept).
  while (!m.stop_at && path_.size() > 1 && !point_clear(path_.top(), pts, config_.avoid.clearance_m)) {
    path_.pop();
    target = path_.top();
  }
  const AvoidResult r = avoid_obstacles_circles(pos, target, pts, config_.avoid, &field_, avoid_side_);
  avoid_side_ = r.side;
  return r.next_m;
}

}  // namespace kickscope::firmware::rcj
