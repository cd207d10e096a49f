// The match loop: physics at a fixed step, firmware controllers, team AIs, referee, vision, logging and truth.
#include "kickscope/sim/match.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <string_view>

#include "kickscope/core/units.h"
#include "kickscope/firmware/robot_controller.h"
#include "kickscope/firmware/team_ai.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "kickscope/sim/firmware_io.h"
#include "kickscope/sim/game_controller.h"
#include "log_output.h"
#include "record_thread.h"

namespace kickscope::sim {

namespace {

constexpr double kKickerRechargeS = 0.3;
constexpr double kDribbleCaptureMps = 3.5;  // relative ball speed a spinning dribbler bar still catches
constexpr double kDribblerRestitution = 0.1;
constexpr double kDribbleLoseOmegaRadps = 10.0;
constexpr double kTouchMarginM = 0.002;
constexpr double kViewVelocityNoiseMps = 0.02;
constexpr double kNearSquaredM2 = 0.2 * 0.2;  // beyond this the ball cannot touch a robot (0.09 + 0.0215 + margin)
// Longest free-ball move per wall check (move_free_ball): a kicked ball (6.5 m/s plus the robot's speed) moves
// up to 4 cm in a 5 ms step, enough to cross a 2 cm goal frame.
constexpr double kMaxBallStepM = 0.02;
constexpr uint64_t kLinkStreamSalt = 0x6c696e6b2d726e67ULL;  // "link-rng": the link's stream from the seed

struct SimRobot {
  TeamColor team = TeamColor::kUnknown;
  uint32_t id = 0;
  RobotBody body;
  Sensors sensors;
  firmware::RobotController controller{firmware::ControllerConfig::match()};
  firmware::MotionCommand command;   ///< the latest the team AI sent (what telemetry records)
  firmware::MotionCommand received;  ///< the latest that arrived over the link (what the controller follows)
  /// Commands on the link, by arrival time (sim seconds); empty without a link model.
  std::deque<std::pair<double, firmware::MotionCommand>> in_flight;
  firmware::RobotIntent intent;
  firmware::ActuatorOutputs out;
  SensorReading reading;
  /// The IMU's acceleration readings since the last telemetry sample, each times its period (local frame, m/s):
  /// the telemetry sends their mean, so that its samples account for every velocity change between them.
  Vec2 accel_sum_mps = Vec2::Zero();
  double accel_time_s = 0.0;
  bool new_command = false;
  double kicker_ready_s = 0.0;
  bool ball_contact = false;
  /// In contact when another robot kicked: the kicked ball meets it anew (a truth touch; the referee's last
  /// touch is left as it was).
  bool truth_recontact = false;
};

struct RobotPose {
  Vec2 pos_m;
  double theta_rad;
  Vec2 vel_mps;
  double omega_radps;
};

struct Snapshot {
  Vec2 ball_pos_m;
  Vec2 ball_vel_mps;
  std::vector<RobotPose> robots;
};

using detail::ends_with;

firmware::GameSituation situation_for(Command c, TeamColor team, bool in_play, bool* normal_start) {
  using firmware::GameSituation;
  *normal_start = false;
  const TeamColor for_team = command_team(c);
  const bool ours = for_team == team;
  switch (c) {
    case Command::kHalt:
    case Command::kTimeoutYellow:
    case Command::kTimeoutBlue:
      return GameSituation::kHalt;
    case Command::kStop:
    case Command::kGoalYellow:
    case Command::kGoalBlue:
      return GameSituation::kStop;
    case Command::kPrepareKickoffYellow:
    case Command::kPrepareKickoffBlue:
      return ours ? GameSituation::kOurKickoff : GameSituation::kTheirKickoff;
    case Command::kPreparePenaltyYellow:
    case Command::kPreparePenaltyBlue:
      return ours ? GameSituation::kOurPenalty : GameSituation::kTheirPenalty;
    case Command::kDirectFreeYellow:
    case Command::kDirectFreeBlue:
    case Command::kIndirectFreeYellow:
    case Command::kIndirectFreeBlue:
      if (in_play) return GameSituation::kRunning;
      return ours ? GameSituation::kOurFreeKick : GameSituation::kTheirFreeKick;
    case Command::kBallPlacementYellow:
    case Command::kBallPlacementBlue:
      return ours ? GameSituation::kOurBallPlacement : GameSituation::kTheirBallPlacement;
    case Command::kNormalStart:
    case Command::kForceStart:
      break;
  }
  return GameSituation::kRunning;
}

KickIntent intent_of(firmware::Action a) {
  switch (a) {
    case firmware::Action::kPass:
      return KickIntent::kPass;
    case firmware::Action::kShoot:
      return KickIntent::kShot;
    case firmware::Action::kClear:
      return KickIntent::kClear;
    default:
      return KickIntent::kOther;
  }
}

RobotStatus status_of(uint8_t bits) {
  if (bits & firmware::kStatusNoLink) return RobotStatus::kNoAiLink;
  if (bits & firmware::kStatusLowBattery) return RobotStatus::kLowBattery;
  return RobotStatus::kOk;
}

/// Closest point of the robot hull (circle of radius `radius` cut by the flat front at x = `front`) to the
/// local point p; returns the outward normal and the signed distance (negative inside).
double hull_distance(const Vec2& p, double radius, double front, Vec2* normal) {
  const double w = std::sqrt(std::max(0.0, radius * radius - front * front));
  const double n = p.norm();
  if (p.x() >= front - 1e-9 && std::abs(p.y()) <= w) {
    *normal = Vec2(1.0, 0.0);
    return p.x() - front;
  }
  if (n < 1e-9) {
    *normal = Vec2(1.0, 0.0);
    return -radius;
  }
  Vec2 q = p * (radius / n);
  if (q.x() > front) q = Vec2(front, p.y() >= 0 ? w : -w);
  const Vec2 d = p - q;
  const double dist = d.norm();
  if (n < radius && p.x() < front) {
    *normal = p / n;
    return n - radius;
  }
  *normal = dist > 1e-9 ? Vec2(d / dist) : Vec2(p / n);
  return dist;
}

std::vector<Vec2> formation(const FieldGeometry& f, int n, int side) {
  std::vector<Vec2> pos;
  const double s = static_cast<double>(side);
  pos.push_back(Vec2(s * (f.half_length() - 0.25), 0.0));
  const int rows = std::max(1, (n - 1 + 2) / 3);
  const double spacing = std::min(1.0, f.width_m / (rows + 1));
  for (int k = 1; k < n; ++k) {
    const int col = (k - 1) % 3;
    const int row = (k - 1) / 3;
    const double x = s * (0.6 + col * (f.half_length() - 1.2) / 3.0);
    const double y = (row - 0.5 * (rows - 1)) * spacing + (col == 1 ? 0.3 : -0.3);
    pos.push_back(Vec2(x, y));
  }
  return pos;
}

}  // namespace

Status validate(const SimConfig& c) {
  if (c.division != 'A' && c.division != 'B') {
    return Error{std::string("division: must be A or B, got '") + c.division + "'"};
  }
  if (c.players_per_team < 1 || c.players_per_team > 11) {
    return Error{"players: must be between 1 and 11, got " + std::to_string(c.players_per_team)};
  }
  if (Status s = detail::validate_match_output(c.duration_s, c.out_path, c.noise); !s.ok()) return s;
  if (!(c.physics_hz >= 200.0)) return Error{"physics-hz: must be at least 200"};
  if (!(c.telemetry_hz >= 0.0 && c.telemetry_hz <= c.physics_hz)) {
    return Error{"telemetry-hz: must be between 0 (none) and the physics rate"};
  }
  if (c.control_divider < 1 || c.control_divider > 4) return Error{"control-divider: must be between 1 and 4"};
  if (!(c.link_latency_s >= 0.0 && c.link_latency_s <= 1.0)) {
    return Error{"link-latency-ms: must be between 0 and 1000"};
  }
  if (!(c.link_jitter_s >= 0.0 && c.link_jitter_s <= 1.0)) return Error{"link-jitter-ms: must be between 0 and 1000"};
  if (!(c.link_loss >= 0.0 && c.link_loss < 1.0)) return Error{"link-loss: must be at least 0 and less than 1"};
  return Ok{};
}

std::string truth_path_for(const std::string& log_path) {
  std::string base = log_path;
  if (ends_with(base, ".gz")) base.resize(base.size() - 3);
  if (ends_with(base, ".log")) base.resize(base.size() - 4);
  return base + ".truth.jsonl";
}

SimConfig demo_config(const std::string& out_path) {
  SimConfig c;
  c.division = 'B';
  c.players_per_team = 6;
  c.seed = 10;
  c.duration_s = 300.0;
  c.out_path = out_path;
  return c;
}

namespace {

GameControllerConfig game_controller_config(const SimConfig& cfg, const FieldGeometry& field) {
  GameControllerConfig gcc;
  gcc.field = field;
  gcc.start_t_s = kSimEpochUnixS;
  gcc.half_duration_s = 0.5 * cfg.duration_s;
  gcc.half_time_break_s = cfg.half_time_break_s;
  gcc.yellow_name = cfg.yellow_name;
  gcc.blue_name = cfg.blue_name;
  gcc.ball_radius_m = cfg.ball.radius_m;
  return gcc;
}

std::vector<WallSegment> goal_walls_of(const std::vector<WallSegment>& walls) {
  std::vector<WallSegment> goal_walls;
  for (const WallSegment& w : walls) {
    if (w.half_thickness_m > 0.0) goal_walls.push_back(w);
  }
  return goal_walls;
}

/// Both teams in their formations, yellow first, each facing the other half.
std::vector<SimRobot> starting_robots(const SimConfig& cfg, const FieldGeometry& field, const GameController& gc) {
  std::vector<SimRobot> robots;
  for (TeamColor team : {TeamColor::kYellow, TeamColor::kBlue}) {
    const int side = gc.defended_side(team);
    const std::vector<Vec2> spots = formation(field, cfg.players_per_team, side);
    for (int k = 0; k < cfg.players_per_team; ++k) {
      SimRobot r;
      r.team = team;
      r.id = static_cast<uint32_t>(k);
      r.body.set_pose(spots[k], side > 0 ? kPi : 0.0);
      robots.push_back(std::move(r));
    }
  }
  return robots;
}

/// A team AI seeded from `master` (one draw).
firmware::TeamAi make_team_ai(const SimConfig& cfg, Rng& master) {
  firmware::TeamAiConfig ac;
  ac.seed = static_cast<uint32_t>(master.next_u64() >> 32) | 1u;
  ac.robot_radius_m = static_cast<float>(cfg.robot.radius_m);
  ac.ball_radius_m = static_cast<float>(cfg.ball.radius_m);
  ac.dribbler_front_m = static_cast<float>(cfg.robot.center_to_dribbler_m);
  ac.ball_decel_mps2 = static_cast<float>(cfg.ball.acc_roll_mps2);
  return firmware::TeamAi(ac);
}

std::vector<double> first_frame_times(const std::vector<Camera>& cameras) {
  std::vector<double> next_frame_s(cameras.size());
  for (size_t i = 0; i < cameras.size(); ++i) next_frame_s[i] = cameras[i].offset_s;
  return next_frame_s;
}

/// The state of one simulated SSL match between physics steps. run_match calls the steps in the order of the
/// members below: referee, team AIs, robots, ball, outputs. The random streams are drawn in a fixed order (the
/// member order), so a seed gives the same match.
struct SslMatch {
  explicit SslMatch(const SimConfig& config)
      : cfg(config),
        field(cfg.division == 'A' ? ssl_2024::division_a() : ssl_2024::division_b()),
        master(cfg.seed),
        vision_rng(master.split()),
        sensor_rng(master.split()),
        view_rng(master.split()),
        link_rng(cfg.seed ^ kLinkStreamSalt),
        link_model(cfg.link_latency_s > 0.0 || cfg.link_jitter_s > 0.0 || cfg.link_loss > 0.0),
        dt(1.0 / cfg.physics_hz),
        control_dt(dt * cfg.control_divider),
        geometry(firmware::ControllerConfig::match().geometry),
        drive(make_drive(geometry, cfg.robot)),
        walls(field_walls(field)),
        goal_walls(goal_walls_of(walls)),
        ball_r(cfg.ball.radius_m),
        robot_r(cfg.robot.radius_m),
        front(cfg.robot.center_to_dribbler_m),
        gc(game_controller_config(cfg, field)),
        robots(starting_robots(cfg, field, gc)),
        yellow_ai(make_team_ai(cfg, master)),
        blue_ai(make_team_ai(cfg, master)),
        cameras(make_cameras(field, cfg.camera_overlap_m)),
        next_frame_s(first_frame_times(cameras)),
        geometry_msg(geometry_packet(field, cameras, cfg.ball)),
        truth(field.half_length(), field.goal_width_m),
        view_delay_ticks(static_cast<size_t>(std::max(0L, std::lround(cfg.ai_view_delay_s * cfg.ai_hz)))),
        network_ns(s_to_ns(cfg.network_delay_s)),
        max_sim_s(cfg.duration_s + cfg.half_time_break_s + 120.0),
        views(robots.size()) {}

  void referee(double t_unix);
  void record_notes();
  void run_team_ais(double sim_t);
  const Snapshot& delayed_snapshot();
  firmware::WorldView world_view(TeamColor team, double sim_t, const control::Vec2f& view_ball_pos,
                                 const control::Vec2f& view_ball_vel) const;
  void take_commands(double sim_t, TeamColor team, const firmware::TeamCommands& cmds);
  void deliver_commands(double sim_t);
  void step_robots(int64_t step, double sim_t);
  void separate_robots();
  void step_ball(double sim_t, double t_unix);
  void ball_meets_robot(size_t i, double sim_t, double t_unix);
  void kick(SimRobot& r, double sim_t, double t_unix);
  KickInfo kick_info(const SimRobot& r, const Vec2& vel, double vz, double t_unix) const;
  void note_touch(SimRobot& r, double t_unix);
  void write_outputs(double sim_t, double t_unix, int64_t now_ns);
  void write_telemetry(double sim_t, double t_unix, int64_t now_ns);
  void write_tracker(double t_unix, int64_t now_ns);
  /// All robots drain alike over the longest possible match.
  double battery_v(double sim_t) const { return 16.4 - 0.8 * sim_t / max_sim_s; }

  const SimConfig& cfg;
  const FieldGeometry field;
  Rng master;
  Rng vision_rng;
  Rng sensor_rng;
  Rng view_rng;
  Rng link_rng;  ///< the link's delays and losses: not split from master, which would move the other streams
  const bool link_model;
  const double dt;
  const double control_dt;
  const control::WheelGeometry geometry;
  const DriveModel drive;
  const std::vector<WallSegment> walls;
  const std::vector<WallSegment> goal_walls;
  const double ball_r;
  const double robot_r;
  const double front;
  GameController gc;
  std::vector<SimRobot> robots;
  firmware::TeamAi yellow_ai;
  firmware::TeamAi blue_ai;
  /// The cameras and vision_rng are the record thread's once the match runs: the camera frames and the tracker
  /// noise are made there, in the order they were pushed (the order of the draws).
  std::vector<Camera> cameras;
  std::vector<double> next_frame_s;
  const GeometryPacket geometry_msg;
  TruthRecorder truth;
  BallState ball;
  int held_by = -1;
  GameInput gin;
  bool kickoff_pending = false;
  TeamColor kickoff_team = TeamColor::kUnknown;
  std::deque<Snapshot> snapshots;
  const size_t view_delay_ticks;
  double next_ai_s = 0.0;
  double next_referee_s = 0.0;
  double next_geometry_s = 0.0;
  double next_telemetry_s = 0.0;
  double next_tracker_s = 0.0;
  uint32_t tracker_frame = 0;
  const int64_t network_ns;
  const double max_sim_s;
  detail::RecordThread* records = nullptr;  ///< makes, encodes, orders and writes the log on a thread of its own
  std::vector<firmware::RobotView> views;
};

// Referee.
void SslMatch::referee(double t_unix) {
  gin.ball_pos_m = ball.pos_m;
  gin.ball_vel_mps = ball.vel_mps;
  gin.ball_z_m = ball.z_m;
  gin.ball_held = held_by >= 0;
  const GameAction action = gc.update(t_unix, gin);
  if (action.teleport_ball_m) {
    ball = BallState{};
    ball.pos_m = *action.teleport_ball_m;
    held_by = -1;
  }
  record_notes();
  {
    const Command c = gc.command();
    truth.set_live(c == Command::kNormalStart || c == Command::kForceStart || c == Command::kDirectFreeYellow ||
                   c == Command::kDirectFreeBlue || c == Command::kIndirectFreeYellow ||
                   c == Command::kIndirectFreeBlue);
  }
  // The kick-off has been taken once the ball left the centre spot.
  if (kickoff_pending && gc.command() == Command::kNormalStart && ball.pos_m.norm() > 0.05) {
    kickoff_pending = false;
  }
}

/// The game controller's notes into the truth; remembers which team a prepared kick-off is for.
void SslMatch::record_notes() {
  for (const GameNote& n : gc.take_notes()) {
    if (n.stage) truth.stage(n.t_s, *n.stage);
    if (n.event) {
      const GameEvent& e = *n.event;
      truth.game_event(n.t_s, e);
      if (e.type == GameEventType::kGoal) {
        truth.goal(n.t_s, e.by_team, e.kicking_team.value_or(TeamColor::kUnknown), e.by_bot,
                   e.location_m.value_or(ball.pos_m), e.kick_location_m);
      } else if (e.type == GameEventType::kBallLeftFieldGoalLine || e.type == GameEventType::kBallLeftFieldTouchLine) {
        truth.ball_out(n.t_s, e.type == GameEventType::kBallLeftFieldGoalLine, e.by_team,
                       e.location_m.value_or(ball.pos_m));
      }
    }
    if (n.command) {
      truth.referee_command(n.t_s, *n.command, gc.packet(n.t_s).command_counter, gc.stage());
      const Command c = *n.command;
      if (c == Command::kStop || c == Command::kHalt) truth.play_stopped(n.t_s, ball.pos_m);
      if (c == Command::kPrepareKickoffYellow || c == Command::kPrepareKickoffBlue) {
        kickoff_pending = true;
        kickoff_team = command_team(c);
      } else if (c != Command::kNormalStart) {
        kickoff_pending = false;
      }
    }
  }
}

// Team AIs on the delayed, noisy view.
void SslMatch::run_team_ais(double sim_t) {
  if (sim_t < next_ai_s) return;
  next_ai_s += 1.0 / cfg.ai_hz;
  const Snapshot& view = delayed_snapshot();
  const double ps = cfg.noise.position_sigma_m;
  // Both teams see the same vision (as in SSL): one noisy copy of the delayed state.
  for (size_t i = 0; i < robots.size(); ++i) {
    const RobotPose& p = view.robots[i];
    firmware::RobotView& rv = views[i];
    rv.id = static_cast<int>(robots[i].id);
    rv.pos_m = to_f(Vec2(view_rng.normal(p.pos_m.x(), ps), view_rng.normal(p.pos_m.y(), ps)));
    rv.orientation_rad = static_cast<float>(wrap_angle(view_rng.normal(p.theta_rad, cfg.noise.orientation_sigma_rad)));
    rv.vel_mps = to_f(Vec2(view_rng.normal(p.vel_mps.x(), kViewVelocityNoiseMps),
                           view_rng.normal(p.vel_mps.y(), kViewVelocityNoiseMps)));
    rv.omega_radps = static_cast<float>(p.omega_radps);
  }
  const control::Vec2f view_ball_pos =
      to_f(Vec2(view_rng.normal(view.ball_pos_m.x(), ps), view_rng.normal(view.ball_pos_m.y(), ps)));
  const control::Vec2f view_ball_vel = to_f(Vec2(view_rng.normal(view.ball_vel_mps.x(), kViewVelocityNoiseMps),
                                                 view_rng.normal(view.ball_vel_mps.y(), kViewVelocityNoiseMps)));
  for (TeamColor team : {TeamColor::kYellow, TeamColor::kBlue}) {
    const firmware::WorldView w = world_view(team, sim_t, view_ball_pos, view_ball_vel);
    firmware::TeamAi& ai = team == TeamColor::kYellow ? yellow_ai : blue_ai;
    take_commands(sim_t, team, ai.tick(w));
  }
}

/// Stores the state of now and returns the one the AIs see: view_delay_ticks AI frames old (the oldest kept).
const Snapshot& SslMatch::delayed_snapshot() {
  Snapshot now;
  if (snapshots.size() > view_delay_ticks) {  // the oldest leaves now: its storage is reused
    now = std::move(snapshots.front());
    snapshots.pop_front();
    now.robots.clear();
  }
  now.ball_pos_m = ball.pos_m;
  now.ball_vel_mps = ball.vel_mps;
  for (const SimRobot& r : robots) {
    now.robots.push_back(RobotPose{r.body.pos_m, r.body.theta_rad, r.body.vel_mps, r.body.omega_radps});
  }
  snapshots.push_back(std::move(now));  // (at most view_delay_ticks + 1 are kept)
  return snapshots.front();
}

/// What `team`'s AI is told this frame: the noisy robot views, the ball, the field and the referee situation.
firmware::WorldView SslMatch::world_view(TeamColor team, double sim_t, const control::Vec2f& view_ball_pos,
                                         const control::Vec2f& view_ball_vel) const {
  firmware::WorldView w;
  w.t_s = static_cast<float>(sim_t);
  for (size_t i = 0; i < robots.size(); ++i) {
    if (robots[i].team == team) {
      w.own[static_cast<size_t>(w.num_own++)] = views[i];
    } else {
      w.opponents[static_cast<size_t>(w.num_opponents++)] = views[i];
    }
  }
  w.ball_pos_m = view_ball_pos;
  w.ball_vel_mps = view_ball_vel;
  w.field_half_length_m = static_cast<float>(field.half_length());
  w.field_half_width_m = static_cast<float>(field.half_width());
  w.goal_width_m = static_cast<float>(field.goal_width_m);
  w.defense_depth_m = static_cast<float>(field.defense_depth_m);
  w.defense_width_m = static_cast<float>(field.defense_width_m);
  w.attack_sign = -gc.defended_side(team);
  bool normal_start = false;
  w.situation = situation_for(gc.command(), team, gc.ball_in_play(), &normal_start);
  if (kickoff_pending && gc.command() == Command::kNormalStart) {
    // The kick-off is being taken: the prepare command named the team that kicks.
    w.situation = kickoff_team == team ? firmware::GameSituation::kOurKickoff : firmware::GameSituation::kTheirKickoff;
    normal_start = true;
  }
  w.normal_start = normal_start;
  if (gc.designated_position()) w.placement_pos_m = to_f(*gc.designated_position());
  w.goalkeeper_id = static_cast<int>(gc.team(team).goalkeeper);
  return w;
}

/// The AI's intents to `team`'s robots, in the order the world view listed them (sent over the link).
void SslMatch::take_commands(double sim_t, TeamColor team, const firmware::TeamCommands& cmds) {
  int k = 0;
  for (SimRobot& r : robots) {
    if (r.team != team) continue;
    if (k < cmds.count) {
      r.intent = cmds.intents[static_cast<size_t>(k)];
      r.command = r.intent.command;
      if (!link_model) {
        r.received = r.command;
        r.new_command = true;
      } else if (!(link_rng.uniform() < cfg.link_loss)) {
        const double arrival = sim_t + cfg.link_latency_s + cfg.link_jitter_s * link_rng.uniform();
        const auto at = std::upper_bound(r.in_flight.begin(), r.in_flight.end(), arrival,
                                         [](double t, const auto& c) { return t < c.first; });
        r.in_flight.insert(at, {arrival, r.command});
      }
    }
    ++k;
  }
}

/// The commands that have arrived by sim_t (within rounding of the step), in order of arrival.
void SslMatch::deliver_commands(double sim_t) {
  for (SimRobot& r : robots) {
    while (!r.in_flight.empty() && r.in_flight.front().first <= sim_t + 1e-9) {
      r.received = r.in_flight.front().second;
      r.new_command = true;
      r.in_flight.pop_front();
    }
  }
}

// Firmware control ticks and robot dynamics.
void SslMatch::step_robots(int64_t step, double sim_t) {
  const bool control_tick = step % cfg.control_divider == 0;
  const double battery = battery_v(sim_t);
  if (link_model) deliver_commands(sim_t);
  for (SimRobot& r : robots) {
    if (!control_tick) {
      step_robot(r.body, drive, r.out.wheel_speed_radps, dt);
      continue;
    }
    r.reading = r.sensors.read(r.body, cfg.robot, geometry.num_wheels, control_dt, sensor_rng);
    r.accel_sum_mps += control_dt * Vec2(r.reading.accel_x_mps2, r.reading.accel_y_mps2);
    r.accel_time_s += control_dt;
    firmware::RobotSensors s;
    s.t_s = static_cast<float>(sim_t);
    s.wheel_speed_radps = r.reading.wheel_speed_radps;
    s.gyro_z_radps = r.reading.gyro_z_radps;
    s.accel_x_mps2 = r.reading.accel_x_mps2;
    s.accel_y_mps2 = r.reading.accel_y_mps2;
    s.battery_v = static_cast<float>(battery);
    s.link_ok = r.new_command;
    r.new_command = false;
    r.out = r.controller.tick(r.received, s, static_cast<float>(control_dt));
    step_robot(r.body, drive, r.out.wheel_speed_radps, dt);
  }
}

// Robot-robot and robot-wall contacts (inelastic).
void SslMatch::separate_robots() {
  const Rect inner = field.wall_area();
  for (size_t i = 0; i < robots.size(); ++i) {
    RobotBody& a = robots[i].body;
    for (size_t j = i + 1; j < robots.size(); ++j) {
      RobotBody& b = robots[j].body;
      const std::optional<Vec2> contact = separate_discs(a.pos_m, b.pos_m, robot_r);
      if (!contact) continue;
      const Vec2& n = *contact;
      const double vn = (b.vel_mps - a.vel_mps).dot(n);
      if (vn < 0.0) {
        a.vel_mps += 0.5 * vn * n;
        b.vel_mps -= 0.5 * vn * n;
      }
    }
    for (int axis = 0; axis < 2; ++axis) {
      const double lo = inner.min_m[axis] + robot_r;
      const double hi = inner.max_m[axis] - robot_r;
      if (a.pos_m[axis] < lo) {
        a.pos_m[axis] = lo;
        a.vel_mps[axis] = std::max(0.0, a.vel_mps[axis]);
      } else if (a.pos_m[axis] > hi) {
        a.pos_m[axis] = hi;
        a.vel_mps[axis] = std::min(0.0, a.vel_mps[axis]);
      }
    }
    const double goal_zone_x = field.half_length() - robot_r - 0.05;
    for (const WallSegment& w : goal_walls) {
      if (std::abs(a.pos_m.x()) < goal_zone_x) break;
      push_disc_out_of_wall(a.pos_m, a.vel_mps, robot_r, w);
    }
  }
}

// Ball: dribbler hold, free motion, kicks, robot contacts, walls.
void SslMatch::step_ball(double sim_t, double t_unix) {
  if (held_by >= 0) {
    SimRobot& h = robots[static_cast<size_t>(held_by)];
    if (h.out.dribbler_rpm <= 0.0f || std::abs(h.body.omega_radps) > kDribbleLoseOmegaRadps) {
      held_by = -1;
      restart_slide(ball);
    } else {
      ball.pos_m = dribbler_point(h.body, cfg.robot, ball_r);
      const Vec2 arm = ball.pos_m - h.body.pos_m;
      ball.vel_mps = h.body.vel_mps + h.body.omega_radps * Vec2(-arm.y(), arm.x());
      ball.z_m = 0.0;
      ball.vz_mps = 0.0;
    }
  }
  if (held_by < 0) move_free_ball(ball, cfg.ball, walls, field.goal_height_m, dt, kMaxBallStepM);
  for (size_t i = 0; i < robots.size(); ++i) ball_meets_robot(i, sim_t, t_unix);
  collide_ball_with_walls(ball, cfg.ball, walls, field.goal_height_m);
  if (held_by < 0 && ball.vel_mps.norm() < 0.05) truth.ball_stopped(t_unix, ball.pos_m);
  if (truth.settling_smothered()) {
    const bool touched =
        held_by >= 0 || std::any_of(robots.begin(), robots.end(), [](const SimRobot& r) { return r.ball_contact; });
    truth.ball_step(t_unix, ball.vel_mps, !touched);
  }
}

/// Robot i and the ball: a kick, a capture by the dribbler, or a collision with the hull; touches into the truth
/// and the referee's input.
void SslMatch::ball_meets_robot(size_t i, double sim_t, double t_unix) {
  SimRobot& r = robots[i];
  const bool holder = held_by == static_cast<int>(i);
  if (!holder && (ball.pos_m - r.body.pos_m).squaredNorm() > kNearSquaredM2) {
    r.ball_contact = false;
    r.truth_recontact = false;
    return;
  }
  const Vec2 rel = ball.pos_m - r.body.pos_m;
  const double cs = r.body.cos_theta;
  const double sn = r.body.sin_theta;
  const Vec2 local(cs * rel.x() + sn * rel.y(), -sn * rel.x() + cs * rel.y());
  const bool at_dribbler =
      holder || (!ball.airborne() && local.x() >= front + ball_r - 0.01 && local.x() <= front + ball_r + 0.02 &&
                 std::abs(local.y()) < 0.5 * cfg.robot.dribbler_width_m - 0.005);
  const Vec2 arm = ball.pos_m - r.body.pos_m;
  const Vec2 contact_vel = r.body.vel_mps + r.body.omega_radps * Vec2(-arm.y(), arm.x());
  if (at_dribbler && r.out.kick_speed_mps > 0.0f && sim_t >= r.kicker_ready_s) {
    kick(r, sim_t, t_unix);
    return;
  }
  if (holder) return;
  if (held_by < 0 && at_dribbler && r.out.dribbler_rpm > 0.0f &&
      (ball.vel_mps - contact_vel).norm() < kDribbleCaptureMps) {
    held_by = static_cast<int>(i);
    // Contact unbroken since its own kick (a lost contact is a touch, which resolves the kick): the dribbler
    // caught a kick slower than kDribbleCaptureMps before the ball left the kicker.
    if (r.ball_contact) truth.kicker_caught(r.team, r.id);
    if (!r.ball_contact) note_touch(r, t_unix);
    if (r.ball_contact && r.truth_recontact) truth.touch(t_unix, r.team, r.id, ball.pos_m);
    r.truth_recontact = false;
    r.ball_contact = true;
    return;
  }
  if (ball.z_m > 0.15) {  // flies over the robot
    r.ball_contact = false;
    r.truth_recontact = false;
    return;
  }
  Vec2 n_local;
  const double dist = hull_distance(local, robot_r, front, &n_local);
  const bool contact = dist < ball_r + kTouchMarginM;
  if (dist < ball_r) {
    if (held_by >= 0 && robots[static_cast<size_t>(held_by)].team != r.team) {
      held_by = -1;  // an opponent knocks the ball off the dribbler
    } else if (held_by >= 0) {
      r.ball_contact = contact;
      return;
    }
    const Vec2 n(cs * n_local.x() - sn * n_local.y(), sn * n_local.x() + cs * n_local.y());
    ball.pos_m += (ball_r - dist) * n;
    const double vn = (ball.vel_mps - contact_vel).dot(n);
    if (vn < 0.0) {
      // A spinning dribbler bar on the front face absorbs most of the impact.
      const bool damped = n_local.x() > 0.99 && r.out.dribbler_rpm > 0.0f;
      const double e = damped ? kDribblerRestitution : cfg.ball.robot_restitution;
      ball.vel_mps -= (1.0 + e) * vn * n;
      restart_slide(ball);
    }
  }
  if (contact && !r.ball_contact) note_touch(r, t_unix);
  if (contact && r.ball_contact && r.truth_recontact) truth.touch(t_unix, r.team, r.id, ball.pos_m);
  r.truth_recontact = false;
  r.ball_contact = contact;
}

/// Robot r kicks the ball at its dribbler (also when an opponent held it: the kick wins).
void SslMatch::kick(SimRobot& r, double sim_t, double t_unix) {
  double vz = 0.0;
  const Vec2 vel = kick_velocity(r.body, r.out.kick_speed_mps, r.out.chip, &vz);
  held_by = -1;
  ball.pos_m = dribbler_point(r.body, cfg.robot, ball_r);
  kick_ball(ball, vel, vz);
  r.kicker_ready_s = sim_t + kKickerRechargeS;
  r.ball_contact = true;
  // A robot already touching the ball meets the kicked ball anew: its contact is a touch (truth).
  for (SimRobot& o : robots) {
    if (&o != &r && o.ball_contact) o.truth_recontact = true;
  }
  r.truth_recontact = false;
  truth.kick(kick_info(r, vel, vz, t_unix));
  gin.last_touch_team = r.team;
  gin.last_touch_bot = r.id;
  gin.last_kick_team = r.team;
  gin.last_kick_bot = r.id;
  gin.last_kick_pos_m = ball.pos_m;
}

KickInfo SslMatch::kick_info(const SimRobot& r, const Vec2& vel, double vz, double t_unix) const {
  KickInfo k;
  k.t_s = t_unix;
  k.team = r.team;
  k.robot = r.id;
  k.pos_m = ball.pos_m;
  k.vel_mps = vel;
  k.vz_mps = vz;
  k.intent = intent_of(r.intent.action);
  if (k.intent == KickIntent::kPass && r.intent.target_robot_id >= 0) {
    k.target_robot = static_cast<uint32_t>(r.intent.target_robot_id);
  }
  if (r.intent.action != firmware::Action::kNone) {
    k.target_m = Vec2(r.intent.target_m.x(), r.intent.target_m.y());
  }
  k.attack_sign = -gc.defended_side(r.team);
  k.opponent_keeper = gc.team(other(r.team)).goalkeeper;
  for (const SimRobot& o : robots) k.robots.push_back(RobotSnapshot{o.team, o.id, o.body.pos_m});
  return k;
}

void SslMatch::note_touch(SimRobot& r, double t_unix) {
  truth.touch(t_unix, r.team, r.id, ball.pos_m);
  gin.last_touch_team = r.team;
  gin.last_touch_bot = r.id;
}

// Outputs: telemetry, camera frames, geometry, referee packets and the tracker, queued by receiver time.
void SslMatch::write_outputs(double sim_t, double t_unix, int64_t now_ns) {
  if (cfg.telemetry_hz > 0.0 && sim_t >= next_telemetry_s) write_telemetry(sim_t, t_unix, now_ns);
  std::shared_ptr<const std::vector<VisionRobot>> seen;  // this step's, for every camera that captures now
  for (size_t c = 0; c < cameras.size(); ++c) {
    if (sim_t < next_frame_s[c]) continue;
    next_frame_s[c] += 1.0 / cfg.vision_hz;
    if (!seen) {
      auto now = std::make_shared<std::vector<VisionRobot>>();
      now->reserve(robots.size());
      for (const SimRobot& r : robots) now->push_back(VisionRobot{r.team, r.id, r.body.pos_m, r.body.theta_rad});
      seen = std::move(now);
    }
    records->push(now_ns + s_to_ns(cfg.vision_processing_s) + network_ns, ssl_log::kVision2014,
                  detail::MakeVision([this, c, t_unix, at = ball, seen] {
                    VisionPacket p;
                    p.detection = detect(cameras[c], t_unix, cfg.vision_processing_s, at, *seen, cfg.noise, vision_rng);
                    return p;
                  }));
  }
  if (sim_t >= next_geometry_s) {
    next_geometry_s += 1.0;
    VisionPacket p;
    p.geometry = geometry_msg;
    records->push(now_ns + network_ns, ssl_log::kVision2014, ssl_log::encode_vision(p));
  }
  if (sim_t >= next_referee_s) {
    next_referee_s += 1.0 / cfg.referee_hz;
    records->push(now_ns + network_ns, ssl_log::kRefbox2013, gc.packet(t_unix));
  }
  if (cfg.tracker && sim_t >= next_tracker_s) write_tracker(t_unix, now_ns);
}

void SslMatch::write_telemetry(double sim_t, double t_unix, int64_t now_ns) {
  next_telemetry_s += 1.0 / cfg.telemetry_hz;
  const double battery = battery_v(sim_t);
  std::vector<RobotTelemetry> samples;
  samples.reserve(robots.size());
  for (SimRobot& r : robots) {
    RobotTelemetry s;
    s.t_s = t_unix;
    s.team = r.team;
    s.id = r.id;
    s.cmd_local_vel = Vec3(r.command.vx_mps, r.command.vy_mps, r.command.omega_radps);
    s.cmd_kick_speed_mps = r.command.kick_speed_mps;
    s.cmd_chip = r.command.chip;
    s.cmd_dribbler_rpm = r.command.dribbler_rpm;
    s.num_wheels = geometry.num_wheels;
    for (int w = 0; w < geometry.num_wheels; ++w) s.wheel_speed_radps[w] = r.reading.wheel_speed_radps[w];
    s.gyro_z_radps = r.reading.gyro_z_radps;
    // The mean acceleration since the previous sample (a sample of every reading would miss, or count twice,
    // the single-step impulses of collisions and the motors' steps between the samples).
    s.accel_local_mps2 = r.accel_time_s > 0.0 ? Vec2(r.accel_sum_mps / r.accel_time_s)
                                              : Vec2(r.reading.accel_x_mps2, r.reading.accel_y_mps2);
    r.accel_sum_mps = Vec2::Zero();
    r.accel_time_s = 0.0;
    const firmware::ControllerTelemetry& ct = r.controller.telemetry();
    s.est_local_vel = Vec3(ct.est_vx_mps, ct.est_vy_mps, ct.est_omega_radps);
    s.battery_v = battery;
    s.status = status_of(ct.status);
    samples.push_back(s);
  }
  records->push(now_ns + network_ns, ssl_log::kKickscopeTelemetry, std::move(samples));
}

void SslMatch::write_tracker(double t_unix, int64_t now_ns) {
  next_tracker_s += 1.0 / cfg.vision_hz;
  struct Truth {
    TeamColor team;
    uint32_t id;
    Vec2 pos_m;
    double theta_rad;
    Vec2 vel_mps;
    double omega_radps;
  };
  std::vector<Truth> now;
  now.reserve(robots.size());
  for (const SimRobot& r : robots) {
    now.push_back(Truth{r.team, r.id, r.body.pos_m, r.body.theta_rad, r.body.vel_mps, r.body.omega_radps});
  }
  const uint32_t frame = tracker_frame++;
  // The tracker's noise is drawn from vision_rng on the record thread, after the camera frames pushed before.
  records->push(now_ns + s_to_ns(0.01), ssl_log::kTracker2020,
                detail::MakeTracked([this, frame, t_unix, at = ball, now = std::move(now)] {
                  TrackedFrame f;
                  f.uuid = "kickscope-sim-" + std::to_string(cfg.seed);
                  f.source_name = "kickscope-sim";
                  f.frame_number = frame;
                  f.t_s = t_unix;
                  TrackedBall tb;
                  tb.pos_m =
                      Vec3(vision_rng.normal(at.pos_m.x(), 0.001), vision_rng.normal(at.pos_m.y(), 0.001), at.z_m);
                  tb.vel_mps = Vec3(at.vel_mps.x(), at.vel_mps.y(), at.vz_mps);
                  tb.visibility = 1.0;
                  f.balls.push_back(tb);
                  for (const Truth& r : now) {
                    TrackedRobot tr;
                    tr.team = r.team;
                    tr.id = r.id;
                    tr.pos_m = Vec2(vision_rng.normal(r.pos_m.x(), 0.001), vision_rng.normal(r.pos_m.y(), 0.001));
                    tr.orientation_rad = r.theta_rad;
                    tr.vel_mps = r.vel_mps;
                    tr.vel_angular_radps = r.omega_radps;
                    tr.visibility = 1.0;
                    f.robots.push_back(tr);
                  }
                  return f;
                }));
}

}  // namespace

Result<SimSummary> run_match(const SimConfig& cfg) {
  if (Status s = validate(cfg); !s.ok()) return s.error();
  auto writer_r = detail::create_match_log(cfg.out_path, cfg.gzip_level);
  if (!writer_r.ok()) return writer_r.error();
  ssl_log::LogWriter writer = std::move(writer_r).value();
  SslMatch m(cfg);
  detail::RecordThread records(writer);  // (joined before m, whose cameras and vision_rng it uses, is destroyed)
  m.records = &records;
  // Detections show the state after the physics step of their capture time: one step newer than the stamp.
  if (m.link_model) m.truth.timing(kSimEpochUnixS, cfg.link_latency_s, cfg.link_jitter_s, cfg.link_loss, -m.dt);

  const int64_t epoch_ns = static_cast<int64_t>(kSimEpochUnixS) * 1000000000LL;
  int64_t step = 0;
  double sim_t = 0.0;
  for (;; ++step) {
    sim_t = static_cast<double>(step) * m.dt;
    const double t_unix = kSimEpochUnixS + sim_t;
    const int64_t now_ns = epoch_ns + s_to_ns(sim_t);
    if (m.gc.finished() || sim_t > m.max_sim_s) break;
    m.referee(t_unix);
    m.run_team_ais(sim_t);
    m.step_robots(step, sim_t);
    m.separate_robots();
    m.step_ball(sim_t, t_unix);
    m.write_outputs(sim_t, t_unix, now_ns);
    if (Status s = records.flush_until(now_ns); !s.ok()) return s.error();
  }
  if (Status s = records.finish(); !s.ok()) return s.error();

  SimSummary summary;
  summary.records = writer.records_written();
  summary.log_bytes = writer.bytes_written();
  const std::string truth_path = truth_path_for(cfg.out_path);
  if (Status s = detail::finish_log_and_truth(writer, truth_path, m.truth.to_jsonl()); !s.ok()) return s.error();
  summary.yellow_score = m.gc.team(TeamColor::kYellow).score;
  summary.blue_score = m.gc.team(TeamColor::kBlue).score;
  summary.counts = m.truth.counts();
  summary.simulated_s = sim_t;
  summary.log_path = cfg.out_path;
  summary.truth_path = truth_path;
  return summary;
}

}  // namespace kickscope::sim
