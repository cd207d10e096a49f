// The simulator's RoboCupJunior referee (see rcj_referee.h).
#include "kickscope/sim/rcj_referee.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kickscope::sim {

namespace {

TeamColor other_team(TeamColor t) {
  return t == TeamColor::kYellow ? TeamColor::kBlue : TeamColor::kYellow;
}

Command prepare_kickoff(TeamColor t) {
  return t == TeamColor::kYellow ? Command::kPrepareKickoffYellow : Command::kPrepareKickoffBlue;
}

}  // namespace

Vec2 rcj_kickoff_position(int attack_sign, bool kicking, uint32_t slot) {
  const double s = static_cast<double>(attack_sign);
  if (slot == 0) return kicking ? Vec2(-s * 0.13, 0.0) : Vec2(-s * 0.42, 0.0);
  return Vec2(-s * 0.85, 0.0);
}

Vec2 nearest_free_neutral_spot(const Vec2& ball_m, const std::vector<Vec2>& robot_pos_m, double robot_radius_m,
                               double ball_radius_m) {
  const double clear = robot_radius_m + ball_radius_m + 0.02;
  std::optional<Vec2> best_free;
  std::optional<Vec2> best_any;
  double d_free = std::numeric_limits<double>::infinity();
  double d_any = d_free;
  for (const Vec2& spot : rcj_2024::neutral_spots()) {
    const double d = (spot - ball_m).norm();
    bool occupied = false;
    for (const Vec2& p : robot_pos_m) occupied = occupied || (p - spot).norm() < clear;
    if (d < d_any) {
      d_any = d;
      best_any = spot;
    }
    if (!occupied && d < d_free) {
      d_free = d;
      best_free = spot;
    }
  }
  return best_free ? *best_free : *best_any;
}

RcjReferee::RcjReferee(const RcjRefereeConfig& config) : config_(config) {
  state_.yellow.name = config.yellow_name;
  state_.blue.name = config.blue_name;
  state_.stage = Stage::kNormalFirstHalfPre;
  state_.command = Command::kHalt;
  state_.command_t_s = config.start_t_s;
  t_s_ = config.start_t_s;
  phase_t_s_ = t_s_;
}

int RcjReferee::attack_sign(TeamColor team) const {
  const bool positive = (team == TeamColor::kYellow) == yellow_attacks_positive_;
  return positive ? 1 : -1;
}

bool RcjReferee::playing(size_t i) const {
  if (phase_ != Phase::kPlay) return false;
  return i >= penalty_until_s_.size() || t_s_ >= penalty_until_s_[i];
}

void RcjReferee::set_command(Command c) {
  state_.command = c;
  state_.command_counter += 1;
  state_.command_t_s = t_s_;
  GameNote n;
  n.t_s = t_s_;
  n.command = c;
  notes_.push_back(n);
}

void RcjReferee::set_stage(Stage s) {
  state_.stage = s;
  GameNote n;
  n.t_s = t_s_;
  n.stage = s;
  notes_.push_back(n);
}

std::vector<GameNote> RcjReferee::take_notes() {
  std::vector<GameNote> out;
  out.swap(notes_);
  return out;
}

void RcjReferee::start_kickoff(TeamColor team, RcjRefereeAction& action) {
  kickoff_team_ = team;
  action.kickoff_for = team;
  progress_anchor_m_ = Vec2::Zero();
  progress_t_s_ = t_s_;
  std::fill(penalty_until_s_.begin(), penalty_until_s_.end(), 0.0);
  set_command(prepare_kickoff(team));
  enter(Phase::kSetup);
}

RcjRefereeAction RcjReferee::update(double t_s, const BallState& ball, const std::vector<RcjRobot>& robots,
                                    TeamColor last_touch_team) {
  t_s_ = t_s;
  RcjRefereeAction action;
  penalty_until_s_.resize(robots.size(), 0.0);
  if (!started_) {
    started_ = true;
    start_kickoff(TeamColor::kYellow, action);
    return action;
  }
  if (end_of_half()) return action;
  switch (phase_) {
    case Phase::kSetup:
      if (t_s_ >= phase_t_s_ + config_.kickoff_setup_s) {
        if (!half_started_) {
          half_started_ = true;
          half_start_t_s_ = t_s_;
          set_stage(half_ == 1 ? Stage::kNormalFirstHalf : Stage::kNormalSecondHalf);
        }
        set_command(Command::kNormalStart);
        progress_anchor_m_ = ball.pos_m;
        progress_t_s_ = t_s_;
        enter(Phase::kPlay);
      }
      break;
    case Phase::kPlay:
      judge_play(ball, robots, last_touch_team, action);
      break;
    case Phase::kGoalPause:
      if (t_s_ >= phase_t_s_ + config_.goal_pause_s) start_kickoff(kickoff_team_, action);
      break;
    case Phase::kHalfTime:
      if (t_s_ >= phase_t_s_ + config_.half_time_break_s) {
        half_ = 2;
        yellow_attacks_positive_ = !yellow_attacks_positive_;  // teams change ends at half time
        set_stage(Stage::kNormalSecondHalfPre);
        start_kickoff(TeamColor::kBlue, action);
      }
      break;
    case Phase::kPost:
      break;
  }
  return action;
}

/// Half time or the end of the game once the half's clock is up; true when it ended now.
bool RcjReferee::end_of_half() {
  const bool clock_running =
      half_started_ && (phase_ == Phase::kPlay || phase_ == Phase::kGoalPause || phase_ == Phase::kSetup);
  if (!(clock_running && t_s_ >= half_start_t_s_ + config_.half_duration_s)) return false;
  half_started_ = false;
  set_command(Command::kHalt);
  if (half_ == 1) {
    set_stage(Stage::kNormalHalfTime);
    enter(Phase::kHalfTime);
  } else {
    set_stage(Stage::kPostGame);
    enter(Phase::kPost);
  }
  return true;
}

/// In play: a goal, or else lack of progress and robots out of bounds.
void RcjReferee::judge_play(const BallState& ball, const std::vector<RcjRobot>& robots, TeamColor last_touch_team,
                            RcjRefereeAction& action) {
  if (judge_goal(ball, last_touch_team)) return;
  judge_progress(ball, robots, action);
  put_back_robots(robots, action);
}

/// The ball crossed the goal line entirely: a goal for the team attacking that goal, then a pause.
bool RcjReferee::judge_goal(const BallState& ball, TeamColor last_touch_team) {
  const FieldGeometry& f = config_.field;
  const double hl = f.half_length();
  const double x = ball.pos_m.x();
  if (!(std::abs(x) > hl + config_.ball_radius_m && std::abs(ball.pos_m.y()) < 0.5 * f.goal_width_m)) return false;
  const int side = x > 0.0 ? 1 : -1;
  const TeamColor scoring = attack_sign(TeamColor::kYellow) == side ? TeamColor::kYellow : TeamColor::kBlue;
  (scoring == TeamColor::kYellow ? state_.yellow : state_.blue).score += 1;
  GameEvent e;
  e.id = "rcj-goal-" + std::to_string(++event_counter_);
  e.type = GameEventType::kGoal;
  e.origin = {"kickscope-rcj-referee"};
  e.created_t_s = t_s_;
  e.by_team = scoring;
  if (last_touch_team != TeamColor::kUnknown) e.kicking_team = last_touch_team;
  e.location_m = ball.pos_m;
  state_.game_events.push_back(e);
  GameNote n;
  n.t_s = t_s_;
  n.event = e;
  notes_.push_back(n);
  set_command(Command::kStop);
  kickoff_team_ = other_team(scoring);
  enter(Phase::kGoalPause);
  return true;
}

/// Lack of progress: the ball stayed within progress_distance_m for lack_of_progress_s; it goes to the nearest
/// free neutral spot.
void RcjReferee::judge_progress(const BallState& ball, const std::vector<RcjRobot>& robots, RcjRefereeAction& action) {
  if ((ball.pos_m - progress_anchor_m_).norm() > config_.progress_distance_m) {
    progress_anchor_m_ = ball.pos_m;
    progress_t_s_ = t_s_;
  } else if (t_s_ >= progress_t_s_ + config_.lack_of_progress_s) {
    std::vector<Vec2> pos;
    for (const RcjRobot& r : robots) pos.push_back(r.pos_m);
    const Vec2 spot = nearest_free_neutral_spot(ball.pos_m, pos, config_.robot_radius_m, config_.ball_radius_m);
    action.ball_from_m = ball.pos_m;
    action.ball_to_m = spot;
    GameEvent e;
    e.id = "rcj-no-progress-" + std::to_string(++event_counter_);
    e.type = GameEventType::kNoProgressInGame;
    e.origin = {"kickscope-rcj-referee"};
    e.created_t_s = t_s_;
    e.location_m = ball.pos_m;
    e.duration_s = t_s_ - progress_t_s_;
    state_.game_events.push_back(e);
    GameNote n;
    n.t_s = t_s_;
    n.event = e;
    notes_.push_back(n);
    progress_anchor_m_ = spot;
    progress_t_s_ = t_s_;
  }
}

/// Robots on the wall (out of bounds) and not serving a penalty: put back by hand, wholly inside the outer line,
/// clear of the other robots.
void RcjReferee::put_back_robots(const std::vector<RcjRobot>& robots, RcjRefereeAction& action) {
  const Rect play = config_.field.playing_area();
  const double rr = config_.robot_radius_m;
  for (size_t i = 0; i < robots.size(); ++i) {
    if (!robots[i].on_wall || t_s_ < penalty_until_s_[i]) continue;
    Vec2 to(std::clamp(robots[i].pos_m.x(), play.min_m.x() + rr + 0.02, play.max_m.x() - rr - 0.02),
            std::clamp(robots[i].pos_m.y(), play.min_m.y() + rr + 0.02, play.max_m.y() - rr - 0.02));
    for (int tries = 0; tries < 20; ++tries) {
      bool clear = true;
      for (size_t j = 0; j < robots.size(); ++j) {
        if (j != i && (robots[j].pos_m - to).norm() < 2.0 * rr + 0.01) clear = false;
      }
      if (clear) break;
      to *= 0.9;  // towards the centre
    }
    action.out_of_bounds.push_back({i, robots[i].pos_m, to});
    penalty_until_s_[i] = t_s_ + config_.out_of_bounds_penalty_s;
  }
}

RefereeMessage RcjReferee::packet(double t_s) const {
  RefereeMessage m = state_;
  m.packet_t_s = t_s;
  m.stage_time_left_s = half_started_ ? std::max(0.0, half_start_t_s_ + config_.half_duration_s - t_s)
                                      : (phase_ == Phase::kPost ? 0.0 : config_.half_duration_s);
  // blue_team_on_positive_half: blue defends the +x goal, i.e. yellow attacks it.
  m.blue_team_on_positive_half = yellow_attacks_positive_;
  // Only the latest few events travel with each packet (as the SSL game controller keeps a short list).
  if (m.game_events.size() > 4) m.game_events.erase(m.game_events.begin(), m.game_events.end() - 4);
  return m;
}

}  // namespace kickscope::sim
