// Synthetic SSL log generator (see synthetic_log.h).
#include "kickscope/importers/synthetic_log.h"

#include <cmath>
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

}  // namespace

Result<SyntheticLogStats> write_synthetic_log(const std::string& path, const SyntheticLogOptions& o) {
  if (o.duration_s <= 0 || o.cameras < 1 || o.camera_hz <= 0 || o.robots_per_team < 0 || o.robots_per_team > 16) {
    return Error{path + ": invalid synthetic log options"};
  }
  auto writer = LogWriter::create(path, o.writer);
  if (!writer) return writer.error();
  Rng rng{o.seed};
  const FieldGeometry field = o.cameras >= 4 ? ssl_2024::division_a() : ssl_2024::division_b();
  const double hl = field.half_length();
  const double hw = field.half_width();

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
  const Body ball{TeamColor::kUnknown, 0, Vec2::Zero(), Vec2(0.8 * hl, 0.8 * hw), Vec2(0.37, 0.23), 0.5};

  GeometryPacket geometry;
  geometry.field = field;
  geometry.lines = {{"TopTouchLine", Vec2(-hl, hw), Vec2(hl, hw), 0.01, 2},
                    {"BottomTouchLine", Vec2(-hl, -hw), Vec2(hl, -hw), 0.01, 3},
                    {"LeftGoalLine", Vec2(-hl, -hw), Vec2(-hl, hw), 0.01, 4},
                    {"RightGoalLine", Vec2(hl, -hw), Vec2(hl, hw), 0.01, 5},
                    {"HalfwayLine", Vec2(0, -hw), Vec2(0, hw), 0.01, 6}};
  geometry.arcs = {{"CenterCircle", Vec2::Zero(), 0.5, 0.0, 2 * kPi, 0.01, 1}};
  for (int c = 0; c < o.cameras; ++c) {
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

  // Camera c covers x in [x0, x1] (with 0.4 m overlap) and, for 4 cameras, one y half.
  auto covers = [&](int c, const Vec2& p) {
    const double overlap = 0.2;
    if (o.cameras == 1) return true;
    const bool right = o.cameras >= 4 ? (c % 2 == 1) : (c == 1);
    const bool upper = c >= 2;
    const bool in_x = right ? p.x() >= -overlap : p.x() <= overlap;
    const bool in_y = o.cameras < 4 || (upper ? p.y() >= -overlap : p.y() <= overlap);
    return in_x && in_y;
  };

  auto write = [&](double t_s, int32_t type, const std::string& payload) -> Status {
    return writer->write(s_to_ns(o.start_unix_s + t_s + 0.004), type, payload);
  };

  // Event times are counters over rates (no accumulated rounding): the n-th frame is at n / rate.
  uint64_t n_cam = 0, n_tracker = 0, n_referee = 0, n_geometry = 0;
  double next_cam = 0.0;
  double next_tracker = o.tracker_hz > 0 ? 0.0 : 1e300;
  double next_referee = 0.0;
  double next_geometry = 0.0;
  double next_legacy = 0.5;
  double next_unknown = 0.25;
  std::vector<uint32_t> frame_numbers(static_cast<size_t>(o.cameras), 1000);
  uint32_t tracker_frame = 0;
  uint32_t command_counter = 0;
  Command command = Command::kHalt;
  double command_t = 0.0;
  RefereeMessage ref;
  ref.yellow.name = "Synthetic Yellow";
  ref.blue.name = "Synthetic Blue";
  ref.yellow.timeouts = ref.blue.timeouts = 4;
  ref.yellow.timeout_time_s = ref.blue.timeout_time_s = 300;
  ref.source_identifier = "kickscope-synthetic";
  uint64_t event_id = 0;

  VisionPacket vp;
  TrackedFrame tf;
  tf.uuid = "kickscope-synthetic-tracker";
  tf.source_name = "kickscope synthetic";
  tf.capabilities = {3};

  for (;;) {
    const double t = std::min({next_cam, next_tracker, next_referee, next_geometry});
    if (t >= o.duration_s) break;
    if (t == next_geometry) {
      vp.detection.reset();
      vp.geometry = geometry;
      vp.source = 2;
      if (auto s = write(t, kVision2014, encode_vision(vp)); !s) return s.error();
      next_geometry = static_cast<double>(++n_geometry) * o.geometry_period_s;
      continue;
    }
    if (t == next_cam) {
      vp.geometry.reset();
      vp.source.reset();
      for (int c = 0; c < o.cameras; ++c) {
        const double tc = t + 0.0013 * c;  // cameras are not synchronised
        DetectionFrame d;
        d.camera_id = static_cast<uint32_t>(c);
        d.frame_number = frame_numbers[static_cast<size_t>(c)]++;
        d.t_capture_s = o.start_unix_s + tc;
        d.t_sent_s = d.t_capture_s + 0.003;
        d.t_capture_camera_s = tc;
        const Vec2 bp = ball.pos(tc);
        if (covers(c, bp) && rng.uniform() > 0.03) {
          d.balls.push_back(BallDetection{0.9 + 0.1 * rng.uniform(), bp + 0.003 * Vec2(rng.normal(), rng.normal()),
                                          std::nullopt, 80u, Vec2(390 + 60 * bp.x(), 290 + 60 * bp.y())});
        }
        for (const auto& r : robots) {
          const Vec2 p = r.pos(tc);
          if (!covers(c, p) || rng.uniform() < 0.03) continue;
          RobotDetection det;
          det.team = r.team;
          det.id = r.id;
          det.confidence = 0.95;
          det.pos_m = p + 0.003 * Vec2(rng.normal(), rng.normal());
          const Vec2 v = r.vel(tc);
          det.orientation_rad = std::atan2(v.y(), v.x()) + deg_to_rad(2.0) * rng.normal();
          det.height_m = 0.15;
          det.pixel = Vec2(390 + 60 * p.x(), 290 + 60 * p.y());
          d.robots.push_back(det);
        }
        vp.detection = std::move(d);
        if (auto s = write(tc, kVision2014, encode_vision(vp)); !s) return s.error();
      }
      if (o.legacy_vision && t >= next_legacy) {
        VisionPacket legacy;
        legacy.geometry = geometry;
        if (auto s = write(t, kVision2010, encode_vision(legacy, true)); !s) return s.error();
        next_legacy += 1.0;
      }
      if (o.unknown_records && t >= next_unknown) {
        const std::string blob(24, '\x42');
        if (auto s = write(t, 1002, blob); !s) return s.error();
        if (auto s = write(t, 1003, blob.substr(0, 9)); !s) return s.error();
        next_unknown += 0.5;
      }
      next_cam = static_cast<double>(++n_cam) / o.camera_hz;
      continue;
    }
    if (t == next_tracker) {
      tf.frame_number = tracker_frame++;
      tf.t_s = o.start_unix_s + t;
      tf.balls.assign(1, TrackedBall{Vec3(ball.pos(t).x(), ball.pos(t).y(), 0.0),
                                     Vec3(ball.vel(t).x(), ball.vel(t).y(), 0.0), 1.0});
      tf.robots.clear();
      for (const auto& r : robots) {
        const Vec2 v = r.vel(t);
        tf.robots.push_back(TrackedRobot{r.team, r.id, r.pos(t), std::atan2(v.y(), v.x()), v, 0.0, 1.0});
      }
      if (auto s = write(t, kTracker2020, encode_tracker(tf)); !s) return s.error();
      next_tracker = static_cast<double>(++n_tracker) / o.tracker_hz;
      continue;
    }
    // Referee: HALT, STOP, kick-off, running; a goal for alternating teams every 20 s, with a GOAL event.
    Command want = t < 1.0   ? Command::kHalt
                   : t < 2.0 ? Command::kStop
                   : t < 3.0 ? Command::kPrepareKickoffYellow
                             : Command::kNormalStart;
    const int goal_slot = static_cast<int>(t / 20.0);
    const double in_slot = t - 20.0 * goal_slot;
    ref.game_events.clear();
    if (goal_slot >= 1 && in_slot < 3.0) {
      want = in_slot < 2.0 ? Command::kStop
                           : (goal_slot % 2 ? Command::kPrepareKickoffBlue : Command::kPrepareKickoffYellow);
      GameEvent ev;
      ev.id = "synthetic-goal-" + std::to_string(goal_slot);
      ev.type = GameEventType::kGoal;
      ev.by_team = goal_slot % 2 ? TeamColor::kYellow : TeamColor::kBlue;
      ev.kicking_team = ev.by_team;
      ev.by_bot = static_cast<uint32_t>(goal_slot % std::max(1, o.robots_per_team));
      ev.location_m = Vec2(ev.by_team == TeamColor::kYellow ? hl : -hl, 0.1);
      ev.kick_location_m = Vec2(ev.by_team == TeamColor::kYellow ? hl - 1.5 : -hl + 1.5, 0.4);
      ev.created_t_s = o.start_unix_s + 20.0 * goal_slot;
      ev.origin = {"kickscope"};
      ref.game_events.push_back(ev);
      if (event_id < static_cast<uint64_t>(goal_slot)) {
        event_id = static_cast<uint64_t>(goal_slot);
        (ev.by_team == TeamColor::kYellow ? ref.yellow : ref.blue).score++;
      }
    }
    if (want != command) {
      command = want;
      ++command_counter;
      command_t = t;
    }
    ref.packet_t_s = o.start_unix_s + t;
    ref.stage = Stage::kNormalFirstHalf;
    ref.stage_time_left_s = 300.0 - t;
    ref.command = command;
    ref.command_counter = command_counter;
    ref.command_t_s = o.start_unix_s + command_t;
    ref.blue_team_on_positive_half = true;
    if (auto s = write(t, kRefbox2013, encode_referee(ref)); !s) return s.error();
    next_referee = static_cast<double>(++n_referee) / o.referee_hz;
  }
  SyntheticLogStats stats{writer->records_written(), writer->bytes_written()};
  if (auto s = writer->finish(); !s) return s.error();
  return stats;
}

}  // namespace kickscope::ssl_log
