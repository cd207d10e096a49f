// Referee-level match statistics (see referee_stats.h for the definitions).
#include "kickscope/analyzer/referee_stats.h"

#include <algorithm>

namespace kickscope::analysis {

std::string_view to_string(EventCategory c) {
  switch (c) {
    case EventCategory::kBallOut:
      return "ball out of field";
    case EventCategory::kStoppingFoul:
      return "stopping foul";
    case EventCategory::kNonStoppingFoul:
      return "non-stopping foul";
    case EventCategory::kFoulBallOutOfPlay:
      return "foul while ball out of play";
    case EventCategory::kGoal:
      return "goal";
    case EventCategory::kOther:
      return "other";
  }
  return "?";
}

EventCategory category_of(GameEventType t) {
  using T = GameEventType;
  switch (t) {
    case T::kBallLeftFieldTouchLine:
    case T::kBallLeftFieldGoalLine:
    case T::kAimlessKick:
      return EventCategory::kBallOut;
    case T::kAttackerTooCloseToDefenseArea:
    case T::kDefenderInDefenseArea:
    case T::kBoundaryCrossing:
    case T::kKeeperHeldBall:
    case T::kBotDribbledBallTooFar:
    case T::kBotPushedBot:
    case T::kBotHeldBallDeliberately:
    case T::kBotTippedOver:
    case T::kBotDroppedParts:
    case T::kKickTimeout:  // deprecated, was stopping
    case T::kDefenderInDefenseAreaPartially:
    case T::kAttackerTouchedOpponentInDefenseArea:
      return EventCategory::kStoppingFoul;
    case T::kAttackerTouchedBallInDefenseArea:
    case T::kBotKickedBallTooFast:
    case T::kBotCrashUnique:
    case T::kBotCrashDrawn:
    case T::kBotCrashUniqueSkipped:
    case T::kBotPushedBotSkipped:
    case T::kAttackerTouchedOpponentInDefenseAreaSkipped:
      return EventCategory::kNonStoppingFoul;
    case T::kDefenderTooCloseToKickPoint:
    case T::kBotTooFastInStop:
    case T::kBotInterferedPlacement:
    case T::kExcessiveBotSubstitution:
      return EventCategory::kFoulBallOutOfPlay;
    case T::kPossibleGoal:
    case T::kGoal:
    case T::kInvalidGoal:
    case T::kIndirectGoal:
    case T::kChippedGoal:
      return EventCategory::kGoal;
    default:
      return EventCategory::kOther;
  }
}

std::string_view to_string(CommandGroup g) {
  switch (g) {
    case CommandGroup::kRunning:
      return "running";
    case CommandGroup::kStop:
      return "stop";
    case CommandGroup::kHalt:
      return "halt";
    case CommandGroup::kHaltSubstitution:
      return "halt (robot substitution)";
    case CommandGroup::kBallPlacement:
      return "ball placement";
    case CommandGroup::kFreeKick:
      return "free kick (and play after)";
    case CommandGroup::kKickoff:
      return "kick-off";
    case CommandGroup::kPenalty:
      return "penalty";
    case CommandGroup::kTimeout:
      return "timeout";
    case CommandGroup::kCount:
      break;
  }
  return "?";
}

bool is_playing_stage(Stage s) {
  return s == Stage::kNormalFirstHalf || s == Stage::kNormalSecondHalf || s == Stage::kExtraFirstHalf ||
         s == Stage::kExtraSecondHalf || s == Stage::kPenaltyShootout;
}

CommandGroup command_group(Command c, bool robot_substitution) {
  switch (c) {
    case Command::kNormalStart:
    case Command::kForceStart:
      return CommandGroup::kRunning;
    case Command::kStop:
      return CommandGroup::kStop;
    case Command::kHalt:
      return robot_substitution ? CommandGroup::kHaltSubstitution : CommandGroup::kHalt;
    case Command::kBallPlacementYellow:
    case Command::kBallPlacementBlue:
      return CommandGroup::kBallPlacement;
    case Command::kDirectFreeYellow:
    case Command::kDirectFreeBlue:
    case Command::kIndirectFreeYellow:
    case Command::kIndirectFreeBlue:
      return CommandGroup::kFreeKick;
    case Command::kPrepareKickoffYellow:
    case Command::kPrepareKickoffBlue:
      return CommandGroup::kKickoff;
    case Command::kPreparePenaltyYellow:
    case Command::kPreparePenaltyBlue:
      return CommandGroup::kPenalty;
    case Command::kTimeoutYellow:
    case Command::kTimeoutBlue:
      return CommandGroup::kTimeout;
    default:
      return CommandGroup::kStop;  // unknown values: a stoppage
  }
}

namespace {

bool is_goal_command(Command c) {
  return c == Command::kGoalYellow || c == Command::kGoalBlue;
}

TeamRefereeStats& team_of(RefereeStats& s, TeamColor c) {
  return c == TeamColor::kBlue ? s.blue : s.yellow;
}

}  // namespace

void RefereeStatsBuilder::close_phase(double end_t_s) {
  if (!have_phase_) return;
  GamePhase& p = s_.phases.back();
  p.duration_s = std::max(0.0, end_t_s - p.start_t_s);
}

void RefereeStatsBuilder::on_new_command(const RefereeMessage& m, double start_t_s, bool new_command) {
  close_phase(start_t_s);
  if (m.command == Command::kNormalStart || m.command == Command::kForceStart) substitution_since_running_ = false;
  GamePhase p;
  p.stage = m.stage;
  p.command = m.command;
  p.for_team = command_team(m.command);
  p.start_t_s = start_t_s;
  s_.phases.push_back(std::move(p));
  have_phase_ = true;
  if (!new_command) return;  // a stage change only
  const TeamColor team = command_team(m.command);
  switch (m.command) {
    case Command::kTimeoutYellow:
    case Command::kTimeoutBlue:
      ++team_of(s_, team).timeouts_taken;
      break;
    case Command::kBallPlacementYellow:
    case Command::kBallPlacementBlue:
      ++team_of(s_, team).ball_placements;
      break;
    case Command::kPreparePenaltyYellow:
    case Command::kPreparePenaltyBlue:
      ++team_of(s_, team).penalty_shots;
      pending_penalty_ = team;
      break;
    case Command::kNormalStart:
    case Command::kForceStart:
    case Command::kStop:
    case Command::kHalt:
      break;
    default:
      // Any other set piece ends a pending penalty without a goal.
      pending_penalty_ = TeamColor::kUnknown;
      break;
  }
}

void RefereeStatsBuilder::on_event(const GameEvent& e) {
  if (!seen_events_.insert(game_event_key(e)).second) return;
  if (have_phase_) s_.phases.back().events.push_back(e);
  const EventCategory cat = category_of(e.type);
  if (e.by_team == TeamColor::kYellow || e.by_team == TeamColor::kBlue) {
    TeamRefereeStats& t = team_of(s_, e.by_team);
    ++t.events_by_category[static_cast<size_t>(cat)];
    if (is_foul(cat)) {
      ++t.fouls;
      ++t.fouls_by_type[e.type];
    }
    if (e.type == GameEventType::kPlacementFailed) ++t.ball_placements_failed;
  }
  if (e.type == GameEventType::kBotSubstitution) {
    substitution_since_running_ = true;
    // The HALT that the substitution causes may already be running.
    if (have_phase_ && s_.phases.back().command == Command::kHalt) s_.phases.back().robot_substitution = true;
  }
  if (e.type == GameEventType::kPenaltyKickFailed) pending_penalty_ = TeamColor::kUnknown;
}

void RefereeStatsBuilder::add(const RefereeMessage& m) {
  ++s_.packets;
  const double t = m.packet_t_s;
  if (!s_.start_t_s) {
    s_.start_t_s = t;
    s_.starts_mid_match = m.stage != Stage::kNormalFirstHalfPre;
  }
  s_.end_t_s = std::max(s_.end_t_s.value_or(t), t);
  last_packet_t_s_ = std::max(last_packet_t_s_, t);
  if (std::find(s_.stages.begin(), s_.stages.end(), m.stage) == s_.stages.end()) s_.stages.push_back(m.stage);
  if (m.stage == Stage::kExtraFirstHalf || m.stage == Stage::kExtraSecondHalf || m.stage == Stage::kExtraFirstHalfPre ||
      m.stage == Stage::kExtraSecondHalfPre) {
    s_.extra_time = true;
  }
  if (m.stage == Stage::kPenaltyShootout) s_.shootout = true;

  // A new command is a change of the counter (mod 2^32, so wrap-around is just another change); GOAL_* commands
  // do not cut phases. A stage change without a new command also starts a phase, so that time is attributed to
  // the right stage. The phase starts at the command's own timestamp when it is plausible (not in the future, not
  // before the previous phase), clamped to the first packet for a log that starts mid-phase.
  if (after_gap_ && have_phase_) {
    // The phase before the gap was closed at its start; this packet opens the next one.
    after_gap_ = false;
    const bool changed = m.command_counter != counter_;
    counter_ = m.command_counter;
    have_phase_ = false;
    on_new_command(m, t, changed && !is_goal_command(m.command));
  }
  const bool new_counter = !have_phase_ || m.command_counter != counter_;
  const bool new_stage = have_phase_ && m.stage != s_.phases.back().stage;
  counter_ = m.command_counter;
  if ((new_counter && !is_goal_command(m.command)) || new_stage) {
    const bool plausible = new_counter && m.command_t_s > 0 && m.command_t_s <= t + 1.0 &&
                           (!have_phase_ || m.command_t_s >= s_.phases.back().start_t_s);
    on_new_command(m, plausible ? std::max(m.command_t_s, *s_.start_t_s) : t, new_counter);
  } else if (!new_counter) {
    ++s_.repeated_packets;
  }

  for (const auto& e : m.game_events) on_event(e);
  if (have_phase_ && s_.phases.back().command == Command::kHalt && substitution_since_running_) {
    s_.phases.back().robot_substitution = true;
  }

  // Scores: increments are goals, decrements revoke them.
  auto score = [&](TeamRefereeStats& ts, uint32_t now, std::optional<uint32_t>& first, uint32_t& last, TeamColor c) {
    if (!first) {
      first = now;
      last = now;
    }
    if (now > last) {
      ts.goals_in_log += now - last;
      if (pending_penalty_ == c) {
        ++ts.penalty_goals;
        pending_penalty_ = TeamColor::kUnknown;
      }
    } else if (now < last) {
      ts.goals_revoked += last - now;
      ts.goals_in_log -= std::min(ts.goals_in_log, last - now);
    }
    last = now;
  };
  score(s_.yellow, m.yellow.score, first_yellow_score_, last_yellow_score_, TeamColor::kYellow);
  score(s_.blue, m.blue.score, first_blue_score_, last_blue_score_, TeamColor::kBlue);

  for (TeamColor c : {TeamColor::kYellow, TeamColor::kBlue}) {
    const TeamInfo& ti = m.team(c);
    TeamRefereeStats& ts = team_of(s_, c);
    if (!ti.name.empty()) ts.name = ti.name;
    ts.goals = ti.score;
    ts.yellow_cards = ti.yellow_cards;
    ts.red_cards = ti.red_cards;
    ts.timeouts_left = ti.timeouts;
    if (ti.foul_counter) ts.foul_counter = ti.foul_counter;
    ts.max_active_yellow_cards =
        std::max(ts.max_active_yellow_cards, static_cast<uint32_t>(ti.yellow_card_times_s.size()));
  }
}

void RefereeStatsBuilder::gap(double from_t_s, double to_t_s) {
  if (!have_phase_ || to_t_s <= from_t_s) return;
  close_phase(from_t_s);
  gaps_s_ += to_t_s - std::max(from_t_s, last_packet_t_s_);
  after_gap_ = true;
}

RefereeStats RefereeStatsBuilder::finish() const {
  RefereeStats s = s_;
  if (!s.phases.empty()) {
    GamePhase& last = s.phases.back();
    last.duration_s = std::max(0.0, last_packet_t_s_ - last.start_t_s);
  }
  s.duration_s = s.start_t_s && s.end_t_s ? *s.end_t_s - *s.start_t_s - gaps_s_ : 0.0;
  s.yellow.conceded_goals = s.blue.goals;
  s.blue.conceded_goals = s.yellow.goals;
  for (const GamePhase& p : s.phases) {
    const auto g = static_cast<size_t>(command_group(p.command, p.robot_substitution));
    s.time_total_s[g] += p.duration_s;
    if (is_playing_stage(p.stage)) {
      s.time_playing_s[g] += p.duration_s;
      s.playing_time_s += p.duration_s;
    }
    if (p.command == Command::kTimeoutYellow || p.command == Command::kTimeoutBlue) {
      team_of(s, p.for_team).timeout_time_s += p.duration_s;
    }
    if (p.command == Command::kBallPlacementYellow || p.command == Command::kBallPlacementBlue) {
      team_of(s, p.for_team).ball_placement_time_s += p.duration_s;
    }
  }
  return s;
}

}  // namespace kickscope::analysis
