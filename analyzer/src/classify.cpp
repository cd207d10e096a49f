// The classification stage: from kicks, touches and referee commands to possession phases, passes, shots,
// goals, attack starts and offside decisions (definitions: docs/analysis.md, KIKS 2024 TDP section 4).
#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline.h"

namespace kickscope::analysis {

Zone zone_of(const FieldGeometry& field, const Vec2& pos_m, int attack_dir) {
  return Zone{field.third(pos_m, attack_dir), field.lane(pos_m, attack_dir), field.in_near_band(pos_m, attack_dir)};
}

std::string zone_name(const Zone& zone) {
  std::string s(to_string(zone.third));
  if (zone.near) s += "-Near";
  s += "-";
  s += to_string(zone.lane);
  return s;
}

std::string_view to_string(StartCause cause) {
  switch (cause) {
    case StartCause::kWon:
      return "won";
    case StartCause::kKickOff:
      return "kick_off";
    case StartCause::kFreeKick:
      return "free_kick";
    case StartCause::kPenalty:
      return "penalty";
    case StartCause::kForceStart:
      return "force_start";
  }
  return "?";
}

std::string_view to_string(EndCause cause) {
  switch (cause) {
    case EndCause::kLost:
      return "lost";
    case EndCause::kStoppage:
      return "stoppage";
    case EndCause::kMatchEnd:
      return "match_end";
  }
  return "?";
}

std::string_view to_string(PassOutcome outcome) {
  switch (outcome) {
    case PassOutcome::kCompleted:
      return "completed";
    case PassOutcome::kIntercepted:
      return "intercepted";
    case PassOutcome::kUnreceived:
      return "unreceived";
    case PassOutcome::kRetouched:
      return "retouched";
  }
  return "?";
}

std::string_view to_string(ShotOutcome outcome) {
  switch (outcome) {
    case ShotOutcome::kGoal:
      return "goal";
    case ShotOutcome::kSaved:
      return "saved";
    case ShotOutcome::kBlocked:
      return "blocked";
    case ShotOutcome::kMissed:
      return "missed";
  }
  return "?";
}

namespace detail {

bool is_running_command(Command command) {
  switch (command) {
    case Command::kNormalStart:
    case Command::kForceStart:
    case Command::kDirectFreeYellow:
    case Command::kDirectFreeBlue:
    case Command::kIndirectFreeYellow:
    case Command::kIndirectFreeBlue:
      return true;
    default:
      return false;
  }
}

int attack_dir(const RawEvents& raw, TeamColor team, double t_s) {
  bool blue_pos = raw.inferred_blue_on_positive_half;
  if (!raw.sides.empty()) {
    blue_pos = raw.sides.front().blue_on_positive_half;
    for (const auto& s : raw.sides) {
      if (s.t_s <= t_s) blue_pos = s.blue_on_positive_half;
    }
  }
  const bool defends_pos = team == TeamColor::kBlue ? blue_pos : !blue_pos;
  return defends_pos ? -1 : 1;
}

namespace {

/// A robot's contact with the ball, from a touch or a kick, in time order.
struct Contact {
  double t_s = 0.0;
  double t_end_s = 0.0;
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  Vec2 pos_m = Vec2::Zero();
  bool strong = false;  ///< a kick or a controlled touch: enough to take possession at once
  std::optional<size_t> kick;
};

/// Running-play intervals from the referee commands (everything is running without a referee).
struct PlayClock {
  const RawEvents& raw;
  bool running_at(double t_s) const {
    if (!raw.have_referee) return true;
    bool running = false;
    for (const auto& c : raw.commands) {
      if (c.t_s > t_s) break;
      running = is_running_command(c.command);
    }
    return running;
  }
  /// First command after t_s that stops play.
  std::optional<double> next_stoppage(double t_s) const {
    for (const auto& c : raw.commands) {
      if (c.t_s > t_s && !is_running_command(c.command)) return c.t_s;
    }
    return std::nullopt;
  }
};

std::optional<uint32_t> goalkeeper_at(const RawEvents& raw, TeamColor team, double t_s) {
  std::optional<uint32_t> id;
  for (const auto& g : raw.goalkeepers) {
    if (g.team != team) continue;
    if (g.t_s <= t_s || !id) id = g.id;
  }
  return id;
}

/// What first happened to the ball after a kick.
struct Fate {
  std::optional<Contact> contact;
  std::optional<double> stoppage_s;
  std::optional<BallOut> out;
};

Fate fate_of(const Kick& kick, const std::vector<Contact>& contacts, const RawEvents& raw, const PlayClock& clock,
             const EventConfig& ec) {
  Fate f;
  const double horizon = kick.t_s + ec.pass_max_s;
  double end = horizon;
  if (auto st = clock.next_stoppage(kick.t_s)) end = std::min(end, *st);
  for (const auto& o : raw.outs) {
    if (o.t_s > kick.t_s && o.t_s < end) {
      f.out = o;
      end = o.t_s;
      break;
    }
  }
  for (const auto& c : contacts) {
    if (c.t_s <= kick.t_s || c.t_s > end) continue;
    const bool same_robot = c.team == kick.team && kick.robot_id && c.id == *kick.robot_id;
    if (same_robot && c.t_s - kick.t_s < ec.kick_refractory_s) continue;
    f.contact = c;
    f.out.reset();
    return f;
  }
  if (!f.out) {
    if (auto st = clock.next_stoppage(kick.t_s); st && *st <= horizon) f.stoppage_s = st;
  }
  return f;
}

/// Distance the ball rolls from `v0_mps` until it stops, with the two-phase straight model; and the speed it
/// has left after `s_m` (0 when it stops before).
double reach_m(double v0_mps, const BallModel& model) {
  const double v_switch = model.k_switch * v0_mps;
  return (v0_mps * v0_mps - v_switch * v_switch) / (2.0 * std::abs(model.acc_slide_mps2)) +
         v_switch * v_switch / (2.0 * std::abs(model.acc_roll_mps2));
}

double speed_after_m(double v0_mps, double s_m, const BallModel& model) {
  const double v_switch = model.k_switch * v0_mps;
  const double slide_m = (v0_mps * v0_mps - v_switch * v_switch) / (2.0 * std::abs(model.acc_slide_mps2));
  if (s_m <= slide_m) return std::sqrt(std::max(0.0, v0_mps * v0_mps - 2.0 * std::abs(model.acc_slide_mps2) * s_m));
  return std::sqrt(std::max(0.0, v_switch * v_switch - 2.0 * std::abs(model.acc_roll_mps2) * (s_m - slide_m)));
}

/// Would the ball cross the goal line at `attack_dir` within the posts plus `margin_m`, still faster than
/// `min_arrival_mps` (a shot must beat the goalkeeper; a ball rolling slowly towards the goal is a pass)?
/// Chips: the height hides the ground path, so only the direction is checked; kicks blocked at once: the
/// direction, and a lower bound of the speed of at least `min_arrival_mps`.
bool heads_into_goal(const FieldGeometry& field, const Kick& kick, int attack_dir, double margin_m,
                     double min_arrival_mps, const BallModel& model) {
  const double goal_x = attack_dir * field.half_length();
  if (kick.dir.x() * attack_dir <= 1e-6) return false;
  const double s = (goal_x - kick.pos_m.x()) / kick.dir.x();
  if (s < 0) return false;
  const double y = kick.pos_m.y() + s * kick.dir.y();
  if (std::abs(y) > 0.5 * field.goal_width_m + margin_m) return false;
  if (kick.chipped) return true;
  // Blocked at once: the measured speed is a lower bound; fast enough to arrive is enough.
  if (kick.blocked) return kick.speed_mps >= min_arrival_mps;
  return speed_after_m(kick.speed_mps, s, model) >= min_arrival_mps;
}

/// The teammate a kick was aimed at: ahead along the path within the ball's reach, at most `lane_m` beside
/// it, where it stands at the kick or where it will be when the ball gets there (its velocity at the kick
/// over the ball's travel time, at most `lead_max_s`: receivers move to meet a pass, and passers aim ahead of
/// a running receiver); the one nearest to the path's direction.
std::optional<uint32_t> intended_receiver(const Kick& kick, double lane_m, double lead_max_s, const BallModel& model) {
  std::optional<uint32_t> best;
  double best_angle = std::numeric_limits<double>::infinity();
  const double reach = reach_m(kick.speed_mps, model);
  for (const auto& r : kick.robots) {
    if (r.team != kick.team || (kick.robot_id && r.id == *kick.robot_id)) continue;
    auto angle_at = [&](const Vec2& p) {
      const Vec2 d = p - kick.pos_m;
      const double along = d.dot(kick.dir);
      const double beside = std::abs(d.x() * kick.dir.y() - d.y() * kick.dir.x());
      if (along < 0.2 || along > reach + lane_m || beside > lane_m) return std::numeric_limits<double>::infinity();
      return std::atan2(beside, along);
    };
    // Along its track over the ball's travel time to it, at most lead_max_s.
    const double along0 = std::clamp((r.pos_m - kick.pos_m).dot(kick.dir), 0.0, reach);
    const double v_mean = 0.5 * (kick.speed_mps + speed_after_m(kick.speed_mps, along0, model));
    const double tau_max = std::min(lead_max_s, along0 / std::max(v_mean, 0.1));
    double angle = angle_at(r.pos_m);
    Vec2 p = r.pos_m;
    for (double tau = 0.05; tau <= tau_max + 1e-9; tau += 0.05) {
      const double a_tau = angle_at(r.pos_m + tau * r.vel_mps);
      if (a_tau < angle) angle = a_tau, p = r.pos_m + tau * r.vel_mps;
    }
    if (angle < best_angle) best_angle = angle, best = r.id;
  }
  return best;
}

}  // namespace

void classify(const AnalysisConfig& config, const FieldGeometry& field, RawEvents& raw, MatchResult& out) {
  const EventConfig& ec = config.events;
  const PlayClock clock{raw};
  const BallModel ball_model;

  // Stage 1: kicks get their team's attack direction; kicks in play only are classified.
  for (auto& k : raw.kicks) {
    if (k.team != TeamColor::kUnknown) k.attack_dir = attack_dir(raw, k.team, k.t_s);
  }
  out.kicks = raw.kicks;
  out.touches = raw.touches;
  out.commands = raw.commands;
  out.game_events = raw.game_events;

  // Stage 2: contacts (touches and kicks) in play, in time order.
  std::vector<Contact> contacts;
  for (const auto& t : raw.touches) {
    if (!clock.running_at(t.t_start_s)) continue;
    contacts.push_back(Contact{t.t_start_s, t.t_end_s, t.team, t.robot_id, t.pos_m,
                               t.controlled || t.t_end_s - t.t_start_s >= ec.possession_gain_s, std::nullopt});
  }
  for (size_t i = 0; i < raw.kicks.size(); ++i) {
    const Kick& k = raw.kicks[i];
    if (k.team == TeamColor::kUnknown || !k.robot_id || !clock.running_at(k.t_s)) continue;
    contacts.push_back(Contact{k.t_s, k.t_s, k.team, *k.robot_id, k.pos_m, true, i});
  }
  std::sort(contacts.begin(), contacts.end(), [](const Contact& a, const Contact& b) { return a.t_s < b.t_s; });

  // Stage 3: goals from the score, matched to the kick that scored.
  std::vector<std::optional<size_t>> goal_of_kick(raw.kicks.size());
  for (const auto& sc : raw.scores) {
    if (sc.delta < 0) {
      for (auto it = out.goals.rbegin(); it != out.goals.rend(); ++it) {
        if (it->team == sc.team && !it->revoked) {
          it->revoked = true;
          break;
        }
      }
      continue;
    }
    Goal g;
    g.t_s = sc.t_s;
    g.team = sc.team;
    const int dir = attack_dir(raw, sc.team, sc.t_s);
    // When the ball went in: the last crossing of the attacked goal line between the posts.
    double t_in = sc.t_s;
    for (const auto& o : raw.outs) {
      if (o.side == dir && o.between_posts && o.t_s <= sc.t_s && sc.t_s - o.t_s <= ec.goal_match_window_s) t_in = o.t_s;
    }
    std::optional<Vec2> event_kick_pos;
    for (const auto& ge : raw.game_events) {
      if ((ge.event.type == GameEventType::kGoal || ge.event.type == GameEventType::kPossibleGoal) &&
          std::abs(ge.t_s - sc.t_s) <= ec.goal_match_window_s && ge.event.kick_location_m &&
          (ge.event.by_team == sc.team || ge.event.by_team == TeamColor::kUnknown)) {
        event_kick_pos = ge.event.kick_location_m;
      }
    }
    std::optional<size_t> best;
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < raw.kicks.size(); ++i) {
      const Kick& k = raw.kicks[i];
      if (k.t_s > t_in + 1e-6 || t_in - k.t_s > ec.goal_match_window_s) continue;
      if (event_kick_pos) {
        const double d = (k.pos_m - *event_kick_pos).norm();
        if (d < best_d) best = i, best_d = d;
      } else if (k.team == sc.team || k.team == TeamColor::kUnknown) {
        best = i;  // the latest one wins
      }
    }
    g.kick = best;
    g.kick_pos_m = event_kick_pos ? event_kick_pos : best ? std::optional<Vec2>(raw.kicks[*best].pos_m) : std::nullopt;
    out.goals.push_back(g);
  }
  for (size_t gi = 0; gi < out.goals.size(); ++gi) {
    const Goal& g = out.goals[gi];
    if (!g.revoked && g.kick && raw.kicks[*g.kick].team == g.team) goal_of_kick[*g.kick] = gi;
  }

  // Stage 4: shots and passes.
  for (size_t i = 0; i < raw.kicks.size(); ++i) {
    const Kick& k = raw.kicks[i];
    if (k.team == TeamColor::kUnknown || !clock.running_at(k.t_s)) continue;
    const Fate fate = fate_of(k, contacts, raw, clock, ec);
    const bool on_target =
        heads_into_goal(field, k, k.attack_dir, ec.shot_goal_margin_m, ec.shot_min_arrival_mps, ball_model);
    if (goal_of_kick[i] || on_target) {
      Shot s;
      s.kick = i;
      s.team = k.team;
      s.robot_id = k.robot_id;
      s.t_s = k.t_s;
      s.pos_m = k.pos_m;
      s.speed_mps = k.speed_mps;
      s.zone = zone_of(field, k.pos_m, k.attack_dir);
      if (goal_of_kick[i]) {
        s.outcome = ShotOutcome::kGoal;
      } else if (fate.contact && fate.contact->team == other(k.team)) {
        const auto keeper = goalkeeper_at(raw, fate.contact->team, fate.contact->t_s);
        const bool in_own_area = field.inside_defense_area(fate.contact->pos_m, k.attack_dir, 0.1);
        s.outcome = (keeper ? *keeper == fate.contact->id : in_own_area) ? ShotOutcome::kSaved : ShotOutcome::kBlocked;
      } else {
        s.outcome = ShotOutcome::kMissed;
      }
      out.shots.push_back(s);
      continue;
    }
    // A pass reaches a teammate or is aimed at one; other kicks (clearances, kicks to nobody) are no passes.
    const bool completed =
        fate.contact && fate.contact->team == k.team && k.robot_id && fate.contact->id != *k.robot_id;
    const std::optional<uint32_t> target = intended_receiver(k, ec.pass_lane_m, ec.pass_lead_max_s, ball_model);
    if (!completed && !target) continue;
    Pass p;
    p.intended_receiver_id = target;
    p.kick = i;
    p.team = k.team;
    p.kicker_id = k.robot_id.value_or(0);
    if (fate.contact) {
      p.outcome = fate.contact->team != k.team ? PassOutcome::kIntercepted
                  : completed                  ? PassOutcome::kCompleted
                                               : PassOutcome::kRetouched;
      p.receiver_team = fate.contact->team;
      p.receiver_id = fate.contact->id;
      p.t_receive_s = fate.contact->t_s;
      p.receive_pos_m = fate.contact->pos_m;
    }
    if (p.outcome == PassOutcome::kCompleted) {
      // Offside (KIKS 2024 TDP 4.1): at the kick, the receiver in the opponent half, ahead of the ball and of
      // the defending team's second-rearmost robot (goalkeeper counted), receiving the pass directly.
      std::vector<double> defenders;
      std::optional<Vec2> receiver;
      for (const auto& r : k.robots) {
        if (r.team == other(k.team)) defenders.push_back(FieldGeometry::to_attack_frame(r.pos_m, k.attack_dir).x());
        if (r.team == k.team && r.id == *p.receiver_id) receiver = r.pos_m;
      }
      if (receiver && defenders.size() >= 2) {
        std::sort(defenders.begin(), defenders.end(), std::greater<>());
        OffsideDecision od;
        od.line_x_m = defenders[1];
        od.receiver_pos_m = *receiver;
        od.receiver_x_m = FieldGeometry::to_attack_frame(*receiver, k.attack_dir).x();
        od.ball_x_m = FieldGeometry::to_attack_frame(k.pos_m, k.attack_dir).x();
        od.offside = od.receiver_x_m > 0.0 && od.receiver_x_m > od.ball_x_m && od.receiver_x_m > od.line_x_m;
        p.offside = od;
      }
    }
    out.passes.push_back(p);
  }

  // Stage 5: possession phases with hysteresis, restarts from the referee.
  struct Pending {
    TeamColor team;
    StartCause cause;
    Vec2 pos_m;
    double t_s;
  };
  std::optional<Pending> pending;  // a restart whose team (or first toucher) starts the next phase
  std::optional<Possession> current;
  Command last_prepare = Command::kHalt;  // kHalt: no kick-off or penalty prepared
  auto close = [&](double t_s, EndCause end) {
    if (!current) return;
    current->t_end_s = t_s;
    current->end = end;
    out.possessions.push_back(*current);
    current.reset();
  };
  auto open = [&](TeamColor team, double t_s, const Vec2& pos, StartCause cause) {
    Possession p;
    p.team = team;
    p.t_start_s = t_s;
    p.start_pos_m = pos;
    p.cause = cause;
    current = p;
  };
  size_t ci = 0;
  auto take_contacts_until = [&](double t_s) {
    for (; ci < contacts.size() && contacts[ci].t_s < t_s; ++ci) {
      const Contact& c = contacts[ci];
      if (current && current->team == c.team) continue;
      if (current && !c.strong) continue;  // a brief deflection by the opponent does not take the ball
      close(c.t_s, EndCause::kLost);
      if (pending && (pending->team == c.team || pending->team == TeamColor::kUnknown)) {
        open(c.team, c.t_s, pending->pos_m, pending->cause);
      } else {
        open(c.team, c.t_s, c.pos_m, StartCause::kWon);
      }
      pending.reset();
    }
  };
  for (const auto& cmd : raw.commands) {
    take_contacts_until(cmd.t_s);
    const Vec2 ball = cmd.ball_pos_m.value_or(Vec2::Zero());
    switch (cmd.command) {
      case Command::kPrepareKickoffYellow:
      case Command::kPrepareKickoffBlue:
      case Command::kPreparePenaltyYellow:
      case Command::kPreparePenaltyBlue:
        last_prepare = cmd.command;
        close(cmd.t_s, EndCause::kStoppage);
        pending.reset();
        break;
      case Command::kNormalStart:
        close(cmd.t_s, EndCause::kStoppage);
        pending.reset();
        if (last_prepare != Command::kHalt) {
          const TeamColor team = command_team(last_prepare);
          const bool penalty =
              last_prepare == Command::kPreparePenaltyYellow || last_prepare == Command::kPreparePenaltyBlue;
          open(team, cmd.t_s, ball, penalty ? StartCause::kPenalty : StartCause::kKickOff);
        }
        last_prepare = Command::kHalt;
        break;
      case Command::kForceStart:
        close(cmd.t_s, EndCause::kStoppage);
        pending = Pending{TeamColor::kUnknown, StartCause::kForceStart, ball, cmd.t_s};
        last_prepare = Command::kHalt;
        break;
      case Command::kDirectFreeYellow:
      case Command::kDirectFreeBlue:
      case Command::kIndirectFreeYellow:
      case Command::kIndirectFreeBlue:
        close(cmd.t_s, EndCause::kStoppage);
        pending.reset();
        open(cmd.team, cmd.t_s, ball, StartCause::kFreeKick);
        last_prepare = Command::kHalt;
        break;
      default:
        close(cmd.t_s, EndCause::kStoppage);
        pending.reset();
        break;
    }
  }
  take_contacts_until(std::numeric_limits<double>::infinity());
  close(out.info.t_last_s, EndCause::kMatchEnd);

  // Stage 6: attacking possession phases and where they started.
  for (size_t i = 0; i < out.possessions.size(); ++i) {
    Possession& p = out.possessions[i];
    const int dir = attack_dir(raw, p.team, p.t_start_s);
    for (const auto& v : raw.visits) {
      if (v.side == dir && v.t_enter_s <= p.t_end_s && v.t_exit_s >= p.t_start_s) p.reached_attacking_third = true;
    }
    for (const auto& s : out.shots) {
      if (s.team == p.team && s.t_s >= p.t_start_s && s.t_s <= p.t_end_s) p.ended_in_shot = true;
    }
    if (!p.reached_attacking_third && !p.ended_in_shot) continue;
    out.attack_starts.push_back(
        AttackStart{i, p.team, p.t_start_s, p.start_pos_m, p.cause, zone_of(field, p.start_pos_m, dir)});
  }
}

}  // namespace detail
}  // namespace kickscope::analysis
