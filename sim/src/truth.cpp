// Ground-truth event collection and JSON-lines output (field list in docs/sim.md).
#include "kickscope/sim/truth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace kickscope::sim {

namespace {

using Json = nlohmann::ordered_json;

// Rounds to a multiple of 1/inv (inv an integer power of ten), so that the value prints as a short decimal.
double round_to(double v, double inv) {
  return std::round(v * inv) / inv;
}
double t_json(double t_s) {
  return round_to(t_s, 1e6);
}
Json xy(const Vec2& p) {
  return Json::array({round_to(p.x(), 1e4), round_to(p.y(), 1e4)});
}
std::string team_name(TeamColor t) {
  return std::string(to_string(t));
}

Json header(double t_s, const char* type) {
  Json j;
  j["t"] = t_json(t_s);
  j["type"] = type;
  return j;
}

}  // namespace

std::string_view to_string(KickIntent intent) {
  switch (intent) {
    case KickIntent::kPass:
      return "pass";
    case KickIntent::kShot:
      return "shot";
    case KickIntent::kClear:
      return "clear";
    case KickIntent::kOther:
      return "other";
  }
  return "other";
}

// A shot is a kick whose path would cross the opponent's goal line between the posts plus a margin, or beyond
// that up to a wider margin past a post when no teammate receives it first (outcome wide) (docs/analysis.md,
// Ground truth); the margins are the analyzer's defaults (analysis config events.shot_goal_margin_m and
// events.shot_wide_margin_m).
constexpr double kShotGoalMarginM = 0.3;
constexpr double kShotWideMarginM = 1.5;
// A shot still beats the goalkeeper at the goal line: the analyzer's events.shot_min_arrival_mps, with its ball
// model (the default BallModel: slide, then roll) applied to the horizontal speed (a chip's too, as the analyzer
// does with a chip fitted to its camera views).
constexpr double kShotMinArrivalMps = 3.0;
// A kick whose ball touches another robot before it has travelled this far never left the place where it sat
// at the kicker's front (kicked into a robot standing at the ball): no change of ball velocity a camera can see
// (a kick is a change of ball velocity next to a robot; docs/analysis.md, Ground truth). One ball diameter
// (twice the SSL ball radius, 0.0215 m): a ball moved less overlaps where it sat; a kicked ball moves 2-4 cm in
// one 5 ms physics step.
constexpr double kSmotheredKickM = 2.0 * 0.0215;
// How long after its kick a smothered ball may take to get free of the robots and still count as deflected on:
// the analyzer's "kick into a robot" step spans 45 ms (three frames of a 60-75 Hz camera); a ball still at the
// robots after that was stopped, held or trapped there.
constexpr double kSmotherSettleS = 0.045;
// How far the robot it met may turn a smothered kick's ball and still leave it the kicker's kick: the cone of the
// real recording's kick truth (tests/pipeline/real_kicks_test.cpp: a commanded robot's ball leaving within 60
// degrees of its heading). Turned farther, the ball leaves the other robot as its own ball does (a contest).
const double kSmotherConeCos = std::cos(60.0 * M_PI / 180.0);

ShotPath shot_path(const KickInfo& k, double half_length_m, double goal_width_m) {
  ShotPath p;
  if (k.vel_mps.x() * k.attack_sign <= 1e-9) return p;
  const double goal_x = k.attack_sign * half_length_m;
  p.goal_line_y = k.pos_m.y() + (goal_x - k.pos_m.x()) / k.vel_mps.x() * k.vel_mps.y();
  const double s_m = (Vec2(goal_x, *p.goal_line_y) - k.pos_m).norm();
  if (speed_after_m(k.vel_mps.norm(), s_m, BallModel{}) < kShotMinArrivalMps) return p;
  const double off_post_m = std::abs(*p.goal_line_y) - 0.5 * goal_width_m;
  p.aimed = off_post_m <= kShotGoalMarginM;
  p.past_post = !p.aimed && off_post_m <= kShotWideMarginM;
  return p;
}

TruthRecorder::TruthRecorder(double half_length_m, double goal_width_m)
    : half_length_m_(half_length_m), goal_width_m_(goal_width_m) {}

void TruthRecorder::touch(double t_s, TeamColor team, uint32_t robot, const Vec2& pos_m) {
  Json j = header(t_s, "touch");
  j["team"] = team_name(team);
  j["robot"] = robot;
  j["pos"] = xy(pos_m);
  if (!live_) j["live"] = false;
  push(t_s, j.dump());
  if (!live_) return;
  counts_.touches += 1;
  if (deflected_shot_ && deflected_shot_->team == team) deflected_shot_.reset();
  const bool after_kick = pending_.has_value();
  if (pending_) resolve_kick(t_s, "", RobotSnapshot{team, robot, pos_m}, pos_m);
  if (team != possession_) {
    const char* reason = possession_ == TeamColor::kUnknown ? "restart" : after_kick ? "interception" : "steal";
    if (possession_ != TeamColor::kUnknown) counts_.possession_changes += 1;
    if (possession_ != TeamColor::kUnknown && !after_kick) counts_.steals += 1;
    Json p = header(t_s, "possession");
    p["team"] = team_name(team);
    p["robot"] = robot;
    p["from_team"] = team_name(possession_);
    p["reason"] = reason;
    p["pos"] = xy(pos_m);
    push(t_s, p.dump());
    possession_ = team;
  }
}

void TruthRecorder::kick(const KickInfo& k) {
  smothered_.reset();  // a kick before the ball got free: the first one stays smothered
  deflected_shot_.reset();
  if (!live_) {
    Json j = header(k.t_s, "kick");
    j["team"] = team_name(k.team);
    j["robot"] = k.robot;
    j["pos"] = xy(k.pos_m);
    j["vel"] = xy(k.vel_mps);
    j["live"] = false;
    push(k.t_s, j.dump());
    return;
  }
  if (pending_) resolve_kick(k.t_s, "", RobotSnapshot{k.team, k.robot, k.pos_m}, k.pos_m);
  counts_.kicks += 1;
  Json j = header(k.t_s, "kick");
  j["team"] = team_name(k.team);
  j["robot"] = k.robot;
  j["pos"] = xy(k.pos_m);
  j["vel"] = xy(k.vel_mps);
  j["speed"] = round_to(std::hypot(k.vel_mps.norm(), k.vz_mps), 1e4);
  j["chip"] = k.vz_mps > 0.0;
  j["intent"] = std::string(to_string(k.intent));
  if (k.target_robot) j["target_robot"] = *k.target_robot;
  if (k.target_m) j["target"] = xy(*k.target_m);
  pending_event_ = events_.size();
  pending_caught_ = false;
  push(k.t_s, j.dump());
  if (k.intent == KickIntent::kPass) counts_.passes += 1;
  if (k.intent == KickIntent::kShot) counts_.shots += 1;
  pending_ = k;
  const ShotPath path = shot_path(k, half_length_m_, goal_width_m_);
  pending_attempt_ = k.intent == KickIntent::kShot || path.aimed || path.past_post;
  if (possession_ != k.team) {
    // A kick is a touch too: the kicker's team has the ball.
    possession_ = k.team;
  }
}

void TruthRecorder::resolve_kick(double t_s, const std::string& outcome_in, std::optional<RobotSnapshot> toucher,
                                 const Vec2& pos_m) {
  const KickInfo k = *pending_;
  pending_.reset();
  std::string outcome = outcome_in;
  const bool same_team = toucher && toucher->team == k.team;
  const bool same_robot = same_team && toucher->id == k.robot;
  const bool attempt = pending_attempt_;
  if (outcome.empty()) {
    if (attempt) {
      if (!toucher || same_team) {
        outcome = "missed";
      } else {
        outcome = toucher->id == k.opponent_keeper ? "saved" : "blocked";
      }
    } else {
      outcome = same_robot ? "retouched" : same_team ? "complete" : "intercepted";
    }
  }
  if (toucher && !same_robot) {
    // The first touch after a kick by another robot: a reception (team-mate) or an interception (opponent).
    Json j = header(t_s, same_team ? "reception" : "interception");
    j["team"] = team_name(toucher->team);
    j["robot"] = toucher->id;
    j["pos"] = xy(pos_m);
    j["kick_t"] = t_json(k.t_s);
    j["kick_team"] = team_name(k.team);
    j["kick_robot"] = k.robot;
    j["kick_intent"] = std::string(to_string(k.intent));
    push(t_s, j.dump());
  }
  if (toucher && !same_team) counts_.interceptions += 1;
  const bool met_robot = toucher && !same_robot && (pos_m - k.pos_m).norm() < kSmotheredKickM;
  const bool smothered = met_robot || pending_caught_;
  if (met_robot && pending_event_ < events_.size()) smothered_ = Smothered{k.t_s, k.vel_mps, pending_event_};
  if (smothered && pending_event_ < events_.size()) {
    // Every smothered kick says so on its kick line, whatever its intent (a clear too).
    Json kick_line = Json::parse(events_[pending_event_].json);
    kick_line["smothered"] = true;
    events_[pending_event_].json = kick_line.dump();
  }
  const ShotPath path = shot_path(k, half_length_m_, goal_width_m_);
  const bool aimed = path.aimed;
  // Past a post with no teammate receiving it first: wide (unless it scored).
  const bool aimed_wide = path.past_post && !(same_team && !same_robot);
  const std::optional<double> goal_line_y = path.goal_line_y;
  // A shot by the definition, whatever the kicker meant (a camera sees no intent): its path, or a goal. A kick
  // meant as a shot that is none is written as an attempt (aimed false).
  const bool is_shot = aimed || aimed_wide || outcome == "goal";
  if (k.intent == KickIntent::kShot || is_shot) {
    if (aimed_wide && outcome != "goal") outcome = "wide";
    if (outcome == "goal" || outcome == "saved") counts_.shots_on_target += 1;
    Json j = header(k.t_s, "shot");
    j["team"] = team_name(k.team);
    j["robot"] = k.robot;
    j["pos"] = xy(k.pos_m);
    j["speed"] = round_to(k.vel_mps.norm(), 1e4);
    if (k.target_m) j["target"] = xy(*k.target_m);
    j["outcome"] = outcome;
    j["t_end"] = t_json(t_s);
    j["end_pos"] = xy(pos_m);
    if (toucher) {
      j["by_team"] = team_name(toucher->team);
      j["by_robot"] = toucher->id;
    }
    if (goal_line_y) j["goal_line_y"] = round_to(*goal_line_y, 1e4);
    j["aimed"] = aimed;
    if (aimed_wide) j["aimed_wide"] = true;
    if (smothered) j["smothered"] = true;
    push(k.t_s, j.dump());
    if (toucher && !same_team) deflected_shot_ = DeflectedShot{k.team, k.robot, events_.size() - 1};
    // An attempt that by the definition is no shot (aimed past the margins, or wide and received by a
    // teammate) and that a teammate receives first is a pass, as any other kick that reaches a teammate.
    const bool received = same_team && !same_robot;
    if (is_shot || !received) return;
    outcome = "complete";
  }
  // Every kick that is not a shot and reaches a teammate, and every kick meant as a pass, is a pass.
  const bool completed = outcome == "complete";
  if (k.intent != KickIntent::kPass && !completed) return;
  if (completed) counts_.passes_completed += 1;
  if (k.intent != KickIntent::kPass) counts_.passes += 1;
  // Offside line: attack-frame x of the defending team's second-rearmost robot (goalkeeper counted).
  const double a = static_cast<double>(k.attack_sign);
  std::vector<double> defenders;
  for (const RobotSnapshot& r : k.robots) {
    if (r.team != k.team) defenders.push_back(a * r.pos_m.x());
  }
  std::sort(defenders.begin(), defenders.end(), std::greater<>());
  const double line_a = defenders.size() >= 2 ? defenders[1] : half_length_m_;
  const double ball_a = a * k.pos_m.x();
  auto offside_position = [&](uint32_t id, Vec2* pos) {
    for (const RobotSnapshot& r : k.robots) {
      if (r.team != k.team || r.id != id) continue;
      *pos = r.pos_m;
      const double xa = a * r.pos_m.x();
      return xa > 0.0 && xa > ball_a && xa > line_a;
    }
    return false;
  };
  Json j = header(k.t_s, "pass");
  j["team"] = team_name(k.team);
  j["robot"] = k.robot;
  j["pos"] = xy(k.pos_m);
  j["speed"] = round_to(k.vel_mps.norm(), 1e4);
  j["intended"] = k.intent == KickIntent::kPass;
  if (k.target_robot) j["target_robot"] = *k.target_robot;
  j["outcome"] = outcome;
  j["t_end"] = t_json(t_s);
  j["end_pos"] = xy(pos_m);
  if (toucher) {
    j["by_team"] = team_name(toucher->team);
    j["by_robot"] = toucher->id;
  }
  j["offside_line_x"] = round_to(a * line_a, 1e4);
  const std::optional<uint32_t> judged = completed ? std::optional<uint32_t>(toucher->id) : k.target_robot;
  bool offside = false;
  if (judged) {
    Vec2 p = Vec2::Zero();
    const bool position = offside_position(*judged, &p);
    offside = position && completed;
    j["receiver"] = *judged;
    j["receiver_pos_at_kick"] = xy(p);
    j["receiver_offside_position"] = position;
  }
  j["receiver_offside"] = offside;
  if (smothered) j["smothered"] = true;
  if (offside) counts_.offside_passes += 1;
  push(k.t_s, j.dump());
}

void TruthRecorder::kicker_caught(TeamColor team, uint32_t robot) {
  if (pending_ && pending_->team == team && pending_->robot == robot) pending_caught_ = true;
}

void TruthRecorder::ball_step(double t_s, const Vec2& vel_mps, bool free) {
  if (!smothered_) return;
  if (t_s - smothered_->kick_t_s > kSmotherSettleS) {
    smothered_.reset();
    return;
  }
  if (!free) return;
  const Smothered s = *smothered_;
  smothered_.reset();
  // Stopped, sent back at the kicker or turned off it by the robot it met.
  if (vel_mps.dot(s.kick_vel_mps) <= kSmotherConeCos * vel_mps.norm() * s.kick_vel_mps.norm()) return;
  for (size_t i = s.kick_line; i < events_.size(); ++i) {
    if (events_[i].json.find("\"smothered\"") == std::string::npos) continue;
    Json line = Json::parse(events_[i].json);
    line.erase("smothered");
    events_[i].json = line.dump();
  }
}

void TruthRecorder::goal(double t_s, TeamColor scoring, TeamColor kicking, std::optional<uint32_t> bot,
                         const Vec2& pos_m, std::optional<Vec2> kick_pos_m) {
  if (pending_) resolve_kick(t_s, "goal", std::nullopt, pos_m);
  if (deflected_shot_ && deflected_shot_->team == scoring && kicking == scoring && bot == deflected_shot_->robot) {
    // The shot a defender deflected into its own goal scored.
    Json shot_line = Json::parse(events_[deflected_shot_->shot_line].json);
    if (shot_line.value("outcome", "") != "saved") counts_.shots_on_target += 1;
    shot_line["outcome"] = "goal";
    events_[deflected_shot_->shot_line].json = shot_line.dump();
  }
  deflected_shot_.reset();
  counts_.goals += 1;
  Json j = header(t_s, "goal");
  j["by_team"] = team_name(scoring);
  j["kicking_team"] = team_name(kicking);
  if (bot) j["kicking_bot"] = *bot;
  j["location"] = xy(pos_m);
  if (kick_pos_m) j["kick_location"] = xy(*kick_pos_m);
  push(t_s, j.dump());
  possession_ = TeamColor::kUnknown;
}

void TruthRecorder::ball_out(double t_s, bool goal_line, TeamColor last_touch, const Vec2& pos_m) {
  if (pending_) {
    // A shot out over the attacked goal line beside the goal went wide.
    const bool beside_goal =
        goal_line && pos_m.x() * pending_->attack_sign > 0.0 && std::abs(pos_m.y()) > 0.5 * goal_width_m_;
    const char* shot_outcome = beside_goal ? "wide" : "missed";
    resolve_kick(t_s, pending_attempt_ ? shot_outcome : "out", std::nullopt, pos_m);
  }
  counts_.ball_outs += 1;
  Json j = header(t_s, "ball_out");
  j["line"] = goal_line ? "goal" : "touch";
  j["last_touch_team"] = team_name(last_touch);
  j["pos"] = xy(pos_m);
  push(t_s, j.dump());
  possession_ = TeamColor::kUnknown;
}

void TruthRecorder::ball_stopped(double t_s, const Vec2& pos_m) {
  if (pending_) resolve_kick(t_s, pending_attempt_ ? "missed" : "stopped", std::nullopt, pos_m);
}

void TruthRecorder::play_stopped(double t_s, const Vec2& ball_pos_m) {
  ball_stopped(t_s, ball_pos_m);
  possession_ = TeamColor::kUnknown;
}

void TruthRecorder::referee_command(double t_s, Command command, uint32_t counter, Stage stage) {
  counts_.referee_commands += 1;
  Json j = header(t_s, "referee_command");
  j["command"] = std::string(to_string(command));
  j["counter"] = counter;
  j["stage"] = std::string(to_string(stage));
  push(t_s, j.dump());
}

void TruthRecorder::stage(double t_s, Stage stage) {
  Json j = header(t_s, "stage");
  j["stage"] = std::string(to_string(stage));
  push(t_s, j.dump());
}

void TruthRecorder::game_event(double t_s, const GameEvent& e) {
  Json j = header(t_s, "game_event");
  j["event"] = std::string(to_string(e.type));
  if (e.by_team != TeamColor::kUnknown) j["by_team"] = team_name(e.by_team);
  if (e.by_bot) j["by_bot"] = *e.by_bot;
  if (e.location_m) j["location"] = xy(*e.location_m);
  push(t_s, j.dump());
}

void TruthRecorder::timing(double t_s, double link_latency_s, double link_jitter_s, double link_loss,
                           double camera_delay_s) {
  Json j = header(t_s, "timing");
  j["link_latency_s"] = link_latency_s;
  j["link_jitter_s"] = link_jitter_s;
  j["link_loss"] = link_loss;
  j["camera_delay_s"] = camera_delay_s;
  push(t_s, j.dump());
}

std::string TruthRecorder::to_jsonl() const {
  std::vector<const Event*> order;
  order.reserve(events_.size());
  for (const Event& e : events_) order.push_back(&e);
  std::stable_sort(order.begin(), order.end(), [](const Event* a, const Event* b) { return a->t_s < b->t_s; });
  std::string out;
  for (const Event* e : order) {
    out += e->json;
    out += '\n';
  }
  return out;
}

Status write_file_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  const std::filesystem::path temp = target.parent_path() / ("." + target.filename().string() + ".tmp");
  {
    std::ofstream f(temp, std::ios::binary | std::ios::trunc);
    if (!f) return Error{path + ": cannot create file"};
    f.write(text.data(), static_cast<std::streamsize>(text.size()));
    f.flush();
    if (!f) {
      f.close();
      std::error_code ec;
      std::filesystem::remove(temp, ec);
      return Error{path + ": write failed"};
    }
  }
  std::error_code ec;
  std::filesystem::rename(temp, target, ec);
  if (ec) {
    std::filesystem::remove(temp, ec);
    return Error{path + ": cannot rename the temporary file into place"};
  }
  return Ok{};
}

}  // namespace kickscope::sim
