// The RoboCupJunior match loop: physics at 400 Hz, the firmware at 100 Hz, referee, overhead vision, telemetry
// and the ground truth (see rcj_match.h).
#include "kickscope/sim/rcj_match.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <queue>
#include <string_view>

#include <nlohmann/json.hpp>

#include "kickscope/core/units.h"
#include "kickscope/firmware/rcj/brain.h"
#include "kickscope/importers/ssl_log.h"
#include "kickscope/importers/ssl_messages.h"
#include "log_output.h"

namespace kickscope::sim {

namespace {

using Json = nlohmann::ordered_json;

constexpr double kBatteryV = 11.1;            // 3-cell LiPo (seed 000)
constexpr double kDribblerMaxRpm = 1500.0;    // seed 000: 1500 rpm dribbler motor
constexpr double kVisionProcessingS = 0.005;  // capture -> sent
constexpr double kNetworkDelayS = 0.001;      // sent -> received

using detail::ends_with;
using detail::RecordQueue;

double round_to(double v, double inv) {
  return std::round(v * inv) / inv;
}
Json xy(const Vec2& p) {
  return Json::array({round_to(p.x(), 1e4), round_to(p.y(), 1e4)});
}
std::string team_name(TeamColor t) {
  return std::string(to_string(t));
}

/// A truth line of ours, merged with the TruthRecorder's lines by time.
struct ExtraLine {
  double t_s;
  std::string json;
};

std::string merge_truth(const std::string& recorder_jsonl, const std::vector<ExtraLine>& extra) {
  std::vector<ExtraLine> lines;
  size_t pos = 0;
  while (pos < recorder_jsonl.size()) {
    const size_t end = recorder_jsonl.find('\n', pos);
    std::string line = recorder_jsonl.substr(pos, end - pos);
    pos = end == std::string::npos ? recorder_jsonl.size() : end + 1;
    if (line.empty()) continue;
    const double t = nlohmann::json::parse(line).at("t").get<double>();
    lines.push_back({t, std::move(line)});
  }
  std::vector<ExtraLine> out;
  out.reserve(lines.size() + extra.size());
  std::merge(lines.begin(), lines.end(), extra.begin(), extra.end(), std::back_inserter(out),
             [](const ExtraLine& a, const ExtraLine& b) { return a.t_s < b.t_s; });
  std::string text;
  for (const ExtraLine& l : out) {
    text += l.json;
    text += '\n';
  }
  return text;
}

}  // namespace

Status validate(const RcjSimConfig& c) {
  if (c.robots_per_team < 1 || c.robots_per_team > 2) {
    return Error{"robots: must be 1 or 2, got " + std::to_string(c.robots_per_team)};
  }
  if (Status s = detail::validate_match_output(c.duration_s, c.out_path, c.vision); !s.ok()) return s;
  if (!(c.radio_byte_loss >= 0.0 && c.radio_byte_loss <= 1.0)) {
    return Error{"radio-loss: must be in [0, 1], got " + format_text("%g", c.radio_byte_loss)};
  }
  if (!(c.physics_hz >= 200.0)) return Error{"physics-hz: must be at least 200"};
  if (c.control_divider < 1 || c.control_divider > 8) return Error{"control-divider: must be between 1 and 8"};
  if (!(c.telemetry_hz > 0.0 && c.telemetry_hz <= c.physics_hz)) {
    return Error{"telemetry-hz: must be in (0, physics-hz]"};
  }
  return Ok{};
}

namespace {

RcjRefereeConfig rcj_referee_config(const RcjSimConfig& cfg, const FieldGeometry& field) {
  RcjRefereeConfig rc = cfg.referee;
  rc.field = field;
  rc.start_t_s = kSimEpochUnixS;
  rc.half_duration_s = 0.5 * cfg.duration_s;
  rc.half_time_break_s = cfg.half_time_break_s;
  rc.robot_radius_m = cfg.robot.geometry.radius_m;
  rc.ball_radius_m = cfg.ball.radius_m;
  rc.yellow_name = cfg.yellow_name;
  rc.blue_name = cfg.blue_name;
  return rc;
}

/// A truth line of a robot put back (out of bounds) or the ball moved (lack of progress): "t", "type", then the
/// fields `fill` adds.
template <class Fill>
ExtraLine extra_line(double t_unix, const char* type, Fill fill) {
  Json j;
  j["t"] = round_to(t_unix, 1e6);
  j["type"] = type;
  fill(j);
  return {t_unix, j.dump()};
}

/// The state of one simulated RoboCupJunior match between physics steps. run_rcj_match calls the steps in the
/// order of the members below: referee, firmware, physics, outputs. The random streams are drawn in a fixed order
/// (vision, radio, then one sensor seed per robot), so a seed gives the same match.
struct RcjMatch {
  explicit RcjMatch(const RcjSimConfig& config)
      : cfg(config),
        field(rcj_2024::soccer_field()),
        master(cfg.seed),
        vision_rng(master.split()),
        radio_rng(master.split()),
        dt(1.0 / cfg.physics_hz),
        control_dt(dt * cfg.control_divider),
        world(field, cfg.robot, cfg.ball),
        faces(rcj_sonar_faces(world.walls())),
        referee(rcj_referee_config(cfg, field)) {
    add_robots();
    n = world.robots().size();
    inbox.resize(n);
    cameras = make_cameras(field, cfg.camera_overlap_m);
    next_frame_s.resize(cameras.size());
    for (size_t i = 0; i < cameras.size(); ++i) next_frame_s[i] = cameras[i].offset_s;
    geometry_msg = geometry_packet(field, cameras, cfg.ball);
  }

  void add_robots();
  void referee_step(double t_unix);
  void record_notes();
  void firmware_step(double sim_t);
  firmware::rcj::Actuators brain_step(size_t i, double sim_t);
  void physics_step(double sim_t, double t_unix);
  KickInfo kick_info(size_t i, const Vec2& vel, double t_unix) const;
  void write_outputs(int64_t step, double sim_t, double t_unix, int64_t now_ns);
  void write_telemetry(double t_unix, int64_t now_ns);

  const RcjSimConfig& cfg;
  const FieldGeometry field;
  Rng master;
  Rng vision_rng;
  Rng radio_rng;
  const double dt;
  const double control_dt;
  RcjWorld world;
  const std::vector<SonarSegment> faces;
  RcjReferee referee;
  std::vector<firmware::rcj::Brain> brains;
  std::vector<RcjSensorModel> sensor_models;
  std::vector<int> teammate;  ///< index of the robot's teammate, -1 when it has none
  size_t n = 0;
  std::vector<std::vector<uint8_t>> inbox;  ///< radio bytes each robot receives at its next firmware tick
  std::vector<Camera> cameras;
  std::vector<double> next_frame_s;
  GeometryPacket geometry_msg;
  TruthRecorder truth{field.half_length()};
  std::vector<ExtraLine> extra;
  RecordQueue queue;
  RcjSimSummary summary;
  TeamColor last_touch_team = TeamColor::kUnknown;
  std::optional<uint32_t> last_touch_bot;
  std::optional<Vec2> last_kick_pos;
  const int64_t network_ns = s_to_ns(kNetworkDelayS);
  const double max_sim_s = cfg.duration_s + cfg.half_time_break_s + 600.0;
  const int64_t telemetry_every = std::max<int64_t>(1, std::llround(cfg.physics_hz / cfg.telemetry_hz));
  const int64_t referee_every = std::max<int64_t>(1, std::llround(cfg.physics_hz / cfg.referee_hz));
  std::vector<RobotTelemetry> samples;
  std::vector<VisionRobot> seen;
};

/// Yellow's robots, then blue's: robot 0 of a team starts as attacker, robot 1 as defender; each robot's sensor
/// model draws its seed from the master stream.
void RcjMatch::add_robots() {
  firmware::rcj::BrainConfig bc;
  bc.geometry = cfg.robot.geometry;
  bc.field_length_m = static_cast<float>(field.wall_area().max_m.x() - field.wall_area().min_m.x());
  bc.field_width_m = static_cast<float>(field.wall_area().max_m.y() - field.wall_area().min_m.y());
  bc.goal_width_m = static_cast<float>(field.goal_width_m);
  for (TeamColor team : {TeamColor::kYellow, TeamColor::kBlue}) {
    for (int k = 0; k < cfg.robots_per_team; ++k) {
      RcjRobot r;
      r.team = team;
      r.id = static_cast<uint32_t>(k);
      world.robots().push_back(r);
      bc.initial_role = k == 0 ? firmware::rcj::Role::kAttacker : firmware::rcj::Role::kDefender;
      brains.emplace_back(bc);
      sensor_models.emplace_back(cfg.sensors, master.next_u64());
      const int base = team == TeamColor::kYellow ? 0 : cfg.robots_per_team;
      teammate.push_back(cfg.robots_per_team == 2 ? base + (1 - k) : -1);
    }
  }
}

// Referee: kick-off positions, lack of progress, robots out of bounds, and its notes into the truth.
void RcjMatch::referee_step(double t_unix) {
  const RcjRefereeAction action = referee.update(t_unix, world.ball(), world.robots(), last_touch_team);
  if (action.kickoff_for) {
    for (size_t i = 0; i < n; ++i) {
      const RcjRobot& r = world.robots()[i];
      const int sign = referee.attack_sign(r.team);
      const Vec2 p = rcj_kickoff_position(sign, r.team == *action.kickoff_for, r.id);
      const double heading = sign > 0 ? 0.0 : kPi;
      world.place_robot(i, p, heading);
      brains[i].reset(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(wrap_angle(heading)));
    }
    world.place_ball(Vec2::Zero());
    last_touch_team = TeamColor::kUnknown;
    last_touch_bot.reset();
  }
  if (action.ball_to_m) {
    world.place_ball(*action.ball_to_m);
    extra.push_back(extra_line(t_unix, "lack_of_progress", [&](Json& j) {
      j["from"] = xy(*action.ball_from_m);
      j["to"] = xy(*action.ball_to_m);
    }));
    summary.lack_of_progress += 1;
  }
  for (const RcjRefereeAction::Move& m : action.out_of_bounds) {
    RcjRobot& r = world.robots()[m.robot];
    world.place_robot(m.robot, m.to_m, r.theta_rad);
    extra.push_back(extra_line(t_unix, "out_of_bounds", [&](Json& j) {
      j["team"] = team_name(r.team);
      j["robot"] = r.id;
      j["from"] = xy(m.from_m);
      j["to"] = xy(m.to_m);
    }));
    summary.out_of_bounds += 1;
  }
  record_notes();
  truth.set_live(referee.live());
}

void RcjMatch::record_notes() {
  for (const GameNote& note : referee.take_notes()) {
    if (note.stage) truth.stage(note.t_s, *note.stage);
    if (note.event) {
      truth.game_event(note.t_s, *note.event);
      if (note.event->type == GameEventType::kGoal) {
        truth.goal(note.t_s, note.event->by_team, note.event->kicking_team.value_or(TeamColor::kUnknown),
                   last_touch_bot, note.event->location_m.value_or(world.ball().pos_m), last_kick_pos);
      }
    }
    if (note.command) {
      truth.referee_command(note.t_s, *note.command, referee.packet(note.t_s).command_counter, referee.stage());
      if (*note.command == Command::kStop || *note.command == Command::kHalt) {
        truth.play_stopped(note.t_s, world.ball().pos_m);
      }
    }
  }
}

// Firmware ticks: sensors of the current world, radio bytes of the previous tick.
void RcjMatch::firmware_step(double sim_t) {
  std::vector<firmware::rcj::Actuators> outs(n);
  for (size_t i = 0; i < n; ++i) outs[i] = brain_step(i, sim_t);
  for (size_t i = 0; i < n; ++i) {
    world.robots()[i].command = outs[i];
    inbox[i].clear();
  }
  for (size_t i = 0; i < n; ++i) {
    if (teammate[i] < 0) continue;
    std::vector<uint8_t>& to = inbox[static_cast<size_t>(teammate[i])];
    const size_t len = std::min(outs[i].radio_tx_len, firmware::rcj::kRadioMaxBytes);
    for (size_t b = 0; b < len; ++b) {
      if (cfg.radio_byte_loss > 0.0 && radio_rng.chance(cfg.radio_byte_loss)) continue;
      to.push_back(outs[i].radio_tx[b]);
    }
  }
}

/// Robot i's firmware tick on its sensors and the radio bytes in its inbox.
firmware::rcj::Actuators RcjMatch::brain_step(size_t i, double sim_t) {
  firmware::rcj::Sensors s = sensor_models[i].read(world, i, faces, sim_t, control_dt);
  const size_t len = std::min(inbox[i].size(), firmware::rcj::kRadioMaxBytes);
  std::copy_n(inbox[i].begin(), len, s.radio_rx.begin());
  s.radio_rx_len = len;
  firmware::rcj::GameState game;
  game.playing = referee.playing(i);
  game.attack_sign = referee.attack_sign(world.robots()[i].team);
  game.robot_address = static_cast<uint8_t>(world.robots()[i].id + 1);
  game.teammate_address =
      static_cast<uint8_t>(teammate[i] >= 0 ? world.robots()[static_cast<size_t>(teammate[i])].id + 1 : 0);
  firmware::rcj::Actuators out = brains[i].step(s, game, static_cast<float>(control_dt));
  if (!game.playing) {
    // Robots not in play are held by hand (or their start button is off): nothing moves but the servo.
    const float tilt = out.camera_tilt_cmd_rad;
    const auto tx = out.radio_tx;
    const size_t tx_len = out.radio_tx_len;
    out = firmware::rcj::Actuators{};
    out.camera_tilt_cmd_rad = tilt;
    out.radio_tx = tx;
    out.radio_tx_len = tx_len;
  }
  return out;
}

// Physics, and its touches and kicks into the truth.
void RcjMatch::physics_step(double sim_t, double t_unix) {
  const RcjStepEvents events = world.step(sim_t, dt);
  for (const RcjStepEvents::Touch& touch : events.touches) {
    const RcjRobot& r = world.robots()[touch.robot];
    if (touch.kick) {
      truth.kick(kick_info(touch.robot, touch.ball_vel_mps, t_unix));
      last_kick_pos = world.ball().pos_m;
    } else {
      truth.touch(t_unix, r.team, r.id, world.ball().pos_m);
    }
    last_touch_team = r.team;
    last_touch_bot = r.id;
  }
  if (!world.holder() && world.ball().vel_mps.norm() < 0.05) truth.ball_stopped(t_unix, world.ball().pos_m);
}

KickInfo RcjMatch::kick_info(size_t i, const Vec2& vel, double t_unix) const {
  const RcjRobot& r = world.robots()[i];
  KickInfo k;
  k.t_s = t_unix;
  k.team = r.team;
  k.robot = r.id;
  k.pos_m = world.ball().pos_m;
  k.vel_mps = vel;
  k.attack_sign = referee.attack_sign(r.team);
  k.opponent_keeper = 1;  // the defender
  for (const RcjRobot& o : world.robots()) k.robots.push_back(RobotSnapshot{o.team, o.id, o.pos_m});
  return k;
}

// Outputs: telemetry and robot poses, camera frames, geometry and referee packets, queued by receiver time.
void RcjMatch::write_outputs(int64_t step, double sim_t, double t_unix, int64_t now_ns) {
  if (step % telemetry_every == 0) write_telemetry(t_unix, now_ns);
  seen.clear();
  for (size_t c = 0; c < cameras.size(); ++c) {
    if (sim_t < next_frame_s[c]) continue;
    next_frame_s[c] += 1.0 / cfg.vision_hz;
    if (seen.empty()) {
      for (const RcjRobot& r : world.robots()) seen.push_back(VisionRobot{r.team, r.id, r.pos_m, r.theta_rad});
    }
    VisionPacket p;
    p.detection = detect(cameras[c], t_unix, kVisionProcessingS, world.ball(), seen, cfg.vision, vision_rng);
    queue.push(now_ns + s_to_ns(kVisionProcessingS) + network_ns, ssl_log::kVision2014, ssl_log::encode_vision(p));
  }
  if (step % std::llround(cfg.physics_hz) == 0) {
    VisionPacket p;
    p.geometry = geometry_msg;
    queue.push(now_ns + network_ns, ssl_log::kVision2014, ssl_log::encode_vision(p));
  }
  if (step % referee_every == 0) {
    queue.push(now_ns + network_ns, ssl_log::kRefbox2013, ssl_log::encode_referee(referee.packet(t_unix)));
  }
}

/// Every robot's telemetry record, and its true pose as a truth line.
void RcjMatch::write_telemetry(double t_unix, int64_t now_ns) {
  samples.clear();
  Json poses = Json::array();
  for (size_t i = 0; i < n; ++i) {
    const RcjRobot& r = world.robots()[i];
    RobotTelemetry s;
    s.t_s = t_unix;
    s.team = r.team;
    s.id = r.id;
    std::array<double, firmware::rcj::kMotorCount> cmd_wheels{};
    for (size_t w = 0; w < cmd_wheels.size(); ++w) {
      cmd_wheels[w] =
          std::clamp(static_cast<double>(r.command.motor_duty[w]), -1.0, 1.0) * cfg.robot.geometry.max_wheel_speed_mps;
    }
    s.cmd_local_vel = rcj_body_velocity(cmd_wheels, cfg.robot.geometry.wheel_base_radius_m);
    s.cmd_kick_speed_mps = r.command.kick ? cfg.robot.kick_speed_mps : 0.0;
    s.cmd_dribbler_rpm = kDribblerMaxRpm * static_cast<double>(r.command.dribbler_duty);
    s.num_wheels = firmware::rcj::kMotorCount;
    for (size_t w = 0; w < r.wheel_speed_mps.size(); ++w) {
      s.wheel_speed_radps[w] = r.wheel_speed_mps[w] / cfg.robot.geometry.wheel_radius_m;
    }
    s.battery_v = kBatteryV;
    s.status = RobotStatus::kOk;
    const firmware::rcj::Estimate& e = brains[i].estimate();
    if (e.pos_valid) s.est_pose = Vec3(e.x_m, e.y_m, e.heading_rad);
    samples.push_back(s);
    Json p;
    p["team"] = team_name(r.team);
    p["robot"] = r.id;
    p["pos"] = xy(r.pos_m);
    p["theta"] = round_to(r.theta_rad, 1e5);
    poses.push_back(p);
  }
  queue.push(now_ns + network_ns, ssl_log::kKickscopeTelemetry, ssl_log::encode_telemetry(samples));
  extra.push_back(extra_line(t_unix, "robot_poses", [&](Json& j) { j["robots"] = poses; }));
}

}  // namespace

Result<RcjSimSummary> run_rcj_match(const RcjSimConfig& cfg) {
  if (Status s = validate(cfg); !s.ok()) return s.error();
  auto writer_r = detail::create_match_log(cfg.out_path, cfg.gzip_level);
  if (!writer_r.ok()) return writer_r.error();
  ssl_log::LogWriter writer = std::move(writer_r).value();
  RcjMatch m(cfg);

  const int64_t epoch_ns = static_cast<int64_t>(kSimEpochUnixS) * 1000000000LL;
  int64_t step = 0;
  double sim_t = 0.0;
  for (;; ++step) {
    sim_t = static_cast<double>(step) * m.dt;
    const double t_unix = kSimEpochUnixS + sim_t;
    const int64_t now_ns = epoch_ns + s_to_ns(sim_t);
    if (m.referee.finished() || sim_t > m.max_sim_s) break;
    m.referee_step(t_unix);
    if (step % cfg.control_divider == 0) m.firmware_step(sim_t);
    m.physics_step(sim_t, t_unix);
    m.write_outputs(step, sim_t, t_unix, now_ns);
    if (Status s = m.queue.flush_until(now_ns, writer); !s.ok()) return s.error();
  }
  if (Status s = m.queue.flush_until(std::numeric_limits<int64_t>::max(), writer); !s.ok()) return s.error();

  RcjSimSummary& summary = m.summary;
  summary.records = writer.records_written();
  summary.log_bytes = writer.bytes_written();
  const std::string truth_path = truth_path_for(cfg.out_path);
  if (Status s = detail::finish_log_and_truth(writer, truth_path, merge_truth(m.truth.to_jsonl(), m.extra)); !s.ok())
    return s.error();
  summary.yellow_score = m.referee.team(TeamColor::kYellow).score;
  summary.blue_score = m.referee.team(TeamColor::kBlue).score;
  summary.counts = m.truth.counts();
  summary.simulated_s = sim_t;
  summary.log_path = cfg.out_path;
  summary.truth_path = truth_path;
  return summary;
}

}  // namespace kickscope::sim
