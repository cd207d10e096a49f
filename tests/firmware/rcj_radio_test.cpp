// Tests of the team message in the legacy framing (round trip, corruption) and the role assignment.
#include <array>

#include <gtest/gtest.h>

#include "kickscope/firmware/rcj/radio.h"

namespace kickscope::firmware::rcj {
namespace {

TeamMessage sample() {
  TeamMessage m;
  m.pos_valid = true;
  m.x_m = -1.10f;
  m.y_m = 0.853f;
  m.ball_valid = true;
  m.ball_x_m = 0.004f;
  m.ball_y_m = -0.90f;
  m.ball_distance_m = 1.5f;
  m.role = Role::kDefender;
  m.ball_in_mouth = false;
  return m;
}

struct Decoded {
  int frames = 0;
  int corrupt = 0;
  TeamMessage msg;
  uint8_t address = 0;
};

Decoded decode(std::span<const uint8_t> bytes, uint8_t expected_address) {
  wire::LegacyDecoder dec(team_layout(expected_address));
  Decoded d;
  for (uint8_t b : bytes) {
    const wire::DecodeEvent e = dec.push(b);
    if (e == wire::DecodeEvent::kFrame) {
      ++d.frames;
      d.address = dec.frame().address;
      EXPECT_TRUE(parse_team_message(dec.frame().values, &d.msg));
    } else if (e == wire::DecodeEvent::kCorrupt) {
      ++d.corrupt;
    }
  }
  return d;
}

TEST(rcj_radio_test, values_never_contain_a_start_byte) {
  std::array<uint8_t, kTeamMessageValues> v{};
  TeamMessage m;  // everything zero / false: the worst case for "0 sent as 1"
  m.x_m = -1.3f;  // clamped into the field range
  m.y_m = -0.95f;
  team_message_values(m, v);
  for (uint8_t b : v) EXPECT_NE(b, 0);
  EXPECT_EQ(v[0], 1);
  EXPECT_EQ(v[5], 0x80);
}

TEST(rcj_radio_test, message_round_trip_to_the_centimetre) {
  std::array<uint8_t, 32> buf{};
  const size_t n = encode_team_message(2, sample(), buf);
  ASSERT_EQ(n, kTeamMessageBytes);
  EXPECT_EQ(buf[0], 0);  // start byte
  EXPECT_EQ(buf[1], 2);  // address
  const Decoded d = decode(std::span<const uint8_t>(buf.data(), n), 2);
  ASSERT_EQ(d.frames, 1);
  EXPECT_EQ(d.address, 2);
  EXPECT_TRUE(d.msg.pos_valid);
  EXPECT_NEAR(d.msg.x_m, -1.10f, 1e-5f);
  EXPECT_NEAR(d.msg.y_m, 0.85f, 1e-5f);
  EXPECT_TRUE(d.msg.ball_valid);
  EXPECT_NEAR(d.msg.ball_x_m, 0.0f, 1e-5f);
  EXPECT_NEAR(d.msg.ball_y_m, -0.90f, 1e-5f);
  EXPECT_NEAR(d.msg.ball_distance_m, 1.5f, 1e-5f);
  EXPECT_EQ(d.msg.role, Role::kDefender);
  EXPECT_FALSE(d.msg.ball_in_mouth);
}

TEST(rcj_radio_test, corrupted_frame_is_rejected_and_the_next_one_decodes) {
  std::array<uint8_t, 32> buf{};
  const size_t n = encode_team_message(2, sample(), buf);
  std::array<uint8_t, 64> stream{};
  for (size_t i = 0; i < n; ++i) {
    stream[i] = buf[i];
    stream[n + i] = buf[i];
  }
  stream[3] = static_cast<uint8_t>(stream[3] + 1);  // one value byte of the first frame altered
  const Decoded d = decode(std::span<const uint8_t>(stream.data(), 2 * n), 2);
  EXPECT_EQ(d.corrupt, 1);
  EXPECT_EQ(d.frames, 1);
  EXPECT_NEAR(d.msg.x_m, -1.10f, 1e-5f);
}

TEST(rcj_radio_test, frame_from_another_address_is_not_a_team_message) {
  std::array<uint8_t, 32> buf{};
  const size_t n = encode_team_message(3, sample(), buf);
  const Decoded d = decode(std::span<const uint8_t>(buf.data(), n), 2);
  EXPECT_EQ(d.frames, 0);
  EXPECT_EQ(d.corrupt, 1);
}

TEST(rcj_radio_test, flags_byte_without_marker_is_refused) {
  const std::array<uint8_t, kTeamMessageValues> v{100, 100, 100, 100, 10, 0x03};
  TeamMessage m;
  EXPECT_FALSE(parse_team_message(v, &m));
  EXPECT_FALSE(parse_team_message(std::span<const uint8_t>(v.data(), 5), &m));
}

TeamMessage mate(Role role, float ball_distance, bool ball_valid = true) {
  TeamMessage m;
  m.role = role;
  m.ball_valid = ball_valid;
  m.ball_distance_m = ball_distance;
  return m;
}

TEST(rcj_radio_test, nearer_robot_attacks_with_hysteresis) {
  RoleAssigner r(Role::kDefender);
  // Teammate attacks at 0.50 m; we are at 0.40 m: nearer, but by less than the 0.15 m hysteresis.
  EXPECT_EQ(r.update(1.0f, true, 0.40f, 1, true, 1.0f, mate(Role::kAttacker, 0.50f), 2), Role::kDefender);
  EXPECT_EQ(r.update(1.1f, true, 0.30f, 1, true, 1.1f, mate(Role::kAttacker, 0.50f), 2), Role::kAttacker);
  // Now we attack; the teammate claims defender and comes nearer by less than the hysteresis: no swap.
  EXPECT_EQ(r.update(1.2f, true, 0.40f, 1, true, 1.2f, mate(Role::kDefender, 0.30f), 2), Role::kAttacker);
  EXPECT_EQ(r.update(1.3f, true, 0.60f, 1, true, 1.3f, mate(Role::kDefender, 0.30f), 2), Role::kDefender);
}

TEST(rcj_radio_test, same_claims_are_settled_by_distance_then_address) {
  RoleAssigner a(Role::kAttacker);
  EXPECT_EQ(a.update(0.0f, true, 0.50f, 1, true, 0.0f, mate(Role::kAttacker, 0.45f), 2), Role::kDefender);
  RoleAssigner b(Role::kAttacker);
  EXPECT_EQ(b.update(0.0f, true, 0.50f, 1, true, 0.0f, mate(Role::kAttacker, 0.50f), 2), Role::kAttacker);
  RoleAssigner c(Role::kAttacker);
  EXPECT_EQ(c.update(0.0f, true, 0.50f, 2, true, 0.0f, mate(Role::kAttacker, 0.50f), 1), Role::kDefender);
}

TEST(rcj_radio_test, silent_teammate_and_unknown_ball) {
  RoleAssigner r(Role::kDefender);
  EXPECT_EQ(r.update(0.0f, false, 0.0f, 1, false, 0.0f, TeamMessage{}, 2), Role::kAttacker);  // never heard
  RoleAssigner s(Role::kDefender);
  EXPECT_EQ(s.update(2.0f, true, 0.9f, 1, true, 1.6f, mate(Role::kAttacker, 0.1f), 2), Role::kDefender);
  EXPECT_EQ(s.update(2.2f, true, 0.9f, 1, true, 1.6f, mate(Role::kAttacker, 0.1f), 2), Role::kAttacker);  // 0.6 s
  RoleAssigner u(Role::kDefender);
  EXPECT_EQ(u.update(0.0f, false, 0.0f, 1, true, 0.0f, mate(Role::kAttacker, 0.0f, false), 2), Role::kDefender);
  EXPECT_EQ(u.update(0.0f, true, 2.0f, 1, true, 0.0f, mate(Role::kAttacker, 0.0f, false), 2), Role::kAttacker);
  EXPECT_EQ(u.update(0.0f, false, 0.0f, 1, true, 0.0f, mate(Role::kDefender, 0.2f), 2), Role::kDefender);
}

}  // namespace
}  // namespace kickscope::firmware::rcj
