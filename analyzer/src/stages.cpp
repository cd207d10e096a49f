// The event stages of the match analysis and analyze(), which composes them: from kicks, touches and referee
// changes to goals, shots, passes, offside decisions, possession phases and attack starts (definitions:
// docs/analysis.md, KIKS 2024 TDP section 4); and the names and zones of events.h.
#include "kickscope/analyzer/stages.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>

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
    case ShotOutcome::kWide:
      return "wide";
  }
  return "?";
}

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

bool running_at(const RawEvents& raw, double t_s) {
  if (!raw.have_referee) return true;
  bool running = false;
  for (const auto& c : raw.commands) {
    if (c.t_s > t_s) break;
    running = is_running_command(c.command);
  }
  return running;
}

namespace {

/// First referee command after t_s that stops play.
std::optional<double> next_stoppage(const RawEvents& raw, double t_s) {
  for (const auto& c : raw.commands) {
    if (c.t_s > t_s && !is_running_command(c.command)) return c.t_s;
  }
  return std::nullopt;
}

std::optional<uint32_t> goalkeeper_at(const RawEvents& raw, TeamColor team, double t_s) {
  std::optional<uint32_t> id;
  for (const auto& g : raw.goalkeepers) {
    if (g.team != team) continue;
    if (g.t_s <= t_s || !id) id = g.id;
  }
  return id;
}

/// How long after a stoppage a ball out still counts as the kick's fate (six frames at 60 Hz).
constexpr double kOutAfterStoppageS = 0.1;
/// A touch that ended this close before a kick's onset lasted to it (the two are stamped with detection times; this
/// absorbs their rounding, far under one camera frame).
constexpr double kTouchAtOnsetS = 1e-3;

/// What first happened to the ball after a kick.
struct Fate {
  std::optional<Contact> contact;
  std::optional<double> stoppage_s;
  std::optional<BallOut> out;
};

Fate fate_of(const Kick& kick, const std::vector<Contact>& contacts, const RawEvents& raw, const EventConfig& ec) {
  Fate f;
  const double horizon = kick.t_s + ec.pass_max_s;
  double end = horizon;
  const std::optional<double> stoppage = next_stoppage(raw, kick.t_s);
  if (stoppage) end = std::min(end, *stoppage);
  // The ball out that stopped play may be seen after the stoppage: it is the first ball position beyond the line
  // plus the ball radius, up to a few frames after a game controller that stops play as the ball crosses.
  const double out_end = stoppage ? std::min(horizon, *stoppage + kOutAfterStoppageS) : horizon;
  for (const auto& o : raw.outs) {
    if (o.t_s > kick.t_s && o.t_s < out_end) {
      f.out = o;
      end = std::min(end, o.t_s);
      break;
    }
  }
  // An opponent whose touch of the ball lasted to the onset touched the kicked ball as it left (kicked into a
  // robot at the ball): the first contact after the kick, as the one a physics step later would be.
  for (const auto& c : contacts) {
    if (c.t_s > kick.t_s) break;
    if (!c.kick && c.team != kick.team && c.t_end_s >= kick.t_s - kTouchAtOnsetS) {
      f.contact = c;
      return f;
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
    if (auto st = next_stoppage(raw, kick.t_s); st && *st <= horizon) f.stoppage_s = st;
  }
  return f;
}

/// Where the kick's straight path would cross the goal line at `attack_dir` (its y, field frame), if it gets
/// there still faster than `min_arrival_mps` (a shot must beat the goalkeeper; a ball rolling slowly towards the
/// goal is a pass). Chips: where only the height was seen (tracker packets) it hides the ground path, so only the
/// direction is checked; a chip fitted to its camera views (chip_vz_mps > 0) has a measured horizontal speed,
/// which goes through the ground model as a flat kick's (its flight has no friction, its bounces lose speed:
/// the analysis has no hop model); kicks blocked at
/// once: their speed is a lower bound (one step between detections), and a kick whose lower bound still
/// arrives faster than `min_arrival_mps` is a shot (a pass kicked into a robot at 3 m/s is not).
std::optional<double> goal_line_crossing_y(const FieldGeometry& field, const Kick& kick, int attack_dir,
                                           double min_arrival_mps, const BallModel& model) {
  const double goal_x = attack_dir * field.half_length();
  if (kick.dir.x() * attack_dir <= 1e-6) return std::nullopt;
  const double s = (goal_x - kick.pos_m.x()) / kick.dir.x();
  if (s < 0) return std::nullopt;
  const double y = kick.pos_m.y() + s * kick.dir.y();
  if (kick.chipped && kick.chip_vz_mps <= 0.0) return y;
  return speed_after_m(kick.speed_mps, s, model) >= min_arrival_mps ? std::optional<double>(y) : std::nullopt;
}

/// The teammate a kick was aimed at: ahead along the path within the ball's reach, at most `lane_m` plus
/// `along * tan(aim_tol_rad)` beside it (a passer kicks once its heading is within its aim tolerance, so the
/// path's miss grows with the distance), where it stands at the kick or where it will be when the ball gets
/// there (its velocity at the kick over the ball's travel time, at most `lead_max_s`: receivers move to meet a
/// pass, and passers aim ahead of a running receiver); the one nearest to the path's direction.
std::optional<uint32_t> intended_receiver(const Kick& kick, double lane_m, double aim_tol_rad, double lead_max_s,
                                          const BallModel& model) {
  std::optional<uint32_t> best;
  double best_angle = std::numeric_limits<double>::infinity();
  const double reach = rolling_distance_m(kick.speed_mps, model);
  for (const auto& r : kick.robots) {
    if (r.team != kick.team || (kick.robot_id && r.id == *kick.robot_id)) continue;
    auto angle_at = [&](const Vec2& p) {
      const Vec2 d = p - kick.pos_m;
      const double along = d.dot(kick.dir);
      const double beside = std::abs(d.x() * kick.dir.y() - d.y() * kick.dir.x());
      if (along < 0.2 || along > reach + lane_m || beside > lane_m + along * std::tan(aim_tol_rad)) {
        return std::numeric_limits<double>::infinity();
      }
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

/// The kick that scored a goal of `team` at score time `t_score_s`, and the GOAL game event's kick location.
struct ScoringKick {
  std::optional<size_t> kick;
  std::optional<Vec2> event_kick_pos_m;
};

/// Whether a robot of the kick's team touched the ball after the kick and before `t_in_s` (its kicker only after
/// kick_refractory_s: the contact of its own kick before that): a ball that then went in left that touch, not the
/// kick, and the goal has no scoring kick (an opponent's touch in between, a keeper's or a defender's deflection,
/// leaves the kick the scoring one).
bool touched_by_its_team_before(const Kick& k, const RawEvents& raw, double t_in_s, const EventConfig& ec) {
  for (const auto& t : raw.touches) {
    if (t.team != k.team || t.t_start_s <= k.t_s || t.t_start_s >= t_in_s) continue;
    const bool kicker = k.robot_id && t.robot_id == *k.robot_id;
    if (!kicker || t.t_start_s - k.t_s >= ec.kick_refractory_s) return true;
  }
  return false;
}

ScoringKick scoring_kick(const RawEvents& raw, TeamColor team, double t_score_s, const EventConfig& ec) {
  const int dir = attack_dir(raw, team, t_score_s);
  // When the ball went in: the last crossing of the attacked goal line between the posts.
  double t_in = t_score_s;
  for (const auto& o : raw.outs) {
    if (o.side == dir && o.between_posts && o.t_s <= t_score_s && t_score_s - o.t_s <= ec.goal_match_window_s) {
      t_in = o.t_s;
    }
  }
  ScoringKick sk;
  for (const auto& ge : raw.game_events) {
    if ((ge.event.type == GameEventType::kGoal || ge.event.type == GameEventType::kPossibleGoal) &&
        std::abs(ge.t_s - t_score_s) <= ec.goal_match_window_s && ge.event.kick_location_m &&
        (ge.event.by_team == team || ge.event.by_team == TeamColor::kUnknown)) {
      sk.event_kick_pos_m = ge.event.kick_location_m;
    }
  }
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < raw.kicks.size(); ++i) {
    const Kick& k = raw.kicks[i];
    if (k.t_s > t_in + 1e-6 || t_in - k.t_s > ec.goal_match_window_s) continue;
    if (sk.event_kick_pos_m) {
      const double d = (k.pos_m - *sk.event_kick_pos_m).norm();
      if (d < best_d) sk.kick = i, best_d = d;
    } else if (k.team == team || k.team == TeamColor::kUnknown) {
      sk.kick = i;  // the latest one wins
    }
  }
  if (sk.kick && touched_by_its_team_before(raw.kicks[*sk.kick], raw, t_in, ec)) sk.kick.reset();
  return sk;
}

/// For each kick, whether an unrevoked goal credited to the kicking team was matched to it.
std::vector<bool> scoring_kicks(const std::vector<Goal>& goals, const std::vector<Kick>& kicks) {
  std::vector<bool> scored(kicks.size(), false);
  for (const Goal& g : goals) {
    if (!g.revoked && g.kick && kicks[*g.kick].team == g.team) scored[*g.kick] = true;
  }
  return scored;
}

/// The outcome of a shot on target (its path within the posts plus the margin) from its kick's fate: saved by
/// the defending goalkeeper (without goalkeeper data: a defender inside its defense area), blocked by another
/// defender, wide when the ball left over the attacked goal line outside the posts untouched, else missed.
ShotOutcome unscored_outcome(const Kick& k, const Fate& fate, const RawEvents& raw, const FieldGeometry& field) {
  if (!fate.contact || fate.contact->team != other(k.team)) {
    const bool out_beside = !fate.contact && fate.out && fate.out->side == k.attack_dir && !fate.out->between_posts;
    return out_beside ? ShotOutcome::kWide : ShotOutcome::kMissed;
  }
  const auto keeper = goalkeeper_at(raw, fate.contact->team, fate.contact->t_s);
  const bool in_own_area = field.inside_defense_area(fate.contact->pos_m, k.attack_dir, 0.1);
  return (keeper ? *keeper == fate.contact->id : in_own_area) ? ShotOutcome::kSaved : ShotOutcome::kBlocked;
}

/// Whether the first contact after the kick is by another robot of the kicking team (a reception).
bool teammate_received(const Kick& k, const Fate& fate) {
  return fate.contact && fate.contact->team == k.team && !(k.robot_id && fate.contact->id == *k.robot_id);
}

Shot shot_of(size_t i, const Kick& k, ShotOutcome outcome, const FieldGeometry& field) {
  Shot s;
  s.kick = i;
  s.team = k.team;
  s.robot_id = k.robot_id;
  s.t_s = k.t_s;
  s.pos_m = k.pos_m;
  s.speed_mps = k.speed_mps;
  s.outcome = outcome;
  s.zone = zone_of(field, k.pos_m, k.attack_dir);
  return s;
}

/// A kick that is no shot as a pass, when it reached a teammate or was aimed at one (other kicks, clearances
/// and kicks to nobody, are no passes).
std::optional<Pass> pass_of(size_t i, const Kick& k, const Fate& fate, const EventConfig& ec, const BallModel& model) {
  const bool completed = fate.contact && fate.contact->team == k.team && k.robot_id && fate.contact->id != *k.robot_id;
  const std::optional<uint32_t> target =
      intended_receiver(k, ec.pass_lane_m, ec.pass_aim_tol_rad, ec.pass_lead_max_s, model);
  if (!completed && !target) return std::nullopt;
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
  return p;
}

/// Offside (KIKS 2024 TDP 4.1) of a pass from `k` received by teammate `receiver_id`: at the kick, the receiver
/// in the opponent half, ahead of the ball and of the defending team's second-rearmost robot (goalkeeper
/// counted). None when the receiver or fewer than two defenders were tracked at the kick.
std::optional<OffsideDecision> offside_at(const Kick& k, uint32_t receiver_id) {
  std::vector<double> defenders;
  std::optional<Vec2> receiver;
  for (const auto& r : k.robots) {
    if (r.team == other(k.team)) defenders.push_back(FieldGeometry::to_attack_frame(r.pos_m, k.attack_dir).x());
    if (r.team == k.team && r.id == receiver_id) receiver = r.pos_m;
  }
  if (!receiver || defenders.size() < 2) return std::nullopt;
  std::sort(defenders.begin(), defenders.end(), std::greater<>());
  OffsideDecision od;
  od.line_x_m = defenders[1];
  od.receiver_pos_m = *receiver;
  od.receiver_x_m = FieldGeometry::to_attack_frame(*receiver, k.attack_dir).x();
  od.ball_x_m = FieldGeometry::to_attack_frame(k.pos_m, k.attack_dir).x();
  od.offside = od.receiver_x_m > 0.0 && od.receiver_x_m > od.ball_x_m && od.receiver_x_m > od.line_x_m;
  return od;
}

/// The possession state machine: contacts and referee commands in time order open and close phases, with
/// hysteresis (a brief deflection by the opponent does not take the ball) and restarts from the referee.
class PhaseBuilder {
 public:
  explicit PhaseBuilder(const std::vector<Contact>& contacts) : contacts_(contacts) {}

  /// Feeds the contacts before `t_s`.
  void take_contacts_until(double t_s) {
    for (; next_contact_ < contacts_.size() && contacts_[next_contact_].t_s < t_s; ++next_contact_) {
      const Contact& c = contacts_[next_contact_];
      if (current_ && current_->team == c.team) continue;
      if (current_ && !c.strong) continue;
      close(c.t_s, EndCause::kLost);
      if (pending_ && (pending_->team == c.team || pending_->team == TeamColor::kUnknown)) {
        open(c.team, c.t_s, pending_->pos_m, pending_->cause);
      } else {
        open(c.team, c.t_s, c.pos_m, StartCause::kWon);
      }
      pending_.reset();
    }
  }

  /// A referee command: every command ends the open phase; kick-offs and penalties (NORMAL_START after a
  /// PREPARE_*) and free kicks start one of their team at the ball, FORCE_START one of the next team in control.
  void on_command(const RefereeCommandEvent& cmd) {
    const Vec2 ball = cmd.ball_pos_m.value_or(Vec2::Zero());
    close(cmd.t_s, EndCause::kStoppage);
    pending_.reset();
    switch (cmd.command) {
      case Command::kPrepareKickoffYellow:
      case Command::kPrepareKickoffBlue:
      case Command::kPreparePenaltyYellow:
      case Command::kPreparePenaltyBlue:
        last_prepare_ = cmd.command;
        return;
      case Command::kNormalStart:
        if (last_prepare_ != Command::kHalt) {
          const bool penalty =
              last_prepare_ == Command::kPreparePenaltyYellow || last_prepare_ == Command::kPreparePenaltyBlue;
          open(command_team(last_prepare_), cmd.t_s, ball, penalty ? StartCause::kPenalty : StartCause::kKickOff);
        }
        last_prepare_ = Command::kHalt;
        return;
      case Command::kForceStart:
        pending_ = Restart{TeamColor::kUnknown, StartCause::kForceStart, ball};
        last_prepare_ = Command::kHalt;
        return;
      case Command::kDirectFreeYellow:
      case Command::kDirectFreeBlue:
      case Command::kIndirectFreeYellow:
      case Command::kIndirectFreeBlue:
        open(cmd.team, cmd.t_s, ball, StartCause::kFreeKick);
        last_prepare_ = Command::kHalt;
        return;
      default:
        return;
    }
  }

  /// Ends the open phase at t_s with the match and returns the phases.
  std::vector<Possession> finish(double t_s) {
    close(t_s, EndCause::kMatchEnd);
    return std::move(phases_);
  }

 private:
  /// A restart whose team (kUnknown: the first team in control) starts the next phase.
  struct Restart {
    TeamColor team;
    StartCause cause;
    Vec2 pos_m;
  };

  void close(double t_s, EndCause end) {
    if (!current_) return;
    current_->t_end_s = t_s;
    current_->end = end;
    phases_.push_back(*current_);
    current_.reset();
  }
  void open(TeamColor team, double t_s, const Vec2& pos, StartCause cause) {
    Possession p;
    p.team = team;
    p.t_start_s = t_s;
    p.start_pos_m = pos;
    p.cause = cause;
    current_ = p;
  }

  const std::vector<Contact>& contacts_;
  size_t next_contact_ = 0;
  std::vector<Possession> phases_;
  std::optional<Possession> current_;
  std::optional<Restart> pending_;
  Command last_prepare_ = Command::kHalt;  ///< kHalt: no kick-off or penalty prepared
};

}  // namespace

std::vector<Kick> orient_kicks(const RawEvents& raw) {
  std::vector<Kick> kicks = raw.kicks;
  for (auto& k : kicks) {
    if (k.team != TeamColor::kUnknown) k.attack_dir = attack_dir(raw, k.team, k.t_s);
  }
  return kicks;
}

std::vector<Contact> collect_contacts(const RawEvents& raw, const EventConfig& config) {
  std::vector<Contact> contacts;
  for (const auto& t : raw.touches) {
    if (!running_at(raw, t.t_start_s)) continue;
    contacts.push_back(Contact{t.t_start_s, t.t_end_s, t.team, t.robot_id, t.pos_m,
                               t.controlled || t.t_end_s - t.t_start_s >= config.possession_gain_s, std::nullopt});
  }
  for (size_t i = 0; i < raw.kicks.size(); ++i) {
    const Kick& k = raw.kicks[i];
    if (k.team == TeamColor::kUnknown || !k.robot_id || !running_at(raw, k.t_s)) continue;
    contacts.push_back(Contact{k.t_s, k.t_s, k.team, *k.robot_id, k.pos_m, true, i});
  }
  std::sort(contacts.begin(), contacts.end(), [](const Contact& a, const Contact& b) { return a.t_s < b.t_s; });
  return contacts;
}

std::vector<Goal> match_goals(const RawEvents& raw, const EventConfig& config) {
  std::vector<Goal> goals;
  for (const auto& sc : raw.scores) {
    if (sc.delta < 0) {
      for (auto it = goals.rbegin(); it != goals.rend(); ++it) {
        if (it->team == sc.team && !it->revoked) {
          it->revoked = true;
          break;
        }
      }
      continue;
    }
    const ScoringKick sk = scoring_kick(raw, sc.team, sc.t_s, config);
    Goal g;
    g.t_s = sc.t_s;
    g.team = sc.team;
    g.kick = sk.kick;
    g.kick_pos_m = sk.event_kick_pos_m ? sk.event_kick_pos_m
                   : sk.kick           ? std::optional<Vec2>(raw.kicks[*sk.kick].pos_m)
                                       : std::nullopt;
    goals.push_back(g);
  }
  return goals;
}

KickClassification classify_kicks(const std::vector<Kick>& kicks, const std::vector<Contact>& contacts,
                                  const std::vector<Goal>& goals, const RawEvents& raw, const FieldGeometry& field,
                                  const EventConfig& config) {
  const BallModel ball_model;
  const std::vector<bool> scored = scoring_kicks(goals, kicks);
  KickClassification out;
  for (size_t i = 0; i < kicks.size(); ++i) {
    const Kick& k = kicks[i];
    if (k.team == TeamColor::kUnknown || !running_at(raw, k.t_s)) continue;
    const Fate fate = fate_of(k, contacts, raw, config);
    // Shots: scored; or the path crosses the goal line within the posts plus shot_goal_margin_m (at the goal); or
    // beyond that up to shot_wide_margin_m past a post and no teammate received it first (wide).
    const std::optional<double> y =
        goal_line_crossing_y(field, k, k.attack_dir, config.shot_min_arrival_mps, ball_model);
    const double off_post_m = y ? std::abs(*y) - 0.5 * field.goal_width_m : 0.0;
    const bool at_goal = y && off_post_m <= config.shot_goal_margin_m;
    const bool wide = y && !at_goal && off_post_m <= config.shot_wide_margin_m && !teammate_received(k, fate);
    if (scored[i] || at_goal || wide) {
      const ShotOutcome outcome = scored[i] ? ShotOutcome::kGoal
                                  : wide    ? ShotOutcome::kWide
                                            : unscored_outcome(k, fate, raw, field);
      out.shots.push_back(shot_of(i, k, outcome, field));
    } else if (std::optional<Pass> p = pass_of(i, k, fate, config, ball_model)) {
      out.passes.push_back(*p);
    }
  }
  return out;
}

std::vector<Pass> decide_offside(const std::vector<Pass>& passes, const std::vector<Kick>& kicks) {
  std::vector<Pass> decided = passes;
  for (Pass& p : decided) {
    if (p.outcome == PassOutcome::kCompleted && p.receiver_id) p.offside = offside_at(kicks[p.kick], *p.receiver_id);
  }
  return decided;
}

std::vector<Possession> detect_possessions(const std::vector<Contact>& contacts, const std::vector<Shot>& shots,
                                           const RawEvents& raw) {
  PhaseBuilder builder(contacts);
  for (const auto& cmd : raw.commands) {
    builder.take_contacts_until(cmd.t_s);
    builder.on_command(cmd);
  }
  builder.take_contacts_until(std::numeric_limits<double>::infinity());
  std::vector<Possession> phases = builder.finish(raw.t_last_s);
  for (Possession& p : phases) {
    const int dir = attack_dir(raw, p.team, p.t_start_s);
    for (const auto& v : raw.visits) {
      if (v.side == dir && v.t_enter_s <= p.t_end_s && v.t_exit_s >= p.t_start_s) p.reached_attacking_third = true;
    }
    for (const auto& s : shots) {
      if (s.team == p.team && s.t_s >= p.t_start_s && s.t_s <= p.t_end_s) p.ended_in_shot = true;
    }
  }
  return phases;
}

std::vector<AttackStart> find_attack_starts(const std::vector<Possession>& possessions, const RawEvents& raw,
                                            const FieldGeometry& field) {
  std::vector<AttackStart> starts;
  for (size_t i = 0; i < possessions.size(); ++i) {
    const Possession& p = possessions[i];
    if (!p.reached_attacking_third && !p.ended_in_shot) continue;
    const int dir = attack_dir(raw, p.team, p.t_start_s);
    starts.push_back(AttackStart{i, p.team, p.t_start_s, p.start_pos_m, p.cause, zone_of(field, p.start_pos_m, dir)});
  }
  return starts;
}

MatchEvents analyze(const RawEvents& raw, const AnalysisConfig& config, const FieldGeometry& field) {
  const EventConfig& ec = config.events;
  MatchEvents ev;
  ev.kicks = orient_kicks(raw);
  const std::vector<Contact> contacts = collect_contacts(raw, ec);
  ev.goals = match_goals(raw, ec);
  KickClassification kick_classes = classify_kicks(ev.kicks, contacts, ev.goals, raw, field, ec);
  ev.shots = std::move(kick_classes.shots);
  ev.passes = decide_offside(kick_classes.passes, ev.kicks);
  ev.possessions = detect_possessions(contacts, ev.shots, raw);
  ev.attack_starts = find_attack_starts(ev.possessions, raw, field);
  return ev;
}

}  // namespace kickscope::analysis
