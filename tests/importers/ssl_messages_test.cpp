// Protobuf <-> core conversion: unit conversion at the boundary, round trips of every message, the game-event
// oneof numbers that differ from the type values, and the legacy geometry layout.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <bit>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "kickscope/importers/ssl_messages.h"

namespace kickscope::ssl_log {
namespace {

std::span<const uint8_t> bytes(const std::string& s) {
  return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

// Minimal protobuf wire walker (test-only): field number -> list of length-delimited payloads / varints.
struct WireField {
  int wire_type;
  uint64_t varint;
  std::string bytes;
};
std::multimap<int, WireField> walk(const std::string& msg) {
  std::multimap<int, WireField> out;
  size_t i = 0;
  auto varint = [&]() {
    uint64_t v = 0;
    for (int shift = 0; i < msg.size(); shift += 7) {
      const auto b = static_cast<uint8_t>(msg[i++]);
      v |= uint64_t{b & 0x7fu} << shift;
      if ((b & 0x80) == 0) break;
    }
    return v;
  };
  while (i < msg.size()) {
    const uint64_t key = varint();
    const int field = static_cast<int>(key >> 3);
    const int wt = static_cast<int>(key & 7);
    WireField f{wt, 0, {}};
    if (wt == 0) {
      f.varint = varint();
    } else if (wt == 2) {
      const auto n = static_cast<size_t>(varint());
      f.bytes = msg.substr(i, n);
      i += n;
    } else if (wt == 5) {
      i += 4;
    } else if (wt == 1) {
      i += 8;
    } else {
      ADD_FAILURE() << "unexpected wire type " << wt;
      break;
    }
    out.emplace(field, f);
  }
  return out;
}

/// A detection frame with a ball and three robots (one without id or orientation).
DetectionFrame sample_detection() {
  DetectionFrame d;
  d.camera_id = 3;
  d.frame_number = 123456;
  d.t_capture_s = 1782900000.016667;
  d.t_sent_s = 1782900000.020001;
  d.t_capture_camera_s = 12.5;
  d.balls.push_back({0.93, Vec2(1.25, -2.5), 0.0215, 77u, Vec2(300, 200)});
  d.robots.push_back({TeamColor::kYellow, 4u, 0.9, Vec2(-3.0, 1.5), 1.25, 0.15, Vec2(10, 20)});
  d.robots.push_back({TeamColor::kBlue, 0u, 0.8, Vec2(4.5, -0.75), -2.0, std::nullopt, Vec2(30, 40)});
  d.robots.push_back({TeamColor::kYellow, std::nullopt, 0.5, Vec2(0.5, 0.25), std::nullopt, std::nullopt, Vec2(1, 2)});
  return d;
}

TEST(ssl_messages_test, detection_frame_converts_mm_to_m_and_round_trips) {
  VisionPacket p;
  const DetectionFrame d = sample_detection();
  p.detection = d;
  p.source = 2;
  const std::string wire = encode_vision(p);

  MessageDecoder dec;
  VisionPacket back;
  ASSERT_TRUE(dec.decode_vision(bytes(wire), false, back));
  ASSERT_TRUE(back.detection);
  const auto& b = *back.detection;
  EXPECT_EQ(b.camera_id, 3u);
  EXPECT_EQ(b.frame_number, 123456u);
  EXPECT_DOUBLE_EQ(b.t_capture_s, d.t_capture_s);
  EXPECT_DOUBLE_EQ(b.t_sent_s, d.t_sent_s);
  ASSERT_EQ(b.balls.size(), 1u);
  EXPECT_NEAR(b.balls[0].pos_m.x(), 1.25, 1e-6);
  EXPECT_NEAR(b.balls[0].pos_m.y(), -2.5, 1e-6);
  EXPECT_NEAR(*b.balls[0].z_m, 0.0215, 1e-6);
  EXPECT_EQ(b.balls[0].area_px, 77u);
  ASSERT_EQ(b.robots.size(), 3u);
  // Yellow first (both yellow robots), then blue, as on the wire.
  EXPECT_EQ(b.robots[0].team, TeamColor::kYellow);
  EXPECT_EQ(b.robots[0].id, 4u);
  EXPECT_NEAR(b.robots[0].pos_m.x(), -3.0, 1e-6);
  EXPECT_NEAR(*b.robots[0].orientation_rad, 1.25, 1e-6);
  EXPECT_NEAR(*b.robots[0].height_m, 0.15, 1e-6);
  EXPECT_EQ(b.robots[1].team, TeamColor::kYellow);
  EXPECT_FALSE(b.robots[1].id);
  EXPECT_FALSE(b.robots[1].orientation_rad);
  EXPECT_EQ(b.robots[2].team, TeamColor::kBlue);
  EXPECT_EQ(b.robots[2].id, 0u);
  EXPECT_EQ(back.source, 2);
  EXPECT_FALSE(back.geometry);
  // Re-encoding the decoded frame gives the same bytes.
  EXPECT_EQ(encode_vision(back), encode_vision(VisionPacket{back.detection, std::nullopt, 2}));
}

TEST(ssl_messages_test, vision_positions_are_millimetres_on_the_wire) {
  VisionPacket p;
  p.detection = DetectionFrame{};
  p.detection->balls.push_back({1.0, Vec2(1.5, 0.0), std::nullopt, std::nullopt, Vec2::Zero()});
  const auto top = walk(encode_vision(p));
  const auto det = walk(top.find(1)->second.bytes);
  const auto ball = walk(det.find(5)->second.bytes);
  // Field 3 (x) is a fixed32 float; read it by re-walking with the raw bytes.
  const std::string raw = det.find(5)->second.bytes;
  // key of field 3 / wire type 5 is 0x1d; the float follows.
  const auto pos = raw.find('\x1d');
  ASSERT_NE(pos, std::string::npos);
  float x = 0;
  std::memcpy(&x, raw.data() + pos + 1, 4);
  EXPECT_FLOAT_EQ(x, 1500.0f);
  EXPECT_EQ(ball.count(3), 1u);
}

GeometryPacket sample_geometry() {
  GeometryPacket g;
  g.field = ssl_2024::division_a();
  g.lines.push_back({"TopTouchLine", Vec2(-6, 4.5), Vec2(6, 4.5), 0.01, 2});
  g.arcs.push_back({"CenterCircle", Vec2(0, 0), 0.5, 0.0, 6.2831855, 0.01, 1});
  CameraCalibration c;
  c.camera_id = 1;
  c.focal_length = 390;
  c.t_m = Vec3(0.5, -1.0, 4.0);
  c.derived_camera_world_t_m = Vec3(1.0, 2.0, 4.5);
  c.pixel_image_width = 2448;
  c.pixel_image_height = 2048;
  g.calibrations.push_back(c);
  g.ball_model = BallModel{-2.79, -0.33, 0.7};
  g.chip_model = ChipModel{0.6, 0.96, 0.42};
  return g;
}

TEST(ssl_messages_test, geometry_round_trips_and_is_classified) {
  VisionPacket p;
  p.geometry = sample_geometry();
  MessageDecoder dec;
  VisionPacket back;
  ASSERT_TRUE(dec.decode_vision(bytes(encode_vision(p)), false, back));
  ASSERT_TRUE(back.geometry);
  const auto& g = *back.geometry;
  EXPECT_EQ(g.field.kind, FieldKind::kSslDivisionA);
  EXPECT_DOUBLE_EQ(g.field.length_m, 12.0);
  EXPECT_DOUBLE_EQ(g.field.width_m, 9.0);
  EXPECT_DOUBLE_EQ(g.field.goal_width_m, 1.8);
  EXPECT_DOUBLE_EQ(g.field.defense_depth_m, 1.8);
  EXPECT_DOUBLE_EQ(g.field.defense_width_m, 3.6);
  EXPECT_FALSE(g.legacy);
  ASSERT_EQ(g.lines.size(), 1u);
  EXPECT_EQ(g.lines[0].name, "TopTouchLine");
  EXPECT_NEAR(g.lines[0].p2_m.y(), 4.5, 1e-6);
  ASSERT_EQ(g.arcs.size(), 1u);
  EXPECT_NEAR(g.arcs[0].radius_m, 0.5, 1e-6);
  ASSERT_EQ(g.calibrations.size(), 1u);
  EXPECT_NEAR(g.calibrations[0].t_m.z(), 4.0, 1e-6);
  EXPECT_NEAR(g.calibrations[0].derived_camera_world_t_m->x(), 1.0, 1e-6);
  EXPECT_EQ(g.calibrations[0].pixel_image_width, 2448u);
  EXPECT_EQ(*g.ball_model, (BallModel{-2.79, -0.33, 0.7}));
  EXPECT_EQ(*g.chip_model, (ChipModel{0.6, 0.96, 0.42}));
}

TEST(ssl_messages_test, legacy_geometry_uses_its_own_field_numbers) {
  VisionPacket p;
  p.geometry = sample_geometry();
  p.geometry->field = ssl_2024::division_b();
  const std::string legacy = encode_vision(p, true);
  // In the legacy layout field 2 of SSL_GeometryFieldSize is field_length (9000 mm); in the current one it is
  // field_width. Decoding with the right type gives the right field; with the wrong one it does not.
  MessageDecoder dec;
  VisionPacket back;
  ASSERT_TRUE(dec.decode_vision(bytes(legacy), true, back));
  EXPECT_TRUE(back.geometry->legacy);
  EXPECT_DOUBLE_EQ(back.geometry->field.length_m, 9.0);
  EXPECT_DOUBLE_EQ(back.geometry->field.width_m, 6.0);
  EXPECT_DOUBLE_EQ(back.geometry->field.defense_depth_m, 1.0);
  EXPECT_DOUBLE_EQ(back.geometry->field.defense_width_m, 2.0);
  EXPECT_EQ(back.geometry->field.kind, FieldKind::kSslDivisionB);
  VisionPacket wrong;
  const Status as_current = dec.decode_vision(bytes(legacy), false, wrong);
  EXPECT_TRUE(!as_current || wrong.geometry->field.length_m != 9.0);
}

RefereeMessage sample_referee() {
  RefereeMessage r;
  r.packet_t_s = 1782900123.456789;
  r.stage = Stage::kNormalSecondHalf;
  r.stage_time_left_s = -1.5;
  r.command = Command::kBallPlacementBlue;
  r.command_counter = 4294967295u;
  r.command_t_s = 1782900120.000001;
  r.yellow.name = "TIGERs Mannheim";
  r.yellow.score = 2;
  r.yellow.yellow_card_times_s = {12.5, 100.0};
  r.yellow.yellow_cards = 3;
  r.yellow.timeouts = 3;
  r.yellow.timeout_time_s = 240.25;
  r.yellow.goalkeeper = 1;
  r.yellow.foul_counter = 4;
  r.blue.name = "RobôCIn";
  r.blue.score = 1;
  r.blue.can_place_ball = true;
  r.blue.max_allowed_bots = 11;
  r.designated_position_m = Vec2(1.5, -2.25);
  r.blue_team_on_positive_half = false;
  r.next_command = Command::kDirectFreeBlue;
  r.current_action_time_remaining_s = 29.5;
  GameEvent goal;
  goal.id = "ev-1";
  goal.type = GameEventType::kGoal;
  goal.origin = {"TIGERs AutoRef", "ER-Force"};
  goal.created_t_s = 1782900100.25;
  goal.by_team = TeamColor::kYellow;
  goal.kicking_team = TeamColor::kBlue;  // own goal
  goal.by_bot = 5;
  goal.location_m = Vec2(-6.0, 0.25);
  goal.kick_location_m = Vec2(-4.5, 1.0);
  goal.max_ball_height_m = 0.125;
  goal.message = "own goal";
  r.game_events.push_back(goal);
  GameEvent crossing;
  crossing.type = GameEventType::kBoundaryCrossing;
  crossing.by_team = TeamColor::kBlue;
  crossing.location_m = Vec2(6.5, 0.0);
  r.game_events.push_back(crossing);
  GameEvent crash;
  crash.type = GameEventType::kBotCrashUnique;
  crash.by_team = TeamColor::kBlue;
  crash.by_bot = 3;
  crash.other_bot = 7;
  crash.speed_mps = 2.5;
  r.game_events.push_back(crash);
  r.source_identifier = "b8c3";
  r.match_type = 1;
  r.status_message = "hello";
  return r;
}

TEST(ssl_messages_test, referee_round_trips_with_unit_conversion) {
  const RefereeMessage r = sample_referee();
  MessageDecoder dec;
  RefereeMessage back;
  ASSERT_TRUE(dec.decode_referee(bytes(encode_referee(r)), back));
  EXPECT_DOUBLE_EQ(back.packet_t_s, r.packet_t_s);
  EXPECT_EQ(back.stage, r.stage);
  EXPECT_DOUBLE_EQ(*back.stage_time_left_s, -1.5);
  EXPECT_EQ(back.command, r.command);
  EXPECT_EQ(back.command_counter, r.command_counter);
  EXPECT_DOUBLE_EQ(back.command_t_s, r.command_t_s);
  EXPECT_EQ(back.yellow, r.yellow);
  EXPECT_EQ(back.blue, r.blue);
  EXPECT_NEAR(back.designated_position_m->x(), 1.5, 1e-6);
  EXPECT_NEAR(back.designated_position_m->y(), -2.25, 1e-6);
  EXPECT_EQ(back.blue_team_on_positive_half, false);
  EXPECT_EQ(back.next_command, Command::kDirectFreeBlue);
  EXPECT_DOUBLE_EQ(*back.current_action_time_remaining_s, 29.5);
  EXPECT_EQ(back.game_events, r.game_events);
  EXPECT_EQ(back.source_identifier, r.source_identifier);
  EXPECT_EQ(back.match_type, 1);
  EXPECT_EQ(back.status_message, "hello");
}

TEST(ssl_messages_test, game_event_oneof_numbers_differ_from_the_type_values) {
  const std::string wire = encode_referee(sample_referee());
  const auto top = walk(wire);
  std::vector<std::multimap<int, WireField>> events;
  for (auto [it, end] = top.equal_range(16); it != end; ++it) events.push_back(walk(it->second.bytes));
  ASSERT_EQ(events.size(), 3u);
  // GOAL: type 8 in field 40, payload in field 8.
  EXPECT_EQ(events[0].find(40)->second.varint, 8u);
  EXPECT_EQ(events[0].count(8), 1u);
  // BOUNDARY_CROSSING: type 41, payload in field 43.
  EXPECT_EQ(events[1].find(40)->second.varint, 41u);
  EXPECT_EQ(events[1].count(43), 1u);
  EXPECT_EQ(events[1].count(41), 0u);
  // BOT_CRASH_UNIQUE: 22 and 22.
  EXPECT_EQ(events[2].count(22), 1u);
}

TEST(ssl_messages_test, game_event_type_comes_from_the_oneof_when_the_type_field_is_absent) {
  // A GameEvent with only a boundary_crossing payload (field 43) and no type field 40, inside a Referee.
  RefereeMessage r = sample_referee();
  r.game_events.resize(1);
  std::string wire = encode_referee(r);
  // Build the event by hand: field 43 { field 1 (by_team) = 2 }.
  const std::string payload = std::string("\x08\x02", 2);
  std::string ev = "\xda\x02";  // key of field 43, wire type 2
  ev += static_cast<char>(payload.size());
  ev += payload;
  std::string field16 = "\x82\x01";  // key of field 16, wire type 2
  field16 += static_cast<char>(ev.size());
  field16 += ev;
  r.game_events.clear();
  wire = encode_referee(r) + field16;
  MessageDecoder dec;
  RefereeMessage back;
  ASSERT_TRUE(dec.decode_referee(bytes(wire), back));
  ASSERT_EQ(back.game_events.size(), 1u);
  EXPECT_EQ(back.game_events[0].type, GameEventType::kBoundaryCrossing);
  EXPECT_EQ(back.game_events[0].by_team, TeamColor::kBlue);
}

TEST(ssl_messages_test, tracker_round_trips) {
  TrackedFrame t;
  t.uuid = "u-1";
  t.source_name = "TIGERs";
  t.frame_number = 99;
  t.t_s = 1782900000.5;
  t.balls.push_back({Vec3(1.0, 2.0, 0.25), Vec3(3.0, -1.0, 0.5), 0.75});
  t.robots.push_back({TeamColor::kBlue, 7, Vec2(-1.0, 0.5), 1.5, Vec2(0.25, 0.5), 2.0, 1.0});
  t.robots.push_back({TeamColor::kYellow, 0, Vec2(2.0, -0.5), -0.5, std::nullopt, std::nullopt, std::nullopt});
  t.kicked_ball = KickedBall{Vec2(1, 2), Vec3(4, 0, 0), 1782900000.25, 1782900001.5, Vec2(5, 2), TeamColor::kBlue, 7u};
  t.capabilities = {1, 3};
  MessageDecoder dec;
  TrackedFrame back;
  ASSERT_TRUE(dec.decode_tracker(bytes(encode_tracker(t)), back));
  EXPECT_EQ(back, t);
}

// decode_tracker's wire scan against protobuf's parser: the same frame (compared by its encoding, so NaN
// visibilities count as equal) or the same error, on packets with and without every optional field, and on every
// truncation and many single-byte changes of them.
/// Calls check on each packet, every truncation of it, every one-byte change of it to a set of telling values (a
/// zero, small varints and wire types, 0x7f, a continuation byte, 0xff), and the packet twice in a row (every field
/// twice: scalars take the last value, messages merge, repeated fields append); returns the number of one-byte
/// changes.
template <class Check>
size_t for_each_damaged(const std::vector<std::string>& packets, Check check) {
  size_t variants = 0;
  for (const std::string& p : packets) {
    check(p);
    for (size_t n = 0; n < p.size(); ++n) check(p.substr(0, n));
    for (size_t i = 0; i < p.size(); ++i) {
      for (const int v : {0x00, 0x01, 0x02, 0x05, 0x08, 0x0a, 0x12, 0x7f, 0x80, 0xff}) {
        std::string m = p;
        m[i] = static_cast<char>(v);
        check(m);
        ++variants;
      }
    }
    check(p + p);
  }
  return variants;
}

TEST(ssl_messages_test, the_tracker_scan_decodes_what_the_parser_decodes) {
  TrackedFrame full;
  full.uuid = "tracker-uuid";
  full.source_name = "TIGERs AutoRef";
  full.frame_number = 4000000000u;
  full.t_s = 1782900000.125;
  full.balls.push_back({Vec3(1.0, 2.0, 0.25), Vec3(3.0, -1.0, 0.5), 0.75});
  full.balls.push_back({Vec3(-1.0, 0.5, 0.0), std::nullopt, std::nullopt});
  full.robots.push_back({TeamColor::kBlue, 7, Vec2(-1.0, 0.5), 1.5, Vec2(0.25, 0.5), 2.0, 1.0});
  full.robots.push_back({TeamColor::kYellow, 0, Vec2(2.0, -0.5), -0.5, std::nullopt, std::nullopt, std::nullopt});
  full.robots.push_back({TeamColor::kUnknown, 15, Vec2(0.0, 0.0), 0.0, Vec2(0, 0), std::nullopt, 0.5});
  full.capabilities = {1, 3, 0};
  TrackedFrame bare;
  bare.uuid = "u";
  bare.frame_number = 1;
  bare.t_s = 2.0;
  TrackedFrame kicked = full;
  kicked.kicked_ball = KickedBall{Vec2(1, 2), Vec3(4, 0, 0), 1782900000.25, std::nullopt, std::nullopt, {}, {}};
  std::vector<std::string> packets;
  for (const TrackedFrame* t : {&full, &bare, &kicked}) packets.push_back(encode_tracker(*t));
  TrackedFrame reversed = full;
  std::reverse(reversed.robots.begin(), reversed.robots.end());
  std::reverse(reversed.balls.begin(), reversed.balls.end());
  packets.push_back(encode_tracker(reversed));
  MessageDecoder scan_decoder, parse_decoder;
  TrackedFrame q;  // reused, as the import reuses its frames: nothing of an earlier packet may stay in it
  const auto compare = [&](const std::string& b) {
    TrackedFrame a;
    const Status parsed = parse_decoder.decode_tracker_parsed(bytes(b), a);
    const Status scanned = scan_decoder.decode_tracker(bytes(b), q);
    ASSERT_EQ(parsed.ok(), scanned.ok()) << ::testing::PrintToString(b);
    if (!parsed.ok()) {
      EXPECT_EQ(scanned.error().message, parsed.error().message);
    } else {
      EXPECT_EQ(encode_tracker(q), encode_tracker(a)) << ::testing::PrintToString(b);
    }
  };
  EXPECT_GT(for_each_damaged(packets, compare), 1000u);
  for (const TrackedFrame* t : {&full, &reversed, &bare, &full}) {
    ASSERT_TRUE(scan_decoder.decode_tracker(bytes(encode_tracker(*t)), q));
    EXPECT_EQ(q, *t);
  }
}

/// Whether two decoded detections hold the same values bit for bit (NaNs included, which == does not equate).
bool same_bits(const std::optional<DetectionFrame>& a, const std::optional<DetectionFrame>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  const auto d = [](double x, double y) { return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y); };
  const auto o = [&](const std::optional<double>& x, const std::optional<double>& y) {
    return x.has_value() == y.has_value() && (!x || d(*x, *y));
  };
  const auto v = [&](const Vec2& x, const Vec2& y) { return d(x.x(), y.x()) && d(x.y(), y.y()); };
  bool same = a->camera_id == b->camera_id && a->frame_number == b->frame_number && d(a->t_capture_s, b->t_capture_s) &&
              d(a->t_sent_s, b->t_sent_s) && o(a->t_capture_camera_s, b->t_capture_camera_s) &&
              a->balls.size() == b->balls.size() && a->robots.size() == b->robots.size();
  for (size_t i = 0; same && i < a->balls.size(); ++i) {
    const BallDetection &x = a->balls[i], &y = b->balls[i];
    same = d(x.confidence, y.confidence) && v(x.pos_m, y.pos_m) && o(x.z_m, y.z_m) && x.area_px == y.area_px &&
           v(x.pixel, y.pixel);
  }
  for (size_t i = 0; same && i < a->robots.size(); ++i) {
    const RobotDetection &x = a->robots[i], &y = b->robots[i];
    same = x.team == y.team && x.id == y.id && d(x.confidence, y.confidence) && v(x.pos_m, y.pos_m) &&
           o(x.orientation_rad, y.orientation_rad) && o(x.height_m, y.height_m) && v(x.pixel, y.pixel);
  }
  return same;
}

// decode_vision's wire scan against protobuf's parser: the same packet, bit for bit (compared by its encoding
// and field by field), or the same error, on frames with and without the optional fields, with geometry, and on
// every truncation and many single-byte changes of them.
TEST(ssl_messages_test, the_vision_scan_decodes_what_the_parser_decodes) {
  std::vector<std::string> packets;
  VisionPacket full;
  full.detection = sample_detection();
  full.source = 2;
  packets.push_back(encode_vision(full));
  VisionPacket bare;
  bare.detection = DetectionFrame{};
  bare.detection->camera_id = 1;
  bare.detection->t_capture_s = 1782900000.5;
  packets.push_back(encode_vision(bare));
  VisionPacket many = full;
  for (int i = 0; i < 5; ++i) many.detection->robots.push_back(many.detection->robots[static_cast<size_t>(i % 3)]);
  many.detection->balls.push_back({0.25, Vec2(-1.0, 0.5), std::nullopt, std::nullopt, Vec2(5, 6)});
  packets.push_back(encode_vision(many));
  VisionPacket geometry = full;
  geometry.geometry = sample_geometry();
  packets.push_back(encode_vision(geometry));
  MessageDecoder scan_decoder, parse_decoder;
  VisionPacket q;  // reused, as the import reuses its packets: nothing of an earlier packet may stay in it
  const auto compare = [&](const std::string& b) {
    VisionPacket a;
    const Status parsed = parse_decoder.decode_vision_parsed(bytes(b), a);
    const Status scanned = scan_decoder.decode_vision(bytes(b), false, q);
    ASSERT_EQ(parsed.ok(), scanned.ok()) << ::testing::PrintToString(b);
    if (!parsed.ok()) {
      EXPECT_EQ(scanned.error().message, parsed.error().message);
    } else {
      EXPECT_EQ(encode_vision(q), encode_vision(a)) << ::testing::PrintToString(b);
      EXPECT_TRUE(same_bits(q.detection, a.detection)) << ::testing::PrintToString(b);
      EXPECT_EQ(q.source, a.source);
    }
  };
  EXPECT_GT(for_each_damaged(packets, compare), 1000u);
  // A packet decodes after a larger one into the same VisionPacket; the yellow robots come first.
  for (const VisionPacket* p : {&full, &many, &bare, &full}) {
    VisionPacket a;
    ASSERT_TRUE(scan_decoder.decode_vision(bytes(encode_vision(*p)), false, q));
    ASSERT_TRUE(parse_decoder.decode_vision_parsed(bytes(encode_vision(*p)), a));
    EXPECT_TRUE(same_bits(q.detection, a.detection));
    ASSERT_EQ(q.detection->robots.size(), p->detection->robots.size());
    ASSERT_EQ(q.detection->balls.size(), p->detection->balls.size());
  }
  // sample_detection's robots are yellow, blue, yellow: decoded, the yellow ones come first.
  ASSERT_TRUE(scan_decoder.decode_vision(bytes(encode_vision(full)), false, q));
  ASSERT_EQ(q.detection->robots.size(), 3u);
  EXPECT_EQ(q.detection->robots[0].team, TeamColor::kYellow);
  EXPECT_EQ(q.detection->robots[1].team, TeamColor::kYellow);
  EXPECT_EQ(q.detection->robots[1].id, std::nullopt);
  EXPECT_EQ(q.detection->robots[2].team, TeamColor::kBlue);
}

// decode_referee's repeat of the last packet (only its clock changed) against protobuf's parser: the same message
// or the same error, for a run of packets whose clock, score or events change, and for every damaged variant of a
// packet decoded right after that packet or after one with another clock.
TEST(ssl_messages_test, a_referee_packet_repeated_but_for_its_clock_decodes_as_the_parser_decodes_it) {
  std::vector<RefereeMessage> run;
  RefereeMessage r = sample_referee();
  for (int i = 0; i < 6; ++i) {
    r.packet_t_s += 1.0 / 60.0;
    *r.stage_time_left_s -= 1.0 / 60.0;
    *r.current_action_time_remaining_s = i % 2 == 0 ? -3.0 - i : 1e6 + i;  // negative: a 10-byte varint
    run.push_back(r);
  }
  r.yellow.score = 3;  // something else changes: parsed in full
  run.push_back(r);
  r.packet_t_s = 0.0;
  r.stage_time_left_s.reset();  // a clock field gone
  run.push_back(r);
  r.stage_time_left_s = 4e12;
  run.push_back(r);
  r.game_events.pop_back();
  run.push_back(r);
  run.push_back(run.front());
  MessageDecoder repeating;
  RefereeMessage out;
  for (const auto& m : run) {
    const std::string wire = encode_referee(m);
    MessageDecoder fresh;
    RefereeMessage a;
    ASSERT_TRUE(fresh.decode_referee_in_full(bytes(wire), a));
    ASSERT_TRUE(repeating.decode_referee(bytes(wire), out));
    EXPECT_EQ(out, a);
  }
  std::vector<std::string> packets = {encode_referee(run[0]), encode_referee(run[7])};
  RefereeMessage other_clock = run[0];
  other_clock.packet_t_s += 5.0;
  const std::string other = encode_referee(other_clock);
  const auto compare = [&](const std::string& b) {
    MessageDecoder fresh;
    RefereeMessage a;
    const Status parsed = fresh.decode_referee_in_full(bytes(b), a);
    const std::string* primers[] = {&packets[0], &packets[1], &other};
    for (const std::string* before : primers) {
      MessageDecoder primed;
      RefereeMessage q;
      ASSERT_TRUE(primed.decode_referee(bytes(*before), q));
      const Status repeated = primed.decode_referee(bytes(b), q);
      ASSERT_EQ(parsed.ok(), repeated.ok()) << ::testing::PrintToString(b);
      if (!parsed.ok()) {
        EXPECT_EQ(repeated.error().message, parsed.error().message);
      } else {
        EXPECT_EQ(q, a) << ::testing::PrintToString(b);
      }
    }
  };
  EXPECT_GT(for_each_damaged(packets, compare), 1000u);
}

TEST(ssl_messages_test, telemetry_round_trips) {
  std::vector<RobotTelemetry> s(2);
  s[0].t_s = 1782900000.25;
  s[0].team = TeamColor::kBlue;
  s[0].id = 3;
  s[0].cmd_local_vel = Vec3(1.5, -0.5, 2.0);
  s[0].cmd_kick_speed_mps = 6.5;
  s[0].wheel_speed_radps = {10.5, -3.25, 7.0, 0.5};
  s[0].gyro_z_radps = 1.75;
  s[0].accel_local_mps2 = Vec2(2.0, -0.25);
  s[0].est_local_vel = Vec3(1.25, -0.5, 1.5);
  s[0].battery_v = 15.5;
  s[0].status = RobotStatus::kLowBattery;
  s[1].team = TeamColor::kYellow;
  s[1].num_wheels = 3;
  s[1].wheel_speed_radps = {1, 2, 3, 0};
  MessageDecoder dec;
  std::vector<RobotTelemetry> back;
  ASSERT_TRUE(dec.decode_telemetry(bytes(encode_telemetry(s)), back));
  EXPECT_EQ(back, s);
}

TEST(ssl_messages_test, garbage_does_not_parse_and_names_the_message) {
  MessageDecoder dec;
  VisionPacket v;
  RefereeMessage r;
  const std::string garbage = "\xff\xff\xff\xff\x0f";
  EXPECT_EQ(dec.decode_vision(bytes(garbage), false, v).error().message,
            "payload (5 bytes) does not parse as SSL_WrapperPacket");
  // A Referee missing its required fields is not a Referee.
  EXPECT_EQ(dec.decode_referee(bytes(std::string("\x08\x01", 2)), r).error().message,
            "payload (2 bytes) is not a complete Referee (missing required fields: stage, command, command_counter, "
            "command_timestamp, yellow, blue)");
}

TEST(ssl_messages_test, frame_only_vision_decoding_keeps_the_frame_and_drops_the_objects) {
  VisionPacket p;
  const DetectionFrame d = sample_detection();
  p.detection = d;
  p.source = 2;
  const std::string wire = encode_vision(p);
  MessageDecoder dec;
  VisionPacket full;
  VisionPacket quick;
  quick.detection = d;  // stale objects from an earlier packet must go
  ASSERT_TRUE(dec.decode_vision(bytes(wire), false, full));
  ASSERT_TRUE(dec.decode_vision_frame_only(bytes(wire), quick));
  ASSERT_TRUE(quick.detection);
  DetectionFrame expected = *full.detection;
  expected.balls.clear();
  expected.robots.clear();
  EXPECT_EQ(*quick.detection, expected);
  EXPECT_EQ(quick.source, 2);
  EXPECT_FALSE(quick.geometry);

  // Geometry goes through the full decoder: the same packet as decode_vision gives.
  VisionPacket g;
  g.geometry = sample_geometry();
  g.detection = d;
  const std::string gwire = encode_vision(g);
  VisionPacket gfull;
  VisionPacket gquick;
  ASSERT_TRUE(dec.decode_vision(bytes(gwire), false, gfull));
  ASSERT_TRUE(dec.decode_vision_frame_only(bytes(gwire), gquick));
  EXPECT_EQ(encode_vision(gquick), encode_vision(gfull));
  ASSERT_TRUE(gquick.detection);
  EXPECT_EQ(gquick.detection->robots.size(), 3u);
}

TEST(ssl_messages_test, a_value_that_is_not_a_finite_number_rejects_the_packet_with_its_name) {
  // One NaN position would make every estimate it reaches NaN, and a NaN cannot be stored: such a packet is
  // damaged. The quick decoder hands it to the full one, so both say the same.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MessageDecoder dec;
  const auto expect_rejected = [&](const VisionPacket& p, const std::string& message) {
    const std::string wire = encode_vision(p);
    VisionPacket out;
    const Status full = dec.decode_vision(bytes(wire), false, out);
    ASSERT_FALSE(full.ok());
    EXPECT_EQ(full.error().message, message);
    const Status quick = dec.decode_vision_frame_only(bytes(wire), out);
    ASSERT_FALSE(quick.ok());
    EXPECT_EQ(quick.error().message, message);
  };
  VisionPacket p;
  p.detection = sample_detection();
  p.detection->t_capture_s = nan;
  expect_rejected(p, "detection frame of camera " + std::to_string(p.detection->camera_id) +
                         ": t_capture is not a finite number (nan)");
  p.detection = sample_detection();
  ASSERT_FALSE(p.detection->robots.empty());
  p.detection->robots[0].pos_m.x() = std::numeric_limits<double>::infinity();
  const RobotDetection& r = p.detection->robots[0];
  expect_rejected(p, "detection frame of camera " + std::to_string(p.detection->camera_id) + ": " +
                         std::string(to_string(r.team)) + " robot " + std::to_string(*r.id) +
                         " has a value that is not a finite number");
  p.detection = sample_detection();
  ASSERT_FALSE(p.detection->balls.empty());
  p.detection->balls[0].pos_m.y() = nan;
  expect_rejected(p, "detection frame of camera " + std::to_string(p.detection->camera_id) +
                         ": ball 0 has a value that is not a finite number");

  TrackedFrame t;
  t.uuid = "u-1";
  t.t_s = 1782900000.5;
  t.robots.push_back({TeamColor::kBlue, 7, Vec2(-1.0, nan), 1.5, std::nullopt, std::nullopt, std::nullopt});
  TrackedFrame back;
  Status st = dec.decode_tracker(bytes(encode_tracker(t)), back);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "tracked frame: blue robot 7 has a value that is not a finite number");
  t.robots.clear();
  t.t_s = nan;
  st = dec.decode_tracker(bytes(encode_tracker(t)), back);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message, "tracked frame: timestamp is not a finite number (nan)");
}

TEST(ssl_messages_test, a_referee_float_that_is_not_a_finite_number_rejects_the_packet_with_its_name) {
  // Every float of the referee schema is checked as vision's are: the ball placement position, game event
  // locations, speeds, ... (named by their .proto path).
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  MessageDecoder dec;
  const auto expect_rejected = [&](const RefereeMessage& r, const std::string& message) {
    RefereeMessage back;
    const Status st = dec.decode_referee(bytes(encode_referee(r)), back);
    ASSERT_FALSE(st.ok()) << message;
    EXPECT_EQ(st.error().message, message);
    EXPECT_EQ(back, RefereeMessage{});  // nothing of the packet is kept
  };
  RefereeMessage r = sample_referee();
  r.designated_position_m = Vec2(nan, 1.0);
  expect_rejected(r, "referee: designated_position.x is not a finite number (nan)");
  r = sample_referee();
  r.designated_position_m = Vec2(1.0, -inf);
  expect_rejected(r, "referee: designated_position.y is not a finite number (-inf)");
  r = sample_referee();
  r.game_events[0].location_m = Vec2(0.5, nan);
  expect_rejected(r, "referee: game_events[0].goal.location.y is not a finite number (nan)");
  r = sample_referee();
  r.game_events[0].max_ball_height_m = inf;
  expect_rejected(r, "referee: game_events[0].goal.max_ball_height is not a finite number (inf)");
  r = sample_referee();
  r.game_events[2].speed_mps = nan;
  expect_rejected(r, "referee: game_events[2].bot_crash_unique.crash_speed is not a finite number (nan)");
  // The same packet with finite values decodes.
  RefereeMessage back;
  EXPECT_TRUE(dec.decode_referee(bytes(encode_referee(sample_referee())), back).ok());
}

TEST(ssl_messages_test, frame_only_vision_decoding_reports_what_the_full_decoder_reports) {
  MessageDecoder dec;
  VisionPacket p;
  p.detection = sample_detection();
  const std::string wire = encode_vision(p);
  std::vector<std::string> bad = {
      "\xff\xff\xff\xff\x0f",              // not protobuf
      wire.substr(0, wire.size() - 3),     // truncated inside a robot
      std::string("\x0a\x02\x08\x01", 4),  // a detection without its required times and camera
      wire + std::string("\x18\x63", 2),   // an SSL_Source value that does not exist
  };
  // Two inputs the fuzzer found where the first quick scan accepted what the full parser rejects: damage inside a
  // ball or robot it skipped, and a detection cut off exactly between two objects.
  for (const char* name : {"frame_only_damaged_object.bin", "frame_only_detection_cut_at_an_object.bin"}) {
    std::ifstream in(std::string(KICKSCOPE_DATA_DIR) + "/fuzz/messages/" + name, std::ios::binary);
    ASSERT_TRUE(in) << name;
    bad.emplace_back((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  for (const std::string& b : bad) {
    VisionPacket a;
    VisionPacket q;
    const Status full = dec.decode_vision(bytes(b), false, a);
    const Status quick = dec.decode_vision_frame_only(bytes(b), q);
    ASSERT_EQ(full.ok(), quick.ok()) << ::testing::PrintToString(b);
    if (!full.ok()) {
      EXPECT_EQ(quick.error().message, full.error().message);
    } else {
      EXPECT_EQ(q.source, a.source);
    }
  }
}

}  // namespace
}  // namespace kickscope::ssl_log
