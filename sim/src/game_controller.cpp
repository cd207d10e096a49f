// The simulator's simplified SSL game controller (state machine over phases of play).
#include "kickscope/sim/game_controller.h"

#include <algorithm>
#include <cmath>

namespace kickscope::sim {

namespace {

constexpr double kStopBeforeKickoffS = 2.0;
constexpr double kKickoffPrepareS = 3.0;
constexpr double kStopBeforePlacementS = 1.5;
constexpr double kStopBeforeFreeKickS = 1.5;
constexpr double kStopBeforeForceStartS = 2.0;
constexpr double kPlacementToleranceM = 0.15;  // SSL rules: ball placement succeeds within 0.15 m
constexpr double kPlacementHoldS = 0.3;
constexpr double kBallMovedM = 0.05;  // SSL rules: the ball is in play once it moved 0.05 m
constexpr double kProgressM = 0.1;

Command for_team(Command yellow_command, TeamColor team) {
  return static_cast<Command>(static_cast<int32_t>(yellow_command) + (team == TeamColor::kBlue ? 1 : 0));
}

}  // namespace

GameController::GameController(const GameControllerConfig& config) : config_(config) {
  t_s_ = config.start_t_s;
  phase_t_s_ = t_s_;
  state_.stage = Stage::kNormalFirstHalfPre;
  state_.command = Command::kHalt;
  state_.command_counter = 0;
  state_.command_t_s = t_s_;
  for (TeamColor c : {TeamColor::kYellow, TeamColor::kBlue}) {
    TeamInfo& info = c == TeamColor::kBlue ? state_.blue : state_.yellow;
    info.name = c == TeamColor::kBlue ? config.blue_name : config.yellow_name;
    info.goalkeeper = c == TeamColor::kBlue ? config.blue_goalkeeper : config.yellow_goalkeeper;
    info.timeouts = 4;
    info.timeout_time_s = 300.0;
    info.foul_counter = 0;
    info.ball_placement_failures = 0;
    info.can_place_ball = c == TeamColor::kBlue ? config.blue_can_place_ball : config.yellow_can_place_ball;
    info.bot_substitution_intent = false;
  }
  state_.source_identifier = "kickscope-sim";
  notes_.push_back(GameNote{t_s_, state_.command, state_.stage, std::nullopt});
}

int GameController::defended_side(TeamColor team) const {
  const bool positive = (team == TeamColor::kBlue) == blue_positive_;
  return positive ? 1 : -1;
}

void GameController::set_command(Command c, std::optional<Command> next) {
  state_.command = c;
  state_.command_counter += 1;
  state_.command_t_s = t_s_;
  state_.next_command = next;
  if (c != Command::kBallPlacementYellow && c != Command::kBallPlacementBlue) {
    state_.designated_position_m.reset();
    state_.current_action_time_remaining_s.reset();
  }
  notes_.push_back(GameNote{t_s_, c, std::nullopt, std::nullopt});
}

void GameController::set_stage(Stage s) {
  state_.stage = s;
  stage_start_t_s_ = t_s_;
  switch (s) {
    case Stage::kNormalFirstHalf:
    case Stage::kNormalSecondHalf:
      stage_length_s_ = config_.half_duration_s;
      break;
    case Stage::kNormalHalfTime:
      stage_length_s_ = config_.half_time_break_s;
      break;
    default:
      stage_length_s_ = 0.0;
      break;
  }
  notes_.push_back(GameNote{t_s_, std::nullopt, s, std::nullopt});
}

void GameController::add_event(GameEvent e) {
  e.id = "sim-" + std::to_string(++event_counter_);
  e.origin = {"kickscope-sim"};
  e.created_t_s = t_s_;
  state_.game_events.push_back(e);
  notes_.push_back(GameNote{t_s_, std::nullopt, std::nullopt, std::move(e)});
}

void GameController::start_play(Command start_command) {
  if (state_.stage == Stage::kNormalFirstHalfPre) set_stage(Stage::kNormalFirstHalf);
  if (state_.stage == Stage::kNormalSecondHalfPre) set_stage(Stage::kNormalSecondHalf);
  set_command(start_command);
  state_.game_events.clear();
  in_play_ = true;
  progress_t_s_ = t_s_;
  progress_anchor_m_ = Vec2(1e9, 1e9);  // re-anchored at the ball on the next update
  enter(Phase::kRunning);
}

void GameController::schedule_free_kick(TeamColor team, const Vec2& position_m) {
  free_kick_team_ = team;
  free_kick_pos_m_ = position_m;
  in_play_ = false;
  set_command(Command::kStop, for_team(Command::kDirectFreeYellow, team));
  enter(Phase::kStopBeforePlacement);
}

std::vector<GameNote> GameController::take_notes() {
  std::vector<GameNote> out;
  out.swap(notes_);
  return out;
}

GameAction GameController::update(double t_s, const GameInput& in) {
  t_s_ = t_s;
  GameAction action;
  if (end_of_half()) return action;
  advance_phase(in, action);
  if (phase_ != Phase::kRunning || !in_play_) return action;
  if (judge_goal(in) || judge_ball_out(in)) return action;
  judge_progress(in.ball_pos_m);
  return action;
}

/// Half time or the end of the game once the running half's time is up; true when it ended now.
bool GameController::end_of_half() {
  const bool half_running = state_.stage == Stage::kNormalFirstHalf || state_.stage == Stage::kNormalSecondHalf;
  if (!(half_running && t_s_ >= stage_start_t_s_ + stage_length_s_ && phase_ != Phase::kPostGame)) return false;
  in_play_ = false;
  if (state_.stage == Stage::kNormalFirstHalf) {
    set_stage(Stage::kNormalHalfTime);
    set_command(Command::kHalt);
    enter(Phase::kHalfTime);
  } else {
    set_stage(Stage::kPostGame);
    set_command(Command::kHalt);
    post_game_end_t_s_ = t_s_ + 1.0;
    enter(Phase::kPostGame);
  }
  return true;
}

/// The phase's own timing: from one stop, preparation or placement to the next command.
void GameController::advance_phase(const GameInput& in, GameAction& action) {
  switch (phase_) {
    case Phase::kPreGame:
      if (state_.command == Command::kHalt && in_phase_s() >= 1.0) {
        set_command(Command::kStop);
        action.teleport_ball_m = Vec2::Zero();
      }
      if (in_phase_s() >= 1.0 + kStopBeforeKickoffS) {
        set_command(for_team(Command::kPrepareKickoffYellow, kickoff_team_), Command::kNormalStart);
        enter(Phase::kKickoffPrepare);
      }
      break;
    case Phase::kKickoffPrepare:
      if (in_phase_s() >= kKickoffPrepareS) start_play(Command::kNormalStart);
      break;
    case Phase::kStopBeforeKickoff:
      if (in_phase_s() >= kStopBeforeKickoffS) {
        action.teleport_ball_m = Vec2::Zero();
        set_command(for_team(Command::kPrepareKickoffYellow, kickoff_team_), Command::kNormalStart);
        enter(Phase::kKickoffPrepare);
      }
      break;
    case Phase::kStopBeforePlacement:
      if (in_phase_s() >= kStopBeforePlacementS) start_placement_or_free_kick(action);
      break;
    case Phase::kPlacing:
      judge_placement(in, action);
      break;
    case Phase::kStopBeforeFreeKick:
      if (in_phase_s() >= kStopBeforeFreeKickS) {
        set_command(for_team(Command::kDirectFreeYellow, free_kick_team_));
        free_kick_pos_m_ = in.ball_pos_m;
        enter(Phase::kFreeKick);
      }
      break;
    case Phase::kFreeKick:
      if ((in.ball_pos_m - free_kick_pos_m_).norm() > kBallMovedM) {
        in_play_ = true;
        state_.game_events.clear();
        progress_t_s_ = t_s_;
        progress_anchor_m_ = in.ball_pos_m;
        enter(Phase::kRunning);
      } else if (in_phase_s() >= config_.free_kick_timeout_s) {
        start_play(Command::kForceStart);
      }
      break;
    case Phase::kStopBeforeForceStart:
      if (in_phase_s() >= kStopBeforeForceStartS) start_play(Command::kForceStart);
      break;
    case Phase::kHalfTime:
      if (in_phase_s() >= config_.half_time_break_s) {
        blue_positive_ = !blue_positive_;
        set_stage(Stage::kNormalSecondHalfPre);
        set_command(Command::kStop);
        kickoff_team_ = TeamColor::kYellow;
        enter(Phase::kStopBeforeKickoff);
      }
      break;
    case Phase::kPostGame:
    case Phase::kRunning:
      break;
  }
}

/// After the stop: the free-kick team places the ball when it can, else the ball is put at the spot.
void GameController::start_placement_or_free_kick(GameAction& action) {
  const bool can_place = state_.team(free_kick_team_).can_place_ball.value_or(false);
  if (can_place) {
    set_command(for_team(Command::kBallPlacementYellow, free_kick_team_),
                for_team(Command::kDirectFreeYellow, free_kick_team_));
    state_.designated_position_m = free_kick_pos_m_;
    placement_ok_since_s_ = -1.0;
    enter(Phase::kPlacing);
  } else {
    action.teleport_ball_m = free_kick_pos_m_;
    enter(Phase::kStopBeforeFreeKick);
  }
}

/// Ball placement succeeds once the ball rests within the tolerance for kPlacementHoldS; fails at the timeout.
void GameController::judge_placement(const GameInput& in, GameAction& action) {
  state_.current_action_time_remaining_s = std::max(0.0, config_.placement_timeout_s - in_phase_s());
  const double error = (in.ball_pos_m - free_kick_pos_m_).norm();
  const bool placed = error < kPlacementToleranceM && in.ball_vel_mps.norm() < 0.1 && !in.ball_held;
  if (placed) {
    if (placement_ok_since_s_ < 0.0) placement_ok_since_s_ = t_s_;
  } else {
    placement_ok_since_s_ = -1.0;
  }
  if (placed && t_s_ - placement_ok_since_s_ >= kPlacementHoldS) {
    GameEvent e;
    e.type = GameEventType::kPlacementSucceeded;
    e.by_team = free_kick_team_;
    e.duration_s = in_phase_s();
    e.distance_m = error;
    e.location_m = in.ball_pos_m;
    add_event(e);
    set_command(for_team(Command::kDirectFreeYellow, free_kick_team_));
    free_kick_pos_m_ = in.ball_pos_m;
    enter(Phase::kFreeKick);
  } else if (in_phase_s() >= config_.placement_timeout_s) {
    GameEvent e;
    e.type = GameEventType::kPlacementFailed;
    e.by_team = free_kick_team_;
    e.distance_m = error;
    add_event(e);
    TeamInfo& info = free_kick_team_ == TeamColor::kBlue ? state_.blue : state_.yellow;
    info.ball_placement_failures = info.ball_placement_failures.value_or(0) + 1;
    action.teleport_ball_m = free_kick_pos_m_;
    set_command(Command::kStop, for_team(Command::kDirectFreeYellow, free_kick_team_));
    enter(Phase::kStopBeforeFreeKick);
  }
}

/// A ball in play past the goal line inside the goal: a goal, then a stop before the defenders' kick-off.
bool GameController::judge_goal(const GameInput& in) {
  const FieldGeometry& f = config_.field;
  const Vec2 p = in.ball_pos_m;
  const bool past_goal_line = std::abs(p.x()) > f.half_length() + config_.ball_radius_m;
  if (!(past_goal_line && std::abs(p.y()) < 0.5 * f.goal_width_m && in.ball_z_m < f.goal_height_m)) return false;
  const int side = p.x() > 0 ? 1 : -1;
  const TeamColor defending = defended_side(TeamColor::kBlue) == side ? TeamColor::kBlue : TeamColor::kYellow;
  const TeamColor scoring = other(defending);
  GameEvent e;
  e.type = GameEventType::kGoal;
  e.by_team = scoring;
  e.kicking_team = in.last_kick_team != TeamColor::kUnknown ? in.last_kick_team : in.last_touch_team;
  e.by_bot = in.last_kick_bot.has_value() ? in.last_kick_bot : in.last_touch_bot;
  e.location_m = p;
  e.kick_location_m = in.last_kick_pos_m;
  add_event(e);
  TeamInfo& info = scoring == TeamColor::kBlue ? state_.blue : state_.yellow;
  info.score += 1;
  in_play_ = false;
  kickoff_team_ = defending;
  set_command(Command::kStop, for_team(Command::kPrepareKickoffYellow, defending));
  enter(Phase::kStopBeforeKickoff);
  return true;
}

/// A ball in play past a touch line or (outside the goal) a goal line: a free kick for the other team of the last
/// touch, from the throw-in, goal-kick or corner spot.
bool GameController::judge_ball_out(const GameInput& in) {
  const FieldGeometry& f = config_.field;
  const double r = config_.ball_radius_m;
  const Vec2 p = in.ball_pos_m;
  const bool past_goal_line = std::abs(p.x()) > f.half_length() + r;
  const bool past_touch_line = std::abs(p.y()) > f.half_width() + r;
  if (!(past_goal_line || past_touch_line)) return false;
  GameEvent e;
  e.type = past_touch_line ? GameEventType::kBallLeftFieldTouchLine : GameEventType::kBallLeftFieldGoalLine;
  e.by_team = in.last_touch_team;
  e.by_bot = in.last_touch_bot;
  e.location_m = p;
  add_event(e);
  const TeamColor kicker = in.last_touch_team == TeamColor::kUnknown ? TeamColor::kYellow : other(in.last_touch_team);
  const double sx = p.x() >= 0 ? 1.0 : -1.0;
  const double sy = p.y() >= 0 ? 1.0 : -1.0;
  Vec2 spot;
  if (past_touch_line && !past_goal_line) {
    // Touch line: 0.2 m inside the touch line where the ball left (and 0.2 m away from the goal lines).
    spot = Vec2(std::clamp(p.x(), -f.half_length() + 0.2, f.half_length() - 0.2), sy * (f.half_width() - 0.2));
  } else if (defended_side(kicker) == static_cast<int>(sx)) {
    // Goal kick: the defending team restarts 1 m from its goal line, 0.2 m from the touch line.
    spot = Vec2(sx * (f.half_length() - 1.0), sy * (f.half_width() - 0.2));
  } else {
    // Corner kick for the attacking team: 0.2 m from both lines.
    spot = Vec2(sx * (f.half_length() - 0.2), sy * (f.half_width() - 0.2));
  }
  schedule_free_kick(kicker, spot);
  return true;
}

/// No progress: the ball stayed within kProgressM for the timeout; a stop before a forced start.
void GameController::judge_progress(const Vec2& ball_pos_m) {
  const Vec2 p = ball_pos_m;
  if ((p - progress_anchor_m_).norm() > kProgressM) {
    progress_anchor_m_ = p;
    progress_t_s_ = t_s_;
  } else if (t_s_ - progress_t_s_ >= config_.no_progress_timeout_s) {
    GameEvent e;
    e.type = GameEventType::kNoProgressInGame;
    e.location_m = p;
    e.duration_s = t_s_ - progress_t_s_;
    add_event(e);
    in_play_ = false;
    set_command(Command::kStop, Command::kForceStart);
    enter(Phase::kStopBeforeForceStart);
  }
}

RefereeMessage GameController::packet(double t_s) const {
  RefereeMessage m = state_;
  m.packet_t_s = t_s;
  if (stage_length_s_ > 0.0) {
    m.stage_time_left_s = stage_start_t_s_ + stage_length_s_ - t_s;
  } else {
    m.stage_time_left_s = 0.0;
  }
  m.blue_team_on_positive_half = blue_positive_;
  return m;
}

}  // namespace kickscope::sim
