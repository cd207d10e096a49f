// The simple SSL team AI (see team_ai.h): role assignment, behaviours per referee situation, kick decisions.
#include "kickscope/firmware/team_ai.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kickscope::firmware {

namespace {

constexpr int kMaxAll = 2 * kMaxTeamRobots;
constexpr float kHeadingGain = 5.0f;  ///< 1/s, P gain turning robots towards their heading targets

/// Per-tick geometry shared by all behaviours. `u` is the coordinate along our attack direction (x * s).
struct Ctx {
  const WorldView& w;
  const TeamAiConfig& c;
  float s = 1.0f;
  Vec2f own_goal = Vec2f::Zero();
  Vec2f opp_goal = Vec2f::Zero();
  std::array<Vec2f, kMaxAll> all{};  ///< own robots first, then opponents
  int n_all = 0;
  std::array<Vec2f, kMaxTeamRobots> opp{};
  int n_opp = 0;

  float u(const Vec2f& p) const { return p.x() * s; }
  Vec2f from_u(float u_m, float y_m) const { return {u_m * s, y_m}; }
  std::span<const Vec2f> opponents() const { return {opp.data(), static_cast<size_t>(n_opp)}; }
};

float angle_of(const Vec2f& v) {
  return std::atan2(v.y(), v.x());
}

/// Obstacles for own robot `self`: every other robot (and optionally the ball).
int obstacles_for(const Ctx& ctx, int self, bool with_ball, std::array<Vec2f, kMaxAll + 1>& out) {
  int n = 0;
  for (int i = 0; i < ctx.n_all; ++i)
    if (i != self) out[n++] = ctx.all[i];
  if (with_ball) out[n++] = ctx.w.ball_pos_m;
  return n;
}

Vec2f keep_away(const Vec2f& p, const Vec2f& center, float radius_m, const Vec2f& fallback_dir) {
  const Vec2f d = p - center;
  const float n = d.norm();
  if (n >= radius_m) return p;
  const Vec2f dir = n > 1e-3f ? Vec2f(d / n) : fallback_dir;
  return center + dir * radius_m;
}

Vec2f keep_away_segment(const Vec2f& p, const Vec2f& a, const Vec2f& b, float radius_m, const Vec2f& fallback_dir) {
  const Vec2f ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0.0f ? std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
  return keep_away(p, a + t * ab, radius_m, fallback_dir);
}

/// Keeps a target on the field and, for field players, out of both defense areas (with margins).
Vec2f legal_target(const Ctx& ctx, Vec2f p, bool keeper) {
  const WorldView& w = ctx.w;
  p = clamp_to_field(p, w.field_half_length_m, w.field_half_width_m, keeper ? 0.0f : 0.12f);
  if (keeper) return p;
  const float hl = w.field_half_length_m;
  const float half_def_w = 0.5f * w.defense_width_m;
  const float own_margin = 0.15f, opp_margin = 0.3f;
  float u = ctx.u(p);
  if (u < -hl + w.defense_depth_m + own_margin && std::abs(p.y()) < half_def_w + own_margin) {
    u = -hl + w.defense_depth_m + own_margin;
  }
  if (u > hl - w.defense_depth_m - opp_margin && std::abs(p.y()) < half_def_w + opp_margin) {
    u = hl - w.defense_depth_m - opp_margin;
  }
  return ctx.from_u(u, p.y());
}

/// Fills the motion part of `it` for own robot `self` moving to `target_m` facing `heading_rad`.
/// `keep_from_ball_m` > 0 routes around a circle of that radius about the ball (STOP, kick-off, set pieces).
void drive(const Ctx& ctx, int self, RobotIntent& it, const Vec2f& target_m, float heading_rad, float max_speed_mps,
           bool avoid, bool avoid_ball = false, float keep_from_ball_m = 0.0f) {
  const RobotView& r = ctx.w.own[self];
  Vec2f waypoint = target_m;
  if (keep_from_ball_m > 0.0f) {
    const Vec2f ball[] = {ctx.w.ball_pos_m};
    waypoint = avoid_obstacles(r.pos_m, target_m, ball, keep_from_ball_m);
  }
  if (avoid && waypoint == target_m) {
    std::array<Vec2f, kMaxAll + 1> obs{};
    const int n = obstacles_for(ctx, self, avoid_ball, obs);
    waypoint =
        avoid_obstacles(r.pos_m, target_m, {obs.data(), static_cast<size_t>(n)}, 2.0f * ctx.c.robot_radius_m + 0.05f);
  }
  // Brake for the final target, not for the detour point.
  const float to_wp = (waypoint - r.pos_m).norm();
  const float total = to_wp + (target_m - waypoint).norm();
  const control::ProfileLimits lim{ctx.c.limits.max_acc_mps2, std::min(max_speed_mps, ctx.c.limits.max_vel_mps)};
  Vec2f v = Vec2f::Zero();
  if (total > 0.01f && to_wp > 1e-4f) {
    const float speed = std::min({lim.max_vel_mps, std::sqrt(2.0f * lim.max_acc_mps2 * total), 4.0f * total});
    v = (waypoint - r.pos_m) * (speed / to_wp);
  }
  const float omega = omega_to(r.orientation_rad, heading_rad, kHeadingGain, ctx.c.max_omega_radps);
  it.vel_global_mps = v;
  const Vec2f local = control::global_to_local(v, r.orientation_rad);
  it.command.vx_mps = local.x();
  it.command.vy_mps = local.y();
  it.command.omega_radps = omega;
  if (it.action == Action::kNone) it.action = Action::kMove;
  if (it.target_m == Vec2f::Zero()) it.target_m = target_m;
}

void stand_still(RobotIntent& it) {
  it.command = {};
  it.vel_global_mps = Vec2f::Zero();
  it.action = Action::kNone;
}

float nearest_opponent_distance(const Ctx& ctx, const Vec2f& p) {
  float best = std::numeric_limits<float>::infinity();
  for (int i = 0; i < ctx.n_opp; ++i) best = std::min(best, (ctx.opp[i] - p).norm());
  return best;
}

/// The opponents' last field-player line (largest u excluding the deepest robot, usually their keeper).
float opponent_line_u(const Ctx& ctx) {
  float first = -std::numeric_limits<float>::infinity(), second = first;
  for (int i = 0; i < ctx.n_opp; ++i) {
    const float u = ctx.u(ctx.opp[i]);
    if (u > first) {
      second = first;
      first = u;
    } else if (u > second) {
      second = u;
    }
  }
  if (ctx.n_opp < 2) return ctx.w.field_half_length_m - ctx.w.defense_depth_m - 0.5f;
  return second;
}

}  // namespace

/// One frame of the team AI: the geometry of the view, the roles of this frame (indices into WorldView::own, -1 for
/// none) and the formation targets of the running play. Filled by tick, assign_roles and plan_formation, in that
/// order; read by the behaviours.
struct TeamAi::Tick {
  Tick(const WorldView& world, const TeamAiConfig& c) : ctx{world, c} {
    ctx.s = world.attack_sign >= 0 ? 1.0f : -1.0f;
    ctx.own_goal = {-ctx.s * world.field_half_length_m, 0.0f};
    ctx.opp_goal = {ctx.s * world.field_half_length_m, 0.0f};
    n_own = std::clamp(world.num_own, 0, kMaxTeamRobots);
    ctx.n_opp = std::clamp(world.num_opponents, 0, kMaxTeamRobots);
    for (int i = 0; i < n_own; ++i) ctx.all[ctx.n_all++] = world.own[i].pos_m;
    for (int i = 0; i < ctx.n_opp; ++i) {
      ctx.opp[i] = world.opponents[i].pos_m;
      ctx.all[ctx.n_all++] = world.opponents[i].pos_m;
    }
    ball = world.ball_pos_m;
    ball_speed = world.ball_vel_mps.norm();
    t = world.t_s;
    to_own_goal = (ctx.own_goal - ball).normalized();
    hl = world.field_half_length_m;
    hw = world.field_half_width_m;
    vmax = c.limits.max_vel_mps;
    stop_radius = c.stop_distance_m + c.robot_radius_m + 0.1f;
  }

  Ctx ctx;
  int n_own = 0;
  Vec2f ball = Vec2f::Zero();
  float ball_speed = 0.0f;
  float t = 0.0f;
  Vec2f to_own_goal = Vec2f::Zero();
  float hl = 0.0f;           ///< field half length
  float hw = 0.0f;           ///< field half width
  float vmax = 0.0f;         ///< the config's speed limit
  float stop_radius = 0.0f;  ///< distance to keep from the ball in STOP and opponent set pieces
  int keeper = -1;
  int receiver = -1;  ///< receiver of our pass in flight
  int handler = -1;
  std::array<int, kMaxTeamRobots> rest{};  ///< field players other than keeper and handler, sorted by u
  int n_rest = 0;
  int n_def = 0;  ///< the first n_def of `rest` defend
  std::array<Vec2f, kMaxTeamRobots> formation{};
};

TeamAi::TeamAi(const TeamAiConfig& config) : config_(config), rng_(config.seed) {}

const TeamCommands& TeamAi::tick(const WorldView& world) {
  Tick f(world, config_);
  commands_.count = f.n_own;
  for (int i = 0; i < f.n_own; ++i) {
    commands_.intents[i] = RobotIntent{};
    commands_.intents[i].robot_id = world.own[i].id;
  }
  if (f.n_own == 0) return commands_;

  assign_roles(f);
  redraw_runs(f.t);
  plan_formation(f);
  switch (world.situation) {
    case GameSituation::kHalt:
      for (int i = 0; i < f.n_own; ++i) stand_still(commands_.intents[i]);
      break;
    case GameSituation::kStop:
    case GameSituation::kTheirFreeKick:
    case GameSituation::kTheirKickoff:
      hold_off(f);
      break;
    case GameSituation::kOurKickoff:
    case GameSituation::kOurFreeKick:
    case GameSituation::kOurPenalty:
      take_set_piece(f);
      break;
    case GameSituation::kTheirPenalty:
      defend_penalty(f);
      break;
    case GameSituation::kOurBallPlacement:
      place_ball(f);
      break;
    case GameSituation::kTheirBallPlacement:
      clear_placement(f);
      break;
    case GameSituation::kRunning:
      play(f);
      break;
  }
  return commands_;
}

// ---- roles ----
void TeamAi::assign_roles(Tick& f) {
  const WorldView& world = f.ctx.w;
  const TeamAiConfig& c = config_;
  const int n_own = f.n_own;
  const Vec2f ball = f.ball;
  for (int i = 0; i < n_own; ++i)
    if (world.own[i].id == world.goalkeeper_id) f.keeper = i;
  const int keeper = f.keeper;
  auto index_of = [&](int id) {
    for (int i = 0; i < n_own; ++i)
      if (world.own[i].id == id) return i;
    return -1;
  };

  // A pass in flight keeps its receiver as ball handler; cancel it when the ball never left or stopped.
  if (pass_receiver_id_ >= 0) {
    f.receiver = index_of(pass_receiver_id_);
    const bool expired = f.t > pass_until_t_s_ || (f.t > pass_kick_t_s_ + 0.3f && f.ball_speed < 0.3f);
    if (f.receiver < 0 || expired || world.situation != GameSituation::kRunning) {
      pass_receiver_id_ = -1;
      f.receiver = -1;
    }
  }
  const bool ball_in_own_defense = std::abs(ball.y()) < 0.5f * world.defense_width_m &&
                                   f.ctx.u(ball) < -world.field_half_length_m + world.defense_depth_m;
  int handler = f.receiver;
  if (handler < 0 && ball_in_own_defense && keeper >= 0 && world.situation == GameSituation::kRunning) {
    handler = keeper;
  }
  if (handler < 0) {
    float best = std::numeric_limits<float>::infinity();
    for (int i = 0; i < n_own; ++i) {
      if (i == keeper) continue;
      const RobotView& r = world.own[i];
      const Vec2f ip =
          intercept_point(r.pos_m, 0.7f * c.limits.max_vel_mps, ball, world.ball_vel_mps, c.ball_decel_mps2);
      float cost = (ip - r.pos_m).norm();
      if (r.id == ball_handler_id_) cost -= 0.3f;  // hysteresis
      if (cost < best) {
        best = cost;
        handler = i;
      }
    }
  }
  f.handler = handler;
  const int previous_handler_id = ball_handler_id_;
  ball_handler_id_ = handler >= 0 ? world.own[handler].id : -1;
  if (ball_handler_id_ != previous_handler_id) {
    handler_plan_ = Action::kNone;
    dribble_robot_id_ = -1;
    dribble_exhausted_ = false;
  }

  // Field players other than keeper and handler, sorted by u: the deepest ones defend.
  for (int i = 0; i < n_own; ++i)
    if (i != keeper && i != handler) f.rest[f.n_rest++] = i;
  std::sort(f.rest.begin(), f.rest.begin() + f.n_rest,
            [&](int a, int b) { return f.ctx.u(world.own[a].pos_m) < f.ctx.u(world.own[b].pos_m); });
  f.n_def = f.n_rest >= 2 ? f.n_rest / 2 : 0;
  for (int i = 0; i < n_own; ++i) commands_.intents[i].role = Role::kAttacker;
  for (int k = 0; k < f.n_def; ++k) commands_.intents[f.rest[k]].role = Role::kDefender;
  if (keeper >= 0) commands_.intents[keeper].role = Role::kGoalkeeper;
  if (handler >= 0) commands_.intents[handler].role = Role::kBallHandler;
}

/// Attacker runs are redrawn every 2.5 to 4 s so that the team's shape (and offside positions) varies;
/// runs_redrawn_t_s_ holds the time of the next redraw.
void TeamAi::redraw_runs(float t_s) {
  if (runs_redrawn_t_s_ < 0.0f || t_s > runs_redrawn_t_s_) {
    for (int k = 0; k < kMaxTeamRobots; ++k) {
      run_offset_u_m_[k] = rng_.uniform(-0.8f, 1.2f);
      run_offset_y_m_[k] = rng_.uniform(-0.5f, 0.5f);
    }
    support_side_ = rng_.uniform() < 0.5f ? -1.0f : 1.0f;
    runs_redrawn_t_s_ = t_s + rng_.uniform(2.5f, 4.0f);
  }
}

// ---- formation targets (running play) ----
void TeamAi::plan_formation(Tick& f) const {
  const WorldView& world = f.ctx.w;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  const float hl = f.hl;
  const float hw = f.hw;
  const int n_def = f.n_def;
  // Defenders: a line in front of our defense area that follows the ball (the offside line).
  const float line_u = std::clamp(ctx.u(ball) - 1.2f, -hl + world.defense_depth_m + 0.35f, -0.5f);
  std::array<int, kMaxTeamRobots> defs{};
  for (int k = 0; k < n_def; ++k) defs[k] = f.rest[k];
  std::sort(defs.begin(), defs.begin() + n_def,
            [&](int a, int b) { return world.own[a].pos_m.y() < world.own[b].pos_m.y(); });
  const float spacing = std::min(0.9f, 2.0f * hw / static_cast<float>(n_def + 1));
  for (int k = 0; k < n_def; ++k) {
    const float y = 0.4f * ball.y() + (static_cast<float>(k) - 0.5f * static_cast<float>(n_def - 1)) * spacing;
    f.formation[defs[k]] = ctx.from_u(line_u, std::clamp(y, -hw + 0.2f, hw - 0.2f));
  }
  // Attackers: the first one supports the ball, the others run behind the opponents' line in lanes.
  const float opp_line = opponent_line_u(ctx);
  const int n_att = f.n_rest - n_def;
  for (int k = 0; k < n_att; ++k) {
    const int i = f.rest[n_def + k];
    Vec2f p;
    if (k == 0) {
      p = ctx.from_u(ctx.u(ball) + 1.5f, ball.y() + support_side_ * 1.5f);
      if (std::abs(p.y()) > hw - 0.3f) p.y() = ball.y() - support_side_ * 1.5f;
    } else {
      const float lane = -hw + 2.0f * hw * (static_cast<float>(k) - 0.5f) / static_cast<float>(std::max(1, n_att - 1));
      const float u = std::clamp(opp_line + run_offset_u_m_[i], 0.3f, hl - world.defense_depth_m - 0.35f);
      p = ctx.from_u(u, lane * 0.8f + run_offset_y_m_[i]);
    }
    if (f.handler >= 0) p = keep_away(p, world.own[f.handler].pos_m, 1.2f, Vec2f(0.0f, 1.0f));
    f.formation[i] = p;
  }
}

// ---- the keeper ----
void TeamAi::keep_goal(const Tick& f, bool allow_intercept) {
  const int keeper = f.keeper;
  if (keeper < 0 || keeper == f.handler) return;
  const WorldView& world = f.ctx.w;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  RobotIntent& it = commands_.intents[keeper];
  const RobotView& r = world.own[keeper];
  const int own_side = -static_cast<int>(ctx.s);
  Vec2f target = keeper_position(ball, ctx.own_goal, world.goal_width_m, own_side, 0.15f);
  it.action = Action::kKeep;
  const Vec2f v = world.ball_vel_mps;
  const float line_x = ctx.own_goal.x() - static_cast<float>(own_side) * 0.15f;
  if (allow_intercept && f.ball_speed > 1.0f && v.dot(ctx.own_goal - ball) > 0.0f && std::abs(v.x()) > 1e-3f) {
    const float tc = (line_x - ball.x()) / v.x();
    const float y = ball.y() + v.y() * tc;
    if (tc > 0.0f && std::abs(y) < 0.5f * world.goal_width_m + 0.2f) {
      target = {line_x, std::clamp(y, -0.5f * world.goal_width_m, 0.5f * world.goal_width_m)};
      it.action = Action::kIntercept;
    }
  }
  it.target_m = target;
  drive(ctx, keeper, it, target, angle_of(ball - r.pos_m), config_.limits.max_vel_mps, false);
}

// ---- the ball handler ----
// Plans a kick (shot, pass, clear) or a dribble and executes it; `can_dribble` false for set pieces.
void TeamAi::handle_ball(const Tick& f, bool can_dribble, bool shoot_only) {
  const int handler = f.handler;
  if (handler < 0) return;
  const TeamAiConfig& c = config_;
  const Vec2f ball = f.ball;
  RobotIntent& it = commands_.intents[handler];
  const RobotView& r = f.ctx.w.own[handler];
  const bool is_keeper = handler == f.keeper;
  if (f.receiver == handler && f.ball_speed > 0.3f) {
    const Vec2f ip =
        intercept_point(r.pos_m, 0.8f * c.limits.max_vel_mps, ball, f.ctx.w.ball_vel_mps, c.ball_decel_mps2);
    it.action = Action::kIntercept;
    it.target_m = ip;
    it.command.dribbler_rpm = 10000.0f;
    drive(f.ctx, handler, it, legal_target(f.ctx, ip, is_keeper), angle_of(ball - r.pos_m), c.limits.max_vel_mps,
          false);
    return;
  }

  // (Re)plan every 0.4 s, or when the previous plan is gone.
  if (dribble_robot_id_ == r.id && (ball - dribble_start_m_).norm() > 0.8f) dribble_exhausted_ = true;
  const bool dribble_ok = can_dribble && !dribble_exhausted_;
  if (handler_plan_ == Action::kNone || f.t - decision_t_s_ > 0.4f ||
      (handler_plan_ == Action::kDribble && !dribble_ok)) {
    plan_ball_handler(f, dribble_ok, shoot_only, is_keeper);
  }
  execute_ball_plan(f, is_keeper);
}

/// Chooses the handler's plan: a shot, a pass to the best-placed teammate, a clearance or a dribble.
void TeamAi::plan_ball_handler(const Tick& f, bool dribble_ok, bool shoot_only, bool is_keeper) {
  const WorldView& world = f.ctx.w;
  const TeamAiConfig& c = config_;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  decision_t_s_ = f.t;
  const ShotChoice shot = choose_shot(ball, ctx.opp_goal, world.goal_width_m, ctx.opponents(), c.ball_radius_m + 0.06f);
  const float goal_dist = (ctx.opp_goal - ball).norm();
  const float pressure = nearest_opponent_distance(ctx, ball);
  int best = -1;
  float best_score = -std::numeric_limits<float>::infinity();
  Vec2f best_point = Vec2f::Zero();
  if (!shoot_only) {
    for (int j = 0; j < f.n_own; ++j) {
      if (j == f.handler || j == f.keeper) continue;
      const RobotView& m = world.own[j];
      const Vec2f p = legal_target(ctx, m.pos_m + 0.4f * m.vel_mps, false);
      const float d = (p - ball).norm();
      if (d < 1.0f || d > 7.0f) continue;
      const float clear = lane_clearance(ball, p, ctx.opponents());
      if (clear < 0.2f) continue;
      const float score = (ctx.u(p) - ctx.u(ball)) * 0.6f + std::min(clear, 1.0f) +
                          std::min(nearest_opponent_distance(ctx, p), 1.5f) - 0.1f * d + rng_.uniform(0.0f, 1.0f);
      if (score > best_score) {
        best_score = score;
        best = j;
        best_point = p;
      }
    }
  }
  const bool can_shoot = goal_dist < c.shot_range_m && shot.open_width_m >= 0.12f;
  plan_chip_ = false;
  handler_plan_target_ = -1;
  if (shoot_only || (can_shoot && (best < 0 || rng_.uniform() < 0.6f))) {
    handler_plan_ = Action::kShoot;
    handler_plan_point_ = shot.target_m + Vec2f(0.0f, rng_.uniform(-0.05f, 0.05f));
    plan_kick_speed_mps_ = rng_.uniform(c.min_shot_mps, c.max_shot_mps);
  } else if (best >= 0 && (best_score > 0.8f || pressure < 0.6f || !dribble_ok || is_keeper)) {
    handler_plan_ = Action::kPass;
    handler_plan_target_ = world.own[best].id;
    handler_plan_point_ = best_point;
    plan_kick_speed_mps_ = std::clamp(pass_speed_mps((best_point - ball).norm()), c.min_pass_mps, c.max_pass_mps);
  } else if (!dribble_ok || is_keeper || (ctx.u(ball) < -f.hl / 3.0f && pressure < 0.8f)) {
    handler_plan_ = Action::kClear;
    const float side = ball.y() >= 0.0f ? 1.0f : -1.0f;
    handler_plan_point_ = ctx.from_u(std::min(ctx.u(ball) + 3.5f, f.hl - 1.5f), side * 0.7f * f.hw);
    plan_kick_speed_mps_ = 4.5f;
    plan_chip_ = true;
  } else {
    handler_plan_ = Action::kDribble;
    Vec2f goal_dir = (ctx.opp_goal - ball).normalized();
    handler_plan_point_ = legal_target(ctx, ball + 0.7f * goal_dir, false);
    plan_kick_speed_mps_ = 0.0f;
  }
}

/// Carries out the handler's plan: to the ball (intercepting a rolling one, else behind it on the aim line), then
/// turn to the aim and kick, or dribble.
void TeamAi::execute_ball_plan(const Tick& f, bool is_keeper) {
  const int handler = f.handler;
  const TeamAiConfig& c = config_;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  const float t = f.t;
  RobotIntent& it = commands_.intents[handler];
  const RobotView& r = ctx.w.own[handler];
  const Vec2f aim = handler_plan_point_;
  const Vec2f aim_dir = (aim - ball).norm() > 1e-3f ? Vec2f((aim - ball).normalized()) : Vec2f(ctx.s, 0.0f);
  const bool at_ball =
      ball_at_dribbler(r.pos_m, r.orientation_rad, ball, c.dribbler_front_m + c.ball_radius_m, 0.04f, 0.035f);
  it.target_robot_id = handler_plan_ == Action::kPass ? handler_plan_target_ : -1;
  it.target_m = aim;

  if (!at_ball && f.ball_speed > 0.5f) {
    const Vec2f ip = intercept_point(r.pos_m, 0.8f * c.limits.max_vel_mps, ball, ctx.w.ball_vel_mps, c.ball_decel_mps2);
    it.action = Action::kIntercept;
    it.target_m = ip;
    it.target_robot_id = -1;
    it.command.dribbler_rpm = 10000.0f;
    drive(ctx, handler, it, legal_target(ctx, ip, is_keeper), angle_of(ball - r.pos_m), c.limits.max_vel_mps, false);
    return;
  }
  if (!at_ball) {
    // Get behind the ball on the aim line: around it first when on the wrong side.
    const float behind = (r.pos_m - ball).dot(-aim_dir);
    const Vec2f lateral = (r.pos_m - ball) - behind * (-aim_dir);
    const Vec2f contact = ball - aim_dir * (c.dribbler_front_m + c.ball_radius_m);
    Vec2f target = contact;
    bool avoid_ball = false;
    if (behind < 0.1f || lateral.norm() > 0.08f) {
      target = ball - aim_dir * 0.3f;
      avoid_ball = true;
    }
    it.action = Action::kMove;
    it.target_robot_id = -1;
    it.target_m = target;
    it.command.dribbler_rpm = avoid_ball ? 0.0f : 10000.0f;
    drive(ctx, handler, it, target, angle_of(aim_dir), avoid_ball ? c.limits.max_vel_mps : 1.0f, avoid_ball,
          avoid_ball);
    return;
  }

  // Ball at the dribbler: turn to the aim and kick, or dribble.
  it.action = handler_plan_;
  it.command.dribbler_rpm = 10000.0f;
  if (handler_plan_ == Action::kDribble) {
    if (dribble_robot_id_ != r.id) {
      dribble_robot_id_ = r.id;
      dribble_start_m_ = ball;
    }
    drive(ctx, handler, it, aim, angle_of(aim_dir), 1.0f, true);
    return;
  }
  const float tol = handler_plan_ == Action::kShoot ? 0.5f * c.kick_angle_tol_rad : c.kick_angle_tol_rad;
  drive(ctx, handler, it, r.pos_m, angle_of(aim_dir), 0.5f, false);
  it.command.omega_radps = std::clamp(it.command.omega_radps, -3.0f, 3.0f);
  if (facing(r.pos_m, r.orientation_rad, aim, tol)) {
    it.command.kick_speed_mps = plan_kick_speed_mps_;
    it.command.chip = plan_chip_;
    it.command.dribbler_rpm = 0.0f;
    if (handler_plan_ == Action::kPass) {
      pass_receiver_id_ = handler_plan_target_;
      pass_kick_t_s_ = t;
      pass_until_t_s_ = t + (aim - ball).norm() / std::max(1.0f, 0.6f * plan_kick_speed_mps_) + 0.8f;
    }
    dribble_robot_id_ = -1;
    dribble_exhausted_ = false;
  }
}

/// Own robot i to its formation target (kept `ball_radius` from the ball when > 0, in our half when
/// `stay_own_half`), facing the ball.
void TeamAi::formation_move(const Tick& f, int i, float max_speed, float ball_radius, bool stay_own_half) {
  const Ctx& ctx = f.ctx;
  RobotIntent& it = commands_.intents[i];
  const RobotView& r = ctx.w.own[i];
  Vec2f target = f.formation[i];
  if (stay_own_half) target = ctx.from_u(std::min(ctx.u(target), -0.2f), target.y());
  if (ball_radius > 0.0f) target = keep_away(target, f.ball, ball_radius, f.to_own_goal);
  target = legal_target(ctx, target, false);
  it.action = Action::kMove;
  it.target_m = target;
  drive(ctx, i, it, target, angle_of(f.ball - r.pos_m), max_speed, true, false, ball_radius);
}

// ---- STOP and the opponents' free kick or kick-off: keep the distance, the handler blocks the way to our goal ----
void TeamAi::hold_off(const Tick& f) {
  const WorldView& world = f.ctx.w;
  const TeamAiConfig& c = config_;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  const bool stop = world.situation == GameSituation::kStop;
  const bool kickoff = world.situation == GameSituation::kTheirKickoff;
  const float speed = stop ? std::min(f.vmax, c.stop_speed_mps) : f.vmax;
  const float radius = kickoff ? 0.5f + c.robot_radius_m + 0.15f : f.stop_radius;
  keep_goal(f, false);
  for (int k = 0; k < f.n_own; ++k) {
    if (k == f.keeper) continue;
    if (k == f.handler) {
      // Block the direct way to our goal, at the required distance.
      RobotIntent& it = commands_.intents[k];
      Vec2f target = ball + f.to_own_goal * radius;
      if (kickoff) target = ctx.from_u(std::min(ctx.u(target), -0.2f), target.y());
      target = legal_target(ctx, target, false);
      target = keep_away(target, ball, radius, f.to_own_goal);
      it.action = Action::kMove;
      it.target_m = target;
      drive(ctx, k, it, target, angle_of(ball - world.own[k].pos_m), speed, true, false, radius);
    } else {
      formation_move(f, k, speed, radius, kickoff);
    }
  }
}

// ---- our kick-off, free kick or penalty: the handler takes it once allowed, the others keep their places ----
void TeamAi::take_set_piece(const Tick& f) {
  const WorldView& world = f.ctx.w;
  const TeamAiConfig& c = config_;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  const float vmax = f.vmax;
  const float hw = f.hw;
  const int handler = f.handler;
  const bool kickoff = world.situation == GameSituation::kOurKickoff;
  const bool penalty = world.situation == GameSituation::kOurPenalty;
  const bool may_kick = world.situation == GameSituation::kOurFreeKick || world.normal_start;
  keep_goal(f, false);
  if (handler >= 0 && handler != f.keeper) {
    if (may_kick) {
      handle_ball(f, false, penalty);
    } else {
      RobotIntent& it = commands_.intents[handler];
      const Vec2f goal_dir = (ctx.opp_goal - ball).normalized();
      const Vec2f target = ball - goal_dir * (c.dribbler_front_m + c.ball_radius_m + 0.15f);
      it.action = Action::kMove;
      it.target_m = target;
      drive(ctx, handler, it, target, angle_of(goal_dir), vmax, true, true);
    }
  }
  for (int k = 0; k < f.n_own; ++k) {
    if (k == f.keeper || k == handler) continue;
    if (penalty) {
      RobotIntent& it = commands_.intents[k];
      const float y = -hw + 0.4f + (2.0f * hw - 0.8f) * static_cast<float>(k) / static_cast<float>(f.n_own);
      const Vec2f target = legal_target(ctx, ctx.from_u(ctx.u(ball) - 1.3f, y), false);
      it.action = Action::kMove;
      it.target_m = target;
      drive(ctx, k, it, target, angle_of(ball - world.own[k].pos_m), vmax, true);
    } else {
      formation_move(f, k, vmax, kickoff ? 0.5f + c.robot_radius_m + 0.15f : 0.0f, kickoff);
    }
  }
}

// ---- their penalty: the keeper on its line, everyone else behind the ball ----
void TeamAi::defend_penalty(const Tick& f) {
  const WorldView& world = f.ctx.w;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  const float vmax = f.vmax;
  const float hw = f.hw;
  for (int k = 0; k < f.n_own; ++k) {
    RobotIntent& it = commands_.intents[k];
    if (k == f.keeper) {
      const int own_side = -static_cast<int>(ctx.s);
      const Vec2f target = keeper_position(ball, ctx.own_goal, world.goal_width_m, own_side, 0.0f);
      it.action = Action::kKeep;
      it.target_m = target;
      drive(ctx, k, it, target, angle_of(ball - world.own[k].pos_m), vmax, false);
      continue;
    }
    const float y = -hw + 0.4f + (2.0f * hw - 0.8f) * static_cast<float>(k) / static_cast<float>(f.n_own);
    const Vec2f target = legal_target(ctx, ctx.from_u(ctx.u(ball) + 1.3f, y), false);
    it.action = Action::kMove;
    it.target_m = target;
    drive(ctx, k, it, target, angle_of(ball - world.own[k].pos_m), vmax, true);
  }
}

// ---- our ball placement: the handler dribbles the ball to the spot, the others keep off its way ----
void TeamAi::place_ball(const Tick& f) {
  const WorldView& world = f.ctx.w;
  const TeamAiConfig& c = config_;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  const float vmax = f.vmax;
  const float stop_radius = f.stop_radius;
  const int handler = f.handler;
  keep_goal(f, false);
  const Vec2f goal = world.placement_pos_m;
  if (handler >= 0) {
    RobotIntent& it = commands_.intents[handler];
    const RobotView& r = world.own[handler];
    const Vec2f d = goal - ball;
    const bool placed = d.norm() < 0.08f;
    const Vec2f dir = d.norm() > 1e-3f ? Vec2f(d.normalized()) : Vec2f((ball - r.pos_m).normalized());
    const bool at_ball =
        ball_at_dribbler(r.pos_m, r.orientation_rad, ball, c.dribbler_front_m + c.ball_radius_m, 0.04f, 0.035f);
    it.action = Action::kDribble;
    it.target_m = goal;
    if (placed) {
      // Release and back off so the ball stays at the spot.
      const Vec2f back = ball + (r.pos_m - ball).normalized() * (stop_radius);
      it.action = Action::kMove;
      drive(ctx, handler, it, back, r.orientation_rad, 0.5f, false);
    } else if (at_ball) {
      it.command.dribbler_rpm = 10000.0f;
      drive(ctx, handler, it, goal - dir * (c.dribbler_front_m + c.ball_radius_m), angle_of(dir), 0.8f, false);
    } else {
      const Vec2f contact = ball - dir * (c.dribbler_front_m + c.ball_radius_m);
      const bool behind = (r.pos_m - ball).dot(-dir) > 0.1f;
      const Vec2f target = behind ? contact : Vec2f(ball - dir * 0.3f);
      it.command.dribbler_rpm = behind ? 10000.0f : 0.0f;
      drive(ctx, handler, it, target, angle_of(dir), behind ? 1.0f : vmax, !behind, !behind);
    }
  }
  for (int k = 0; k < f.n_own; ++k) {
    if (k == f.keeper || k == handler) continue;
    RobotIntent& it = commands_.intents[k];
    Vec2f target = keep_away_segment(f.formation[k], ball, goal, stop_radius, f.to_own_goal);
    target = legal_target(ctx, target, false);
    it.action = Action::kMove;
    it.target_m = target;
    drive(ctx, k, it, target, angle_of(ball - world.own[k].pos_m), vmax, true);
  }
}

// ---- their ball placement: everyone off the line from the ball to the spot ----
void TeamAi::clear_placement(const Tick& f) {
  const WorldView& world = f.ctx.w;
  const Ctx& ctx = f.ctx;
  const Vec2f ball = f.ball;
  keep_goal(f, false);
  for (int k = 0; k < f.n_own; ++k) {
    if (k == f.keeper) continue;
    RobotIntent& it = commands_.intents[k];
    Vec2f target = k == f.handler ? Vec2f(ball + f.to_own_goal * f.stop_radius) : f.formation[k];
    target = legal_target(ctx, target, false);
    target = keep_away_segment(target, ball, world.placement_pos_m, f.stop_radius, f.to_own_goal);
    it.action = Action::kMove;
    it.target_m = target;
    drive(ctx, k, it, target, angle_of(ball - world.own[k].pos_m), f.vmax, true);
  }
}

// ---- running play ----
void TeamAi::play(const Tick& f) {
  keep_goal(f, true);
  handle_ball(f, true, false);
  for (int k = 0; k < f.n_own; ++k) {
    if (k == f.keeper || k == f.handler) continue;
    formation_move(f, k, f.vmax, 0.0f, false);
  }
}

}  // namespace kickscope::firmware
