// Scenario runner for controller regression runs: AI policy at the AI rate, delayed link, firmware controller
// at the control rate, slip model at the physics rate; scenario metrics from the true motion.
#include "kickscope/sim/scenario.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

#include "kickscope/core/units.h"
#include "kickscope/firmware/skills.h"
#include "kickscope/sim/firmware_io.h"

namespace kickscope::sim {
namespace {

double wrap_angle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

Vec2 to_local(const Vec2& field, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * field.x() + s * field.y(), -s * field.x() + c * field.y()};
}

firmware::MotionCommand local_command(const Vec2& local_mps, double omega_radps) {
  firmware::MotionCommand cmd;
  cmd.vx_mps = static_cast<float>(local_mps.x());
  cmd.vy_mps = static_cast<float>(local_mps.y());
  cmd.omega_radps = static_cast<float>(omega_radps);
  return cmd;
}

double heading_target_at(const ScenarioSpec& s, double t_s) {
  double h = 0.0;
  for (const HeadingStep& step : s.heading_steps) {
    if (step.t_s <= t_s) h = step.heading_rad;
  }
  return h;
}

}  // namespace

CommandKnot command_at(const std::vector<CommandKnot>& knots, bool hold, double t_s) {
  if (knots.empty() || t_s < knots.front().t_s) return CommandKnot{t_s, 0.0, 0.0, 0.0};
  const auto next =
      std::upper_bound(knots.begin(), knots.end(), t_s, [](double t, const CommandKnot& k) { return t < k.t_s; });
  const CommandKnot& a = *(next - 1);
  if (next == knots.end() || hold) return CommandKnot{t_s, a.vx_mps, a.vy_mps, a.omega_radps};
  const CommandKnot& b = *next;
  const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
  return CommandKnot{t_s, a.vx_mps + u * (b.vx_mps - a.vx_mps), a.vy_mps + u * (b.vy_mps - a.vy_mps),
                     a.omega_radps + u * (b.omega_radps - a.omega_radps)};
}

namespace {

/// One scripted scenario between physics steps: the AI side, the delayed link, the firmware controller, the true
/// motion and the metrics measured on it. run_scenario calls ai_tick, control_tick and physics_step in that
/// order every physics step, then finish.
struct ScenarioRun {
  struct InFlight {
    double arrive_s;
    firmware::MotionCommand cmd;
  };

  ScenarioRun(const ScenarioSpec& s, const firmware::ControllerConfig& controller_config)
      : spec(s),
        control_dt(spec.physics_dt_s * spec.physics_steps_per_control),
        cc(at_control_period(controller_config, control_dt)),
        controller(cc),
        drive(make_drive(cc.geometry, spec.robot)),
        rng(spec.seed),
        line_dir(spec.field_vel_mps.norm() > 0.0
                     ? Vec2(spec.field_vel_mps.normalized())
                     : Vec2(std::cos(spec.start_theta_rad), std::sin(spec.start_theta_rad))) {
    body.set_pose(spec.start_pos_m, spec.start_theta_rad);
    ball.pos_m = spec.ball_pos_m;
    kick_ball(ball, spec.ball_vel_mps, 0.0);
    last_pos_m = body.pos_m;
  }

  void ai_tick(double t);
  firmware::MotionCommand ai_command(double t) const;
  firmware::MotionCommand go_to_command(double theta) const;
  firmware::MotionCommand pass_command(double theta) const;
  firmware::MotionCommand intercept_command(const RobotBody& b, const BallState& bs, double theta) const;
  float omega_towards(double theta, double heading_rad) const;
  bool ball_at_dribbler_now() const;
  void control_tick(double t);
  void measure(double t);
  void physics_step(double t);
  void step_pass_ball(double t);
  void judge_pass(double t);
  void finish();

  const ScenarioSpec& spec;
  const double control_dt;
  const firmware::ControllerConfig cc;
  firmware::RobotController controller;
  const DriveModel drive;
  RobotBody body;
  Sensors sensors;
  Rng rng;
  BallState ball;
  ScenarioTrace out;

  std::deque<InFlight> link;
  firmware::MotionCommand latest;
  std::array<float, control::kMaxWheels> setpoints{};
  double next_ai_s = 0.0;
  double time_to_target_s = kNaN, time_to_ball_s = kNaN;
  double path_length_m = 0.0, min_clearance_m = std::numeric_limits<double>::infinity();
  double path_error_m = 0.0;
  Vec2 last_pos_m;
  const Vec2 line_dir;
  // kPass state: receiving (ball on its way to the robot), held (at the dribbler), or in flight to a teammate.
  bool receiving = true, held = false, in_flight = false, sequence_over = false;
  size_t pass_index = 0;
  int passes_completed = 0;
  double miss_sum_m = 0.0, closest_m = std::numeric_limits<double>::infinity(), sequence_time_s = kNaN;
};

// The AI side at its own rate, into the link with the command latency.
void ScenarioRun::ai_tick(double t) {
  if (t < next_ai_s - 1e-12) return;
  next_ai_s += 1.0 / spec.ai_rate_hz;
  const firmware::MotionCommand cmd = ai_command(t);
  link.push_back({t + spec.command_latency_s, cmd});
  out.command.push_back({t, Vec3(cmd.vx_mps, cmd.vy_mps, cmd.omega_radps)});
}

firmware::MotionCommand ScenarioRun::ai_command(double t) const {
  const double theta = body.theta_rad;
  switch (spec.kind) {
    case ScenarioKind::kCommands: {
      const CommandKnot k = command_at(spec.commands, spec.hold, t);
      return local_command(Vec2(k.vx_mps, k.vy_mps), k.omega_radps);
    }
    case ScenarioKind::kHeadingStep:
      return local_command(to_local(spec.field_vel_mps, theta), omega_towards(theta, heading_target_at(spec, t)));
    case ScenarioKind::kGoTo:
      return go_to_command(theta);
    case ScenarioKind::kIntercept:
      return intercept_command(body, ball, theta);
    case ScenarioKind::kBallFollow:  // run_ball_follow
      break;
    case ScenarioKind::kPass:
      return pass_command(theta);
  }
  return firmware::MotionCommand{};
}

float ScenarioRun::omega_towards(double theta, double heading_rad) const {
  return firmware::omega_to(static_cast<float>(theta), static_cast<float>(heading_rad),
                            static_cast<float>(spec.heading_gain_per_s), cc.max_omega_radps);
}

// kGoTo: around the obstacles to the target, keeping the start heading.
firmware::MotionCommand ScenarioRun::go_to_command(double theta) const {
  std::vector<control::Vec2f> obstacles;
  for (const Vec2& o : spec.obstacles_m) obstacles.push_back(to_f(o));
  const control::Vec2f via =
      firmware::avoid_obstacles(to_f(body.pos_m), to_f(spec.target_m), obstacles, static_cast<float>(spec.clearance_m));
  // Intermediate detour points are passed at speed; only the real target is approached to rest.
  const bool final_leg = (via - to_f(spec.target_m)).norm() < 1e-4f;
  control::Vec2f v = firmware::velocity_to(to_f(body.pos_m), via, spec.ai_limits);
  if (!final_leg && v.norm() > 1e-6f) v = v.normalized() * spec.ai_limits.max_vel_mps;
  const float omega = omega_towards(theta, spec.start_theta_rad);
  return local_command(to_local(Vec2(v.x(), v.y()), theta), omega);
}

// kPass: with the ball held, turn to the next teammate and kick once facing it; otherwise receive.
firmware::MotionCommand ScenarioRun::pass_command(double theta) const {
  firmware::MotionCommand cmd;
  if (held && pass_index < spec.pass_targets_m.size()) {
    const Vec2 target = spec.pass_targets_m[pass_index];
    const Vec2 to_target = target - body.pos_m;
    const float omega = omega_towards(theta, std::atan2(to_target.y(), to_target.x()));
    cmd = local_command(Vec2::Zero(), omega);
    if (firmware::facing(to_f(body.pos_m), static_cast<float>(theta), to_f(target),
                         static_cast<float>(spec.aim_tol_rad))) {
      cmd.kick_speed_mps = firmware::pass_speed_mps(static_cast<float>(to_target.norm()));
    }
  } else if (receiving) {
    cmd = intercept_command(body, ball, theta);
  }
  return cmd;
}

// Receiving skill (kIntercept, kPass): to the intercept point on the rolling ball, facing the ball.
firmware::MotionCommand ScenarioRun::intercept_command(const RobotBody& b, const BallState& bs, double theta) const {
  const control::Vec2f p = firmware::intercept_point(to_f(b.pos_m), spec.ai_limits.max_vel_mps, to_f(bs.pos_m),
                                                     to_f(bs.vel_mps), static_cast<float>(spec.ball.acc_roll_mps2));
  const control::Vec2f v = firmware::velocity_to(to_f(b.pos_m), p, spec.ai_limits);
  const Vec2 to_ball = bs.pos_m - b.pos_m;
  const float omega = omega_towards(theta, std::atan2(to_ball.y(), to_ball.x()));
  return local_command(to_local(Vec2(v.x(), v.y()), theta), omega);
}

bool ScenarioRun::ball_at_dribbler_now() const {
  return firmware::ball_at_dribbler(to_f(body.pos_m), static_cast<float>(body.theta_rad), to_f(ball.pos_m),
                                    static_cast<float>(spec.robot.center_to_dribbler_m + spec.ball.radius_m),
                                    static_cast<float>(spec.reach_m),
                                    static_cast<float>(spec.robot.dribbler_width_m / 2.0));
}

// The firmware at the control rate: the newest command that has arrived, the sensors, the wheel setpoints; a
// kick in kPass; the true motion into the trace and the metrics.
void ScenarioRun::control_tick(double t) {
  bool fresh = false;
  while (!link.empty() && link.front().arrive_s <= t + 1e-12) {
    latest = link.front().cmd;
    link.pop_front();
    fresh = true;
  }
  const SensorReading r = sensors.read(body, spec.robot, cc.geometry.num_wheels, control_dt, rng);
  const firmware::RobotSensors fs = firmware_sensors(r, t, fresh || t < 0.05);
  const firmware::ActuatorOutputs outputs = controller.tick(latest, fs, static_cast<float>(control_dt));
  setpoints = outputs.wheel_speed_radps;
  if (spec.kind == ScenarioKind::kPass && held && outputs.kick_speed_mps > 0.0f) {
    double vz = 0.0;
    kick_ball(ball, kick_velocity(body, outputs.kick_speed_mps, false, &vz), 0.0);
    held = false;
    in_flight = true;
    closest_m = std::numeric_limits<double>::infinity();
  }
  const Vec2 v_local = to_local(body.vel_mps, body.theta_rad);
  out.truth.push_back({t, Vec3(v_local.x(), v_local.y(), body.omega_radps)});
  out.poses.push_back({t, body.pos_m, body.theta_rad});
  measure(t);
}

/// Path length, clearance, path error and the times of reaching the target and the ball, at the control rate.
void ScenarioRun::measure(double t) {
  path_length_m += (body.pos_m - last_pos_m).norm();
  last_pos_m = body.pos_m;
  for (const Vec2& o : spec.obstacles_m) min_clearance_m = std::min(min_clearance_m, (body.pos_m - o).norm());
  const Vec2 rel = body.pos_m - spec.start_pos_m;
  path_error_m = std::max(path_error_m, std::abs(line_dir.x() * rel.y() - line_dir.y() * rel.x()));
  if (std::isnan(time_to_target_s) && (body.pos_m - spec.target_m).norm() <= spec.target_tol_m) {
    time_to_target_s = t;
  }
  if (spec.kind == ScenarioKind::kIntercept && std::isnan(time_to_ball_s) && ball_at_dribbler_now()) {
    time_to_ball_s = t;
  }
}

void ScenarioRun::physics_step(double t) {
  step_robot(body, drive, setpoints, spec.physics_dt_s);
  if (spec.kind == ScenarioKind::kIntercept) step_ball_motion(ball, spec.ball, spec.physics_dt_s);
  if (spec.kind == ScenarioKind::kPass && !sequence_over) step_pass_ball(t);
}

// kPass: the ball at the dribbler or rolling; received at the dribbler; a pass in flight judged.
void ScenarioRun::step_pass_ball(double t) {
  if (held) {
    ball.pos_m = dribbler_point(body, spec.robot, spec.ball.radius_m);
    ball.vel_mps = body.vel_mps;
  } else {
    step_ball_motion(ball, spec.ball, spec.physics_dt_s);
  }
  if (receiving && ball_at_dribbler_now()) {
    receiving = false;
    held = true;
  }
  if (in_flight) judge_pass(t);
}

/// Judges the pass in flight at the ball's closest approach to the teammate (or where it stops); a completed
/// pass comes back from the teammate to where the robot is now.
void ScenarioRun::judge_pass(double t) {
  const Vec2 target = spec.pass_targets_m[pass_index];
  const double d = (ball.pos_m - target).norm();
  closest_m = std::min(closest_m, d);
  if (!(d > closest_m + 0.02 || ball.vel_mps.norm() < spec.ball.stop_speed_mps)) return;
  miss_sum_m += closest_m;
  in_flight = false;
  if (closest_m > spec.pass_tol_m) {
    sequence_over = true;  // missed: the sequence ends here
  } else {
    ++passes_completed;
    ++pass_index;
  }
  if (!sequence_over && pass_index == spec.pass_targets_m.size()) {
    sequence_over = true;
    sequence_time_s = t + spec.physics_dt_s;
  } else if (!sequence_over) {
    const Vec2 back = body.pos_m - target;
    ball = BallState{};
    ball.pos_m = target;
    kick_ball(ball, back.normalized() * firmware::pass_speed_mps(static_cast<float>(back.norm())), 0.0);
    receiving = true;
  }
}

/// Simulated against recorded motion, both from the same start pose: position and heading differences at the
/// recorded times (simulated pose at the nearest control tick).
void add_vs_recorded_metrics(const ScenarioSpec& spec, double control_dt, ScenarioTrace& out) {
  double sum_sq = 0.0, max_m = 0.0, sum_sq_rad = 0.0;
  for (const PoseTrace& rec : spec.recorded_poses) {
    const auto i = std::min(out.poses.size() - 1, static_cast<size_t>(std::max(0L, std::lround(rec.t_s / control_dt))));
    const double d = (out.poses[i].pos_m - rec.pos_m).norm();
    sum_sq += d * d;
    max_m = std::max(max_m, d);
    const double dh = wrap_angle(out.poses[i].theta_rad - rec.theta_rad);
    sum_sq_rad += dh * dh;
  }
  const auto n = static_cast<double>(spec.recorded_poses.size());
  out.metrics["vs_recorded_pos_rmse_m"] = std::sqrt(sum_sq / n);
  out.metrics["vs_recorded_pos_max_m"] = max_m;
  out.metrics["vs_recorded_heading_rmse_rad"] = std::sqrt(sum_sq_rad / n);
}

/// Settling and overshoot after the last heading step, in the direction of that step.
void add_heading_step_metrics(const ScenarioSpec& spec, ScenarioTrace& out) {
  const double t_last = spec.heading_steps.empty() ? 0.0 : spec.heading_steps.back().t_s;
  const double target = heading_target_at(spec, t_last);
  double before = spec.start_theta_rad;
  for (const PoseTrace& p : out.poses) {
    if (p.t_s < t_last) before = p.theta_rad;
  }
  const double direction = wrap_angle(target - before) >= 0.0 ? 1.0 : -1.0;
  double overshoot = 0.0, settled_s = kNaN;
  for (const PoseTrace& p : out.poses) {
    if (p.t_s < t_last) continue;
    const double err = wrap_angle(p.theta_rad - target);
    overshoot = std::max(overshoot, direction * err);
    if (std::abs(err) > spec.heading_tol_rad) {
      settled_s = kNaN;
    } else if (std::isnan(settled_s)) {
      settled_s = p.t_s - t_last;
    }
  }
  out.metrics["heading_overshoot_rad"] = overshoot;
  out.metrics["heading_settling_s"] = settled_s;
}

// The scenario's metrics (docs/regress.md) into out.metrics.
void ScenarioRun::finish() {
  if (!spec.recorded_poses.empty() && !out.poses.empty()) add_vs_recorded_metrics(spec, control_dt, out);
  switch (spec.kind) {
    case ScenarioKind::kCommands:
      break;
    case ScenarioKind::kHeadingStep:
      add_heading_step_metrics(spec, out);
      out.metrics["path_error_m"] = path_error_m;
      break;
    case ScenarioKind::kGoTo:
      out.metrics["time_to_target_s"] = time_to_target_s;
      out.metrics["path_length_m"] = path_length_m;
      out.metrics["min_clearance_m"] = spec.obstacles_m.empty() ? kNaN : min_clearance_m;
      out.metrics["final_error_m"] = (body.pos_m - spec.target_m).norm();
      break;
    case ScenarioKind::kPass: {
      const size_t attempted = pass_index + (sequence_over && pass_index < spec.pass_targets_m.size() ? 1 : 0);
      out.metrics["passes_completed"] = passes_completed;
      out.metrics["pass_miss_mean_m"] = attempted == 0 ? kNaN : miss_sum_m / static_cast<double>(attempted);
      out.metrics["sequence_time_s"] = sequence_time_s;
      break;
    }
    case ScenarioKind::kBallFollow:
      break;
    case ScenarioKind::kIntercept:
      out.metrics["ball_reached"] = std::isnan(time_to_ball_s) ? 0.0 : 1.0;
      out.metrics["time_to_ball_s"] = time_to_ball_s;
      break;
  }
}

}  // namespace

ScenarioTrace run_scenario(const ScenarioSpec& spec, const firmware::ControllerConfig& controller_config) {
  if (spec.kind == ScenarioKind::kBallFollow) return run_ball_follow(spec, controller_config);
  ScenarioRun run(spec, controller_config);
  const auto steps = static_cast<long>(std::lround(spec.duration_s / spec.physics_dt_s));
  for (long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * spec.physics_dt_s;
    run.ai_tick(t);
    if (step % spec.physics_steps_per_control == 0) run.control_tick(t);
    run.physics_step(t);
  }
  run.finish();
  return std::move(run.out);
}

}  // namespace kickscope::sim
