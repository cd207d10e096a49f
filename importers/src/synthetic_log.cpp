// Synthetic SSL log generator (see synthetic_log.h).
#include "kickscope/importers/synthetic_log.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kickscope/core/referee.h"
#include "kickscope/core/units.h"
#include "kickscope/core/world.h"
#include "kickscope/importers/ssl_messages.h"

namespace kickscope::ssl_log {

namespace {

// splitmix64: small, fast, and the same on every platform.
struct Rng {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double normal() {
    const double u1 = std::max(uniform(), 1e-300);
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }
};

struct Body {
  TeamColor team;
  uint32_t id;
  Vec2 centre;  // Lissajous centre
  Vec2 amp;
  Vec2 freq;
  double phase;
  Vec2 pos(double t) const {
    return centre + Vec2(amp.x() * std::sin(freq.x() * t + phase), amp.y() * std::sin(freq.y() * t + 2 * phase));
  }
  Vec2 vel(double t) const {
    return Vec2(amp.x() * freq.x() * std::cos(freq.x() * t + phase),
                amp.y() * freq.y() * std::cos(freq.y() * t + 2 * phase));
  }
};

std::vector<Body> synthetic_robots(const SyntheticLogOptions& o, double hl, double hw, Rng& rng) {
  std::vector<Body> robots;
  for (TeamColor team : {TeamColor::kYellow, TeamColor::kBlue}) {
    for (int i = 0; i < o.robots_per_team; ++i) {
      const double side = team == TeamColor::kYellow ? -1.0 : 1.0;
      robots.push_back(Body{team, static_cast<uint32_t>(i),
                            Vec2(side * hl * (0.15 + 0.7 * rng.uniform()), hw * (1.6 * rng.uniform() - 0.8)),
                            Vec2(0.3 + 0.8 * rng.uniform(), 0.3 + 0.8 * rng.uniform()),
                            Vec2(0.2 + 0.5 * rng.uniform(), 0.2 + 0.5 * rng.uniform()), 6.28 * rng.uniform()});
    }
  }
  return robots;
}

GeometryPacket synthetic_geometry(const FieldGeometry& field, int cameras) {
  const double hl = field.half_length();
  const double hw = field.half_width();
  GeometryPacket geometry;
  geometry.field = field;
  geometry.lines = {{"TopTouchLine", Vec2(-hl, hw), Vec2(hl, hw), 0.01, 2},
                    {"BottomTouchLine", Vec2(-hl, -hw), Vec2(hl, -hw), 0.01, 3},
                    {"LeftGoalLine", Vec2(-hl, -hw), Vec2(-hl, hw), 0.01, 4},
                    {"RightGoalLine", Vec2(hl, -hw), Vec2(hl, hw), 0.01, 5},
                    {"HalfwayLine", Vec2(0, -hw), Vec2(0, hw), 0.01, 6}};
  geometry.arcs = {{"CenterCircle", Vec2::Zero(), 0.5, 0.0, 2 * kPi, 0.01, 1}};
  for (int c = 0; c < cameras; ++c) {
    CameraCalibration cal;
    cal.camera_id = static_cast<uint32_t>(c);
    cal.focal_length = 700;
    cal.principal_point_x = 390;
    cal.principal_point_y = 290;
    cal.q0 = 1.0;
    cal.t_m = Vec3(0, 0, 4.0);
    cal.pixel_image_width = 780;
    cal.pixel_image_height = 580;
    geometry.calibrations.push_back(cal);
  }
  geometry.ball_model = BallModel{-2.79, -0.33, 0.7};
  return geometry;
}

/// The generator's state between records: the bodies, the time of each source's next record (counters over rates,
/// no accumulated rounding: the n-th frame is at n / rate) and the referee's state. write_synthetic_log writes
/// whichever record comes next.
class SyntheticLog {
 public:
  SyntheticLog(const SyntheticLogOptions& o, LogWriter& writer)
      : o_(o),
        writer_(writer),
        rng_{o.seed},
        field_(o.cameras >= 4 ? ssl_2024::division_a() : ssl_2024::division_b()),
        hl_(field_.half_length()),
        hw_(field_.half_width()),
        robots_(synthetic_robots(o, hl_, hw_, rng_)),
        ball_{TeamColor::kUnknown, 0, Vec2::Zero(), Vec2(0.8 * hl_, 0.8 * hw_), Vec2(0.37, 0.23), 0.5},
        geometry_(synthetic_geometry(field_, o.cameras)),
        next_tracker_(o.tracker_hz > 0 ? 0.0 : 1e300),
        next_telemetry_(o.telemetry_hz > 0 ? 0.0 : 1e300),
        frame_numbers_(static_cast<size_t>(o.cameras), 1000) {
    ref_.yellow.name = "Synthetic Yellow";
    ref_.blue.name = "Synthetic Blue";
    ref_.yellow.timeouts = ref_.blue.timeouts = 4;
    ref_.yellow.timeout_time_s = ref_.blue.timeout_time_s = 300;
    ref_.source_identifier = "kickscope-synthetic";
    tf_.uuid = "kickscope-synthetic-tracker";
    tf_.source_name = "kickscope synthetic";
    tf_.capabilities = {3};
  }

  /// Writes every record before the end of the log, in time order.
  Status write_all() {
    for (;;) {
      const double t = std::min({next_cam_, next_tracker_, next_referee_, next_geometry_, next_telemetry_});
      if (t >= o_.duration_s) return Ok{};
      Status s = t == next_geometry_  ? write_geometry(t)
                 : t == next_cam_     ? write_cameras(t)
                 : t == next_tracker_ ? write_tracker(t)
                 : t == next_referee_ ? write_referee(t)
                                      : write_telemetry(t);
      if (!s) return s;
    }
  }

 private:
  Status write(double t_s, int32_t type, const std::string& payload) {
    return writer_.write(s_to_ns(o_.start_unix_s + t_s + 0.004), type, payload);
  }

  // Camera c covers x in [x0, x1] (with 0.4 m overlap) and, for 4 cameras, one y half.
  bool covers(int c, const Vec2& p) const {
    const double overlap = 0.2;
    if (o_.cameras == 1) return true;
    const bool right = o_.cameras >= 4 ? (c % 2 == 1) : (c == 1);
    const bool upper = c >= 2;
    const bool in_x = right ? p.x() >= -overlap : p.x() <= overlap;
    const bool in_y = o_.cameras < 4 || (upper ? p.y() >= -overlap : p.y() <= overlap);
    return in_x && in_y;
  }

  Status write_geometry(double t) {
    vp_.detection.reset();
    vp_.geometry = geometry_;
    vp_.source = 2;
    if (auto s = write(t, kVision2014, encode_vision(vp_)); !s) return s;
    next_geometry_ = static_cast<double>(++n_geometry_) * o_.geometry_period_s;
    return Ok{};
  }

  /// One frame of every camera, then the legacy and unknown records when they are due.
  Status write_cameras(double t) {
    vp_.geometry.reset();
    vp_.source.reset();
    for (int c = 0; c < o_.cameras; ++c) {
      const double tc = t + 0.0013 * c;  // cameras are not synchronised
      vp_.detection = detection(c, tc);
      if (auto s = write(tc, kVision2014, encode_vision(vp_)); !s) return s;
    }
    if (o_.legacy_vision && t >= next_legacy_) {
      VisionPacket legacy;
      legacy.geometry = geometry_;
      if (auto s = write(t, kVision2010, encode_vision(legacy, true)); !s) return s;
      next_legacy_ += 1.0;
    }
    if (o_.unknown_records && t >= next_unknown_) {
      const std::string blob(24, '\x42');
      if (auto s = write(t, 1002, blob); !s) return s;
      if (auto s = write(t, 1003, blob.substr(0, 9)); !s) return s;
      next_unknown_ += 0.5;
    }
    next_cam_ = static_cast<double>(++n_cam_) / o_.camera_hz;
    return Ok{};
  }

  /// Camera c's detections at tc: what it covers, 3 % of them missed, 3 mm of noise.
  DetectionFrame detection(int c, double tc) {
    DetectionFrame d;
    d.camera_id = static_cast<uint32_t>(c);
    d.frame_number = frame_numbers_[static_cast<size_t>(c)]++;
    d.t_capture_s = o_.start_unix_s + tc;
    d.t_sent_s = d.t_capture_s + 0.003;
    d.t_capture_camera_s = tc;
    const Vec2 bp = ball_.pos(tc);
    if (covers(c, bp) && rng_.uniform() > 0.03) {
      d.balls.push_back(BallDetection{0.9 + 0.1 * rng_.uniform(), bp + 0.003 * Vec2(rng_.normal(), rng_.normal()),
                                      std::nullopt, 80u, Vec2(390 + 60 * bp.x(), 290 + 60 * bp.y())});
    }
    for (const auto& r : robots_) {
      const Vec2 p = r.pos(tc);
      if (!covers(c, p) || rng_.uniform() < 0.03) continue;
      RobotDetection det;
      det.team = r.team;
      det.id = r.id;
      det.confidence = 0.95;
      det.pos_m = p + 0.003 * Vec2(rng_.normal(), rng_.normal());
      const Vec2 v = r.vel(tc);
      det.orientation_rad = std::atan2(v.y(), v.x()) + deg_to_rad(2.0) * rng_.normal();
      det.height_m = 0.15;
      det.pixel = Vec2(390 + 60 * p.x(), 290 + 60 * p.y());
      d.robots.push_back(det);
    }
    return d;
  }

  Status write_tracker(double t) {
    tf_.frame_number = tracker_frame_++;
    tf_.t_s = o_.start_unix_s + t;
    tf_.balls.assign(1, TrackedBall{Vec3(ball_.pos(t).x(), ball_.pos(t).y(), 0.0),
                                    Vec3(ball_.vel(t).x(), ball_.vel(t).y(), 0.0), 1.0});
    tf_.robots.clear();
    for (const auto& r : robots_) {
      const Vec2 v = r.vel(t);
      tf_.robots.push_back(TrackedRobot{r.team, r.id, r.pos(t), std::atan2(v.y(), v.x()), v, 0.0, 1.0});
    }
    if (auto s = write(t, kTracker2020, encode_tracker(tf_)); !s) return s;
    next_tracker_ = static_cast<double>(++n_tracker_) / o_.tracker_hz;
    return Ok{};
  }

  /// Every robot's telemetry at t: its true velocity in its own frame as command, with 2 % of it and 0.02 m/s of
  /// noise as the firmware's estimate (the noise from a generator of its own, so the other records do not change
  /// with the rate).
  Status write_telemetry(double t) {
    samples_.clear();
    for (const auto& r : robots_) {
      const Vec2 v = r.vel(t);
      const double heading = std::atan2(v.y(), v.x());
      const double c = std::cos(heading), s = std::sin(heading);
      const Vec2 local(c * v.x() + s * v.y(), -s * v.x() + c * v.y());
      RobotTelemetry m;
      m.t_s = o_.start_unix_s + t;
      m.team = r.team;
      m.id = r.id;
      m.cmd_local_vel = Vec3(local.x(), local.y(), 0.0);
      m.num_wheels = 4;
      for (size_t w = 0; w < 4; ++w) m.wheel_speed_radps[w] = local.x() / 0.027 + 0.1 * telemetry_rng_.normal();
      m.gyro_z_radps = 0.01 * telemetry_rng_.normal();
      m.accel_local_mps2 = Vec2(0.05 * telemetry_rng_.normal(), 0.05 * telemetry_rng_.normal());
      m.est_local_vel = Vec3(0.98 * local.x() + 0.02 * telemetry_rng_.normal(),
                             0.98 * local.y() + 0.02 * telemetry_rng_.normal(), 0.01 * telemetry_rng_.normal());
      m.battery_v = 16.0 - 1e-4 * t;
      samples_.push_back(m);
    }
    if (auto s = write(t, kKickscopeTelemetry, encoder_.telemetry(samples_)); !s) return s;
    next_telemetry_ = static_cast<double>(++n_telemetry_) / o_.telemetry_hz;
    return Ok{};
  }

  // Referee: HALT, STOP, kick-off, running; a goal for alternating teams every 20 s, with a GOAL event.
  Status write_referee(double t) {
    Command want = t < 1.0   ? Command::kHalt
                   : t < 2.0 ? Command::kStop
                   : t < 3.0 ? Command::kPrepareKickoffYellow
                             : Command::kNormalStart;
    const int goal_slot = static_cast<int>(t / 20.0);
    const double in_slot = t - 20.0 * goal_slot;
    ref_.game_events.clear();
    if (goal_slot >= 1 && in_slot < 3.0) {
      want = in_slot < 2.0 ? Command::kStop
                           : (goal_slot % 2 ? Command::kPrepareKickoffBlue : Command::kPrepareKickoffYellow);
      add_goal(goal_slot);
    }
    if (want != command_) {
      command_ = want;
      ++command_counter_;
      command_t_ = t;
    }
    ref_.packet_t_s = o_.start_unix_s + t;
    ref_.stage = Stage::kNormalFirstHalf;
    ref_.stage_time_left_s = 300.0 - t;
    ref_.command = command_;
    ref_.command_counter = command_counter_;
    ref_.command_t_s = o_.start_unix_s + command_t_;
    ref_.blue_team_on_positive_half = true;
    if (auto s = write(t, kRefbox2013, encode_referee(ref_)); !s) return s;
    next_referee_ = static_cast<double>(++n_referee_) / o_.referee_hz;
    return Ok{};
  }

  /// The GOAL event of goal slot `goal_slot` into the packet; the score counts it once.
  void add_goal(int goal_slot) {
    GameEvent ev;
    ev.id = "synthetic-goal-" + std::to_string(goal_slot);
    ev.type = GameEventType::kGoal;
    ev.by_team = goal_slot % 2 ? TeamColor::kYellow : TeamColor::kBlue;
    ev.kicking_team = ev.by_team;
    ev.by_bot = static_cast<uint32_t>(goal_slot % std::max(1, o_.robots_per_team));
    ev.location_m = Vec2(ev.by_team == TeamColor::kYellow ? hl_ : -hl_, 0.1);
    ev.kick_location_m = Vec2(ev.by_team == TeamColor::kYellow ? hl_ - 1.5 : -hl_ + 1.5, 0.4);
    ev.created_t_s = o_.start_unix_s + 20.0 * goal_slot;
    ev.origin = {"kickscope"};
    ref_.game_events.push_back(ev);
    if (event_id_ < static_cast<uint64_t>(goal_slot)) {
      event_id_ = static_cast<uint64_t>(goal_slot);
      (ev.by_team == TeamColor::kYellow ? ref_.yellow : ref_.blue).score++;
    }
  }

  const SyntheticLogOptions& o_;
  LogWriter& writer_;
  Rng rng_;
  const FieldGeometry field_;
  const double hl_;
  const double hw_;
  const std::vector<Body> robots_;
  const Body ball_;
  const GeometryPacket geometry_;
  uint64_t n_cam_ = 0, n_tracker_ = 0, n_referee_ = 0, n_geometry_ = 0, n_telemetry_ = 0;
  double next_cam_ = 0.0;
  double next_tracker_;
  double next_telemetry_;
  double next_referee_ = 0.0;
  double next_geometry_ = 0.0;
  double next_legacy_ = 0.5;
  double next_unknown_ = 0.25;
  std::vector<uint32_t> frame_numbers_;
  uint32_t tracker_frame_ = 0;
  uint32_t command_counter_ = 0;
  Command command_ = Command::kHalt;
  double command_t_ = 0.0;
  RefereeMessage ref_;
  uint64_t event_id_ = 0;
  VisionPacket vp_;
  TrackedFrame tf_;
  Rng telemetry_rng_{0x7e1e};
  std::vector<RobotTelemetry> samples_;
  MessageEncoder encoder_;
};

}  // namespace

Result<SyntheticLogStats> write_synthetic_log(const std::string& path, const SyntheticLogOptions& o) {
  if (o.duration_s <= 0 || o.cameras < 1 || o.camera_hz <= 0 || o.robots_per_team < 0 || o.robots_per_team > 16 ||
      o.telemetry_hz < 0) {
    return Error{path + ": invalid synthetic log options"};
  }
  auto writer = LogWriter::create(path, o.writer);
  if (!writer) return writer.error();
  if (auto s = SyntheticLog(o, *writer).write_all(); !s) return s.error();
  SyntheticLogStats stats{writer->records_written(), writer->bytes_written()};
  if (auto s = writer->finish(); !s) return s.error();
  return stats;
}

}  // namespace kickscope::ssl_log
