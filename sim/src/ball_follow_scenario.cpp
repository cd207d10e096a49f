// Ball-following scenarios of the KIKS 2024 TDP section 3.3 in the simulator (see ball_follow_scenario.h).
#include "kickscope/sim/ball_follow_scenario.h"

#include <algorithm>
#include <cmath>

#include "kickscope/sim/firmware_io.h"
#include "kickscope/sim/scenario.h"

namespace kickscope::sim {
namespace {

/// The ball's prescribed motion (double precision truth): constant speed, constant turn rate.
struct BallPath {
  Vec2 p0, v0;
  double w;
  Vec2 pos(double t) const {
    if (std::abs(w) < 1e-12) return p0 + v0 * t;
    const double s = std::sin(w * t), c = std::cos(w * t);
    return p0 + Vec2(s * v0.x() - (1.0 - c) * v0.y(), (1.0 - c) * v0.x() + s * v0.y()) / w;
  }
  Vec2 vel(double t) const {
    const double s = std::sin(w * t), c = std::cos(w * t);
    return {c * v0.x() - s * v0.y(), s * v0.x() + c * v0.y()};
  }
};

BallPath path_of(const ScenarioSpec& spec) {
  return {spec.ball_pos_m, spec.ball_vel_mps, spec.ball_follow.ball_turn_radps};
}

firmware::BallFollowConfig config_of(const ScenarioSpec& spec) {
  firmware::BallFollowConfig c;
  c.horizon_s = static_cast<float>(spec.ball_follow.horizon_s);
  c.a21 = static_cast<float>(spec.ball_follow.a21);
  return c;
}

firmware::BallPrediction prediction_of(const ScenarioSpec& spec) {
  firmware::BallPrediction p;
  p.pos_m = to_f(spec.ball_pos_m);
  p.vel_mps = to_f(spec.ball_vel_mps);
  p.turn_radps = static_cast<float>(spec.ball_follow.ball_turn_radps);
  return p;
}

Vec2 to_local(const Vec2& field, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * field.x() + s * field.y(), -s * field.x() + c * field.y()};
}

struct RobotRun {
  Vec2 cost = Vec2::Zero();
  double terminal_error_m = 0.0;
};

RobotRun run_robot(const ScenarioSpec& spec, const firmware::ControllerConfig& controller_config,
                   firmware::FollowInput input, ScenarioTrace* trace) {
  const double control_dt = spec.physics_dt_s * spec.physics_steps_per_control;
  const firmware::ControllerConfig cc = at_control_period(controller_config, control_dt);
  firmware::RobotController controller(cc);
  const DriveModel drive = make_drive(cc.geometry, spec.robot);
  RobotBody body;
  body.set_pose(spec.start_pos_m, spec.start_theta_rad);
  Sensors sensors;
  Rng rng(spec.seed);
  const BallPath ball = path_of(spec);
  const double horizon = spec.ball_follow.horizon_s;
  const double a21 = spec.ball_follow.a21;
  firmware::BallFollowState state;
  firmware::start_ball_follow(state, config_of(spec), 0.0f, to_f(body.pos_m), prediction_of(spec));

  RobotRun out;
  std::array<float, control::kMaxWheels> setpoints{};
  const double duration = std::max(spec.duration_s, horizon);
  const auto steps = static_cast<long>(std::lround(duration / spec.physics_dt_s));
  const auto horizon_step = static_cast<long>(std::lround(horizon / spec.physics_dt_s));
  Vec2 last_rate = Vec2::Zero();
  double last_t = 0.0;
  for (long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * spec.physics_dt_s;
    const Vec2 x1 = ball.pos(t);
    if (step <= horizon_step && (step % spec.physics_steps_per_control == 0 || step == horizon_step)) {
      // J's integrand with the input the robot really applied: g = x2' - a21 (x1 - x2).
      const Vec2 e = x1 - body.pos_m;
      const Vec2 g = body.vel_mps - a21 * e;
      const Vec2 rate = 0.5 * (e.cwiseProduct(e) + g.cwiseProduct(g));
      if (step > 0) out.cost += 0.5 * (t - last_t) * (rate + last_rate);
      last_rate = rate;
      last_t = t;
      if (step == horizon_step) out.terminal_error_m = e.norm();
    }
    if (step % spec.physics_steps_per_control == 0) {
      const control::Vec2f v = firmware::ball_follow_command(state, input, static_cast<float>(t), to_f(body.pos_m),
                                                             to_f(x1), to_f(ball.vel(t)));
      const Vec2 local = to_local(Vec2(v.x(), v.y()), body.theta_rad);
      firmware::MotionCommand cmd;
      cmd.vx_mps = static_cast<float>(local.x());
      cmd.vy_mps = static_cast<float>(local.y());
      cmd.omega_radps = 0.0f;
      const SensorReading r = sensors.read(body, spec.robot, cc.geometry.num_wheels, control_dt, rng);
      const firmware::RobotSensors fs = firmware_sensors(r, t, true);
      setpoints = controller.tick(cmd, fs, static_cast<float>(control_dt)).wheel_speed_radps;
      if (trace != nullptr) {
        const Vec2 v_local = to_local(body.vel_mps, body.theta_rad);
        trace->command.push_back({t, Vec3(cmd.vx_mps, cmd.vy_mps, cmd.omega_radps)});
        trace->truth.push_back({t, Vec3(v_local.x(), v_local.y(), body.omega_radps)});
        trace->poses.push_back({t, body.pos_m, body.theta_rad});
      }
    }
    step_robot(body, drive, setpoints, spec.physics_dt_s);
  }
  return out;
}

}  // namespace

std::map<std::string, double> ideal_ball_follow(const ScenarioSpec& spec, firmware::FollowInput input, double dt_s) {
  const BallPath ball = path_of(spec);
  const double horizon = spec.ball_follow.horizon_s;
  const double a21 = spec.ball_follow.a21;
  firmware::BallFollowState state;
  firmware::start_ball_follow(state, config_of(spec), 0.0f, to_f(spec.start_pos_m), prediction_of(spec));
  const auto steps = std::max(1L, static_cast<long>(std::lround(horizon / dt_s)));
  const double dt = horizon / static_cast<double>(steps);
  Vec2 x2 = spec.start_pos_m, cost = Vec2::Zero(), last_rate = Vec2::Zero();
  for (long i = 0; i <= steps; ++i) {
    const double t = dt * static_cast<double>(i);
    const Vec2 x1 = ball.pos(t), f = ball.vel(t);
    // At t = T the inputs switch to f by contract; the integrand's end point takes the formula's limit instead.
    const auto tf = static_cast<float>(i == steps ? t - 0.5 * dt : t);
    const control::Vec2f gf = input == firmware::FollowInput::kConsensus
                                  ? firmware::consensus_input(state, tf, to_f(f))
                                  : firmware::optimal_input(state, tf, to_f(x1), to_f(f));
    const Vec2 g(gf.x(), gf.y());
    const Vec2 e = x1 - x2;
    const Vec2 rate = 0.5 * (e.cwiseProduct(e) + g.cwiseProduct(g));
    if (i > 0) cost += 0.5 * dt * (rate + last_rate);
    last_rate = rate;
    if (i == steps) {
      return {{"cost_x", cost.x()}, {"cost_y", cost.y()}, {"cost", cost.sum()}, {"terminal_error_m", e.norm()}};
    }
    x2 += dt * (a21 * e + g);
  }
  return {};
}

ScenarioTrace run_ball_follow(const ScenarioSpec& spec, const firmware::ControllerConfig& controller) {
  ScenarioTrace out;
  const RobotRun c = run_robot(spec, controller, firmware::FollowInput::kConsensus, nullptr);
  const RobotRun o = run_robot(spec, controller, firmware::FollowInput::kOptimal, &out);
  out.metrics["cost_consensus_x"] = c.cost.x();
  out.metrics["cost_consensus_y"] = c.cost.y();
  out.metrics["cost_consensus"] = c.cost.sum();
  out.metrics["cost_optimal_x"] = o.cost.x();
  out.metrics["cost_optimal_y"] = o.cost.y();
  out.metrics["cost_optimal"] = o.cost.sum();
  out.metrics["cost_ratio"] = c.cost.sum() > 0.0 ? o.cost.sum() / c.cost.sum() : 1.0;
  out.metrics["terminal_error_consensus_m"] = c.terminal_error_m;
  out.metrics["terminal_error_optimal_m"] = o.terminal_error_m;
  out.metrics["ideal_cost_consensus"] = ideal_ball_follow(spec, firmware::FollowInput::kConsensus).at("cost");
  out.metrics["ideal_cost_optimal"] = ideal_ball_follow(spec, firmware::FollowInput::kOptimal).at("cost");
  return out;
}

}  // namespace kickscope::sim
